"""Every spec of every example states its expected verdict (`# expect: holds|violated`);
tests/commands/test_check_examples.py checks those verdicts with the real NuSMV."""
from __future__ import annotations

import re
from pathlib import Path

from btm_verify.dsl import load

EXAMPLES = Path(__file__).resolve().parents[2] / "models" / "examples"
FILES = sorted(p for p in EXAMPLES.glob("*.bt") if p.name != "design_drone.bt")
EXPECT = re.compile(r"^spec\s+(\w+)\s*=.*#\s*expect:\s*(holds|violated)", re.M)


def expectations(path):
    return dict(EXPECT.findall(path.read_text()))


def test_every_spec_has_an_expectation():
    for path in FILES:
        model = load(path)
        assert set(expectations(path)) == set(model.specs), path.name
