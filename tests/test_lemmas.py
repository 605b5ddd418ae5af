"""Lemmas on the real engines (src/btm_verify/lemmas.py, api.check).

A proved lemma is assumed by the specs after it (their rows list it); a false
lemma gets a confirmed counterexample and is not assumed; a spec that is not
k-inductive alone is proved by ABC's k-induction once the lemma is assumed;
`--spec X` checks the lemmas too; JSON and JUnit carry the lemma facts.
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from btm_verify import api

pytestmark = pytest.mark.engine

# x takes the even values 0, 2, 4, 6. `x != 7` is not k-inductive for small k on
# its own (1 -> 3 -> 5 -> 7 are states where it holds), but it follows from the
# 1-inductive lemma `even` without any step.
EVENS = """model evens
blackboard { x: 0..7 = 0 }
action step { x := (x + 2) mod 8; return success }
tree sequence { step }
"""
LEMMAS = "lemma even = x mod 2 == 0\nlemma low = x < 4\n"
SPECS = "spec never7 = invariant x != 7\nspec back = ltl G F x == 0\n"



def _write(tmp_path, text, name="m.bt"):
    f = tmp_path / name
    f.write_text(text)
    return f


def _rows(result):
    return {r.result.name: r for r in result.reports}


@pytest.mark.parametrize("engine_name", ["nusmv", "abc"])
def test_proved_lemma_is_assumed_and_false_one_is_not(tmp_path, engine_name, nusmv, abc):
    engine = nusmv if engine_name == "nusmv" else abc
    f = _write(tmp_path, EVENS + LEMMAS + SPECS)
    specs = ["never7", "back"] if engine_name == "nusmv" else ["never7"]
    result = api.check(str(f), specs=specs, engine=engine, timeout=60)
    rows = _rows(result)
    assert [r.result.name for r in result.reports] == ["even", "low"] + specs  # lemmas first
    even, low = rows["even"], rows["low"]
    assert (even.result.kind, even.result.verdict, even.assumed) == ("lemma", "holds", True)
    assert (low.result.kind, low.result.verdict, low.assumed) == ("lemma", "violated", False)
    assert low.trace is not None and low.trace.confirmed  # a real run: x reaches 4
    assert low.trace.states()[-1]["x"] == 4
    assert rows["never7"].result.verdict == "holds"
    if engine_name == "abc":  # SAT engines: lemma 2 assumes lemma 1, the spec both (only `even` held)
        assert low.assumes == ("even",) and rows["never7"].assumes == ("even",)
    else:  # BDD invariants are checked with the lemmas in one reachability, LTL after them
        assert low.assumes == () and rows["never7"].assumes == ()
        assert rows["back"].result.verdict == "holds" and rows["back"].assumes == ("even",)
    assert result.exit_code == 1  # a false lemma is a violated claim


def test_spec_only_k_inductive_with_the_lemma(tmp_path, abc):
    with_lemma = _write(tmp_path, EVENS + "lemma even = x mod 2 == 0\n" + SPECS, "with.bt")
    without = _write(tmp_path, EVENS + SPECS, "without.bt")
    alone = _rows(api.check(str(without), specs=["never7"], engine=abc, method="kind", bound=2))["never7"]
    assert alone.result.verdict == "holds" and "induction undecided, pdr" in alone.result.message
    rows = _rows(api.check(str(with_lemma), specs=["never7"], engine=abc, method="kind", bound=2))
    assert rows["even"].result.verdict == "holds" and "1-induction (ind)" in rows["even"].result.message
    proved = rows["never7"]
    assert proved.result.verdict == "holds" and proved.assumes == ("even",)
    assert "induction" in proved.result.message and "pdr" not in proved.result.message


def test_k_induction_base_case_finds_a_counterexample(tmp_path, abc):
    f = _write(tmp_path, EVENS + "spec small = invariant x < 4\n")
    (rep,) = api.check(str(f), engine=abc, method="kind", bound=3).reports
    assert rep.result.verdict == "violated" and "base case" in rep.result.message
    assert rep.trace.confirmed and rep.trace.states()[-1]["x"] == 4


def test_cli_spec_checks_lemmas_and_reports_them(tmp_path):
    f = _write(tmp_path, EVENS + LEMMAS + SPECS)
    js, junit = tmp_path / "r.json", tmp_path / "r.xml"
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(f), "--spec", "never7",
                           "--engine", "abc", "--json", str(js), "--junit", str(junit), "-q"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr  # the false lemma `low`
    table = proc.stdout
    assert "assumes" in table and "proved" in table and "violated (not assumed)" in table
    results = {r["spec"]: r for r in json.loads(js.read_text())["results"]}
    assert set(results) == {"even", "low", "never7"}
    assert results["even"]["kind"] == "lemma" and results["even"]["assumed"] is True
    assert results["low"]["assumed"] is False and results["low"]["trace"]["confirmed"] is True
    assert results["never7"]["assumes"] == ["even"] and "assumed" not in results["never7"]
    xml = junit.read_text()
    assert "lemma: proved, assumed by the specs after it" in xml and "assumes lemmas: even" in xml


def test_models_without_lemmas_keep_their_table(tmp_path, nusmv):
    f = _write(tmp_path, EVENS + SPECS)
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(f), "-q"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "assumes" not in proc.stdout and "lemma" not in proc.stdout


# A deliberately slow ABC: hangs on the circuit of the lemma `slow_lemma` (named in
# the .aig's comment), is the real berkeley-abc for everything else.
SLOW_ABC = """#!/bin/sh
f=$(echo "$2" | sed -n 's/^read_aiger \\([^;]*\\);.*/\\1/p')
if [ -n "$f" ] && grep -aq "slow_lemma" "$f"; then sleep 300; fi
exec "{abc}" "$@"
"""


def test_lemma_that_times_out_is_not_assumed(tmp_path, abc):
    slow = tmp_path / "slow-abc"
    slow.write_text(SLOW_ABC.format(abc=abc.path))
    slow.chmod(0o755)
    f = _write(tmp_path, EVENS + "lemma slow_lemma = x mod 2 == 0\nspec never7 = invariant x != 7\n")
    result = api.check(str(f), engine=str(slow), method="kind", timeout=3)
    assert result.fault is None
    rows = _rows(result)
    lemma = rows["slow_lemma"]
    assert lemma.result.verdict == "timeout" and not lemma.assumed and "timeout" in lemma.result.message
    assert rows["never7"].result.verdict == "holds" and rows["never7"].assumes == ()
    assert result.exit_code == 2  # no verdict for a claim of the model


RESTATED = EVENS + "lemma below7 = x != 7\nspec never7 = invariant x != 7\nspec small = invariant x < 4\n"


@pytest.mark.parametrize("engine_name", ["nusmv", "abc"])
def test_spec_that_restates_a_lemma_takes_its_verdict(tmp_path, engine_name, nusmv, abc):
    f = _write(tmp_path, RESTATED.replace("x != 7", "x != 6"))  # false: the lemma's trace is the spec's
    rows = _rows(api.check(str(f), specs=["never7", "small"], engine=nusmv if engine_name == "nusmv" else abc))
    lemma, spec = rows["below7"], rows["never7"]
    assert lemma.result.verdict == spec.result.verdict == "violated"
    assert spec.result.method == "= lemma below7" and spec.result.kind == "invariant"
    assert spec.trace is not None and spec.trace.confirmed and spec.trace.spec == "never7"
    assert spec.trace.states() == lemma.trace.states() and spec.trace.states()[-1]["x"] == 6
    assert rows["small"].result.method != "= lemma below7"  # another condition is checked itself


def test_cli_prints_a_restated_lemmas_trace_once(tmp_path, nusmv):
    f = _write(tmp_path, RESTATED.replace("x != 7", "x != 6"))
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(f), "--spec", "never7",
                           "--engine", "nusmv"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert proc.stdout.count("tick 0") == 1  # one trace printed
    assert "spec never7 (invariant) VIOLATED" in proc.stdout
    assert "the same tick trace as spec below7 above" in proc.stdout
