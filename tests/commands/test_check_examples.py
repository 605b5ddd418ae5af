"""Every example model checks to the verdicts written next to its specs.

Each `spec NAME = … # expect: holds|violated` line in models/examples/*.bt is
checked with `btm-verify check` on the real NuSMV, in both monitor encodings;
every counterexample is confirmed by the interpreter (check raises otherwise)
and saved as JSON that `replay` shows again.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from btm_verify.cli import main

EXAMPLES = Path(__file__).parents[2] / "models" / "examples"
EXPECT = re.compile(r"^\s*spec\s+(\w+)\s*=.*#\s*expect:\s*(holds|violated)", re.M)


def expectations(path: Path) -> dict:
    return dict(EXPECT.findall(path.read_text()))


CASES = [p for p in sorted(EXAMPLES.glob("*.bt")) if expectations(p)]


@pytest.mark.engine
@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_example_verdicts(path, encoding, nusmv, tmp_path, capsys):
    expected = expectations(path)
    out = tmp_path / "report.json"
    code = main(["check", str(path), "--encoding", encoding, "--json", str(out), "--engine", str(nusmv.path)]
                + [a for name in expected for a in ("--spec", name)])
    report = json.loads(out.read_text())
    got = {r["spec"]: r["verdict"] for r in report["results"]}
    assert got == expected
    assert code == (1 if "violated" in expected.values() else 0)
    for r in report["results"]:
        if r["verdict"] == "violated" and r["trace"] is not None:
            assert r["trace"]["confirmed"] is True
    if "violated" in expected.values():
        capsys.readouterr()
        assert main(["replay", str(out)]) == 0
        shown = capsys.readouterr().out
        assert "VIOLATED" in shown and "tick 0" in shown


def test_example_expectations_exist():
    assert len(CASES) >= 12, "every example model states its expected verdicts"
