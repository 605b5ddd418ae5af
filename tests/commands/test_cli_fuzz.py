"""Property: any model text gives exit 0, 1 or 2 from check, smv, simulate, build and
monitor, never a traceback or an internal error (the commands run in-process, so any
exception that escapes `main` fails the test with its traceback).

Texts are example models with a few token-level mutations (delete, duplicate, swap,
insert or replace a token from the language's own vocabulary, truncate), plus a
share of arbitrary text. Numbers stay small: huge domains have their own tests.
"""
from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from btm_verify.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "models" / "examples"
SOURCES = {p.name: p.read_text() for p in sorted(EXAMPLES.glob("*.bt")) if p.name != "design_drone.bt"}
NAMES = sorted(SOURCES)
TOKEN = re.compile(r"\s+|[A-Za-z_][A-Za-z0-9_]*|[0-9]+|\"[^\"\n]*\"|:=|\.\.|->|==|!=|<=|>=|.", re.S)
VOCAB = sorted({t for s in SOURCES.values() for t in TOKEN.findall(s)
                if t.strip() and not (t.isdigit() and int(t) > 64)} | {"0", "-1", "7", "\n"})


@st.composite
def model_text(draw) -> str:
    if draw(st.integers(0, 9)) == 0:
        return "".join(draw(st.lists(st.sampled_from(VOCAB + [" ", "\n"]), max_size=60)))
    toks = TOKEN.findall(SOURCES[draw(st.sampled_from(NAMES))])
    for _ in range(draw(st.integers(1, 3))):
        if not toks:
            break
        i = draw(st.integers(0, len(toks) - 1))
        kind = draw(st.sampled_from(["delete", "duplicate", "swap", "insert", "replace", "truncate"]))
        if kind == "delete":
            del toks[i]
        elif kind == "duplicate":
            toks.insert(i, toks[i])
        elif kind == "swap" and i + 1 < len(toks):
            toks[i], toks[i + 1] = toks[i + 1], toks[i]
        elif kind == "insert":
            toks.insert(i, draw(st.sampled_from(VOCAB)) + " ")
        elif kind == "replace":
            toks[i] = draw(st.sampled_from(VOCAB))
        elif kind == "truncate":
            toks = toks[:i]
    return "".join(toks)


def commands(model: Path, out: Path) -> list[list[str]]:
    monitor = re.search(r"^\s*monitor\s+(\w+)", model.read_text(), re.M)
    name = monitor.group(1) if monitor else "m"
    return [
        ["smv", str(model), "-o", str(out / "m.smv")],
        ["simulate", str(model), "--ticks", "3", "-q", "--json", str(out / "sim.json")],
        ["build", str(model), "-o", str(out / "pkg")],
        ["monitor", str(model), "--name", name, "--lang", "c", "-o", str(out / "mon")],
        ["check", str(model), "-q", "--timeout", "20", "--json", str(out / "r.json")],
    ]


@pytest.mark.engine
@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(text=model_text())
def test_any_model_text_gives_a_clean_exit_code(text, nusmv, capsys):
    with tempfile.TemporaryDirectory(prefix="btmv-fuzz-") as tmp:
        d = Path(tmp)
        for extra in EXAMPLES.glob("*.never"):  # never claims the examples refer to
            shutil.copy(extra, d / extra.name)
        model = d / "model.bt"
        model.write_text(text, encoding="utf-8")
        for argv in commands(model, d):
            rc = main(argv)
            err = capsys.readouterr().err
            assert rc in (0, 1, 2), (argv, rc)
            event(f"{argv[0]} exit {rc}")  # --hypothesis-show-statistics: how far the texts get
            assert "Traceback" not in err and "internal error" not in err, (argv, err)
            if rc == 2:
                assert err.strip(), argv  # an error is always said
        assert model.read_text(encoding="utf-8") == text  # nothing the user wrote is overwritten
