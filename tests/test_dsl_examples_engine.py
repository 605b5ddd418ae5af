"""Every example's specs give the verdict written next to them (`# expect: holds|violated`),
checked with the real NuSMV through the whole pipeline (load → monitors → lower → SMV)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from btm_verify.dsl import load

EXAMPLES = Path(__file__).resolve().parents[1] / "models" / "examples"
FILES = sorted(p for p in EXAMPLES.glob("*.bt") if p.name != "design_drone.bt")
EXPECT = re.compile(r"^spec\s+(\w+)\s*=.*#\s*expect:\s*(holds|violated)", re.M)


def expectations(path):
    return dict(EXPECT.findall(path.read_text()))


def test_every_spec_has_an_expectation():
    for path in FILES:
        model = load(path)
        assert set(expectations(path)) == set(model.specs), path.name


@pytest.mark.engine
@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_example_verdicts(path, nusmv, tmp_path):
    from btm_verify.engines import Property
    from btm_verify.ir.lower import lower
    from btm_verify.monitors.build import build_monitor
    from btm_verify.smv.emit import render

    model = load(path)
    monitors = {n: build_monitor(d) for n, d in model.monitors.items()}
    smv = tmp_path / "model.smv"
    smv.write_text(render(lower(model, monitors)))
    props = [Property(s.name, s.kind) for s in model.specs.values()]
    results = nusmv.check(smv, props, timeout=120)
    got = {r.name: r.verdict for r in results}
    assert got == expectations(path)
