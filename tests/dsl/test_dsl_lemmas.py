"""`lemma NAME = …` in the language: parsed and checked like `spec NAME = invariant …`,
also in spec files; a bad lemma is one located error line and exit 2."""
from __future__ import annotations

import subprocess
import sys

import pytest

from btm_verify.dsl import load, loads
from btm_verify.errors import BtmError

MODEL = """model evens
blackboard { x: 0..7 = 0 }
action step { x := (x + 2) mod 8; return success }
tree sequence { step }
"""


def test_lemma_is_an_invariant_spec_marked_lemma():
    m = loads(MODEL + "lemma even = x mod 2 == 0\nlemma small = invariant x <= 7\nspec s = invariant x != 7\n",
              "m.bt")
    assert list(m.specs) == ["even", "small", "s"]
    assert [(s.kind, s.lemma) for s in m.specs.values()] == [("invariant", True), ("invariant", True),
                                                             ("invariant", False)]
    assert (m.specs["even"].loc.line, m.specs["even"].loc.col) == (5, 7)


@pytest.mark.parametrize("text, where, words", [
    ("lemma t = G x < 3\n", (5, 11), "a lemma is an invariant: a condition without temporal operators"),
    ("lemma t = x + 1\n", (5, 11), "condition"),
    ("lemma t = y == 1\n", (5, 11), "undefined name 'y'"),
    ("lemma t = x < 3\nspec t = invariant x < 4\n", (6, 6), "spec 't' is already declared"),
    ("spec t = invariant x < 4\nlemma t = x < 3\n", (6, 7), "lemma 't' is already declared"),
    ("lemma = x < 3\n", (5, 7), "unexpected '='"),
])
def test_bad_lemma_is_a_located_error(text, where, words):
    with pytest.raises(BtmError) as info:
        loads(MODEL + text, "m.bt")
    err = info.value
    assert (err.loc.line, err.loc.col) == where, err.one_line()
    assert words in err.message, err.one_line()


def test_bad_lemma_on_the_command_line_is_one_line_exit_2(tmp_path):
    f = tmp_path / "m.bt"
    f.write_text(MODEL + "lemma t = F x == 2\n")
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(f)], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{f}:5:11: error: a lemma is an invariant"), proc.stderr


def test_lemmas_in_a_spec_file(tmp_path):
    model = tmp_path / "m.bt"
    model.write_text(MODEL + 'import specs "l.spec"\n')
    (tmp_path / "l.spec").write_text("# facts\nlemma even = x mod 2 == 0\nspec s = invariant x != 7\n")
    m = load(str(model))
    assert m.specs["even"].lemma and not m.specs["s"].lemma
    (tmp_path / "l.spec").write_text("lemma bad = x == true\n")
    with pytest.raises(BtmError) as info:
        load(str(model))
    assert info.value.loc.file.endswith("l.spec") and info.value.loc.line == 1
