"""Differential tests: the SMV lowering on NuSMV against the independent interpreter.

On random small models (tests/randmodels.py) every invariant's verdict from
NuSMV must equal the interpreter's exhaustive search, and so must the LTL
spec's; every NuSMV counterexample must become a tick trace that the
interpreter confirms (traces.confirm raises on any difference).
"""
from __future__ import annotations

import pytest

from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_invariant, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from btm_verify.traces.build import tick_trace
from btm_verify.traces.confirm import confirm
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(120)


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("seed", SEEDS)
def test_nusmv_agrees_with_interpreter(seed, encoding, nusmv, tmp_path):
    case = random_case(seed)
    model, monitors = case.model, case.monitors(encoding)
    ts = lower(model, monitors)
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    props = [Property(p.name, p.kind) for p in ts.specs]  # G F p specs are checked as AG AF p
    by_name = {r.name: r for r in nusmv.check(smv, props)}
    results = {p.spec: by_name[p.name] for p in ts.specs}
    interp = Interpreter(model, monitors)
    for spec in model.specs.values():
        if spec.kind == "invariant":
            expected = "holds" if check_invariant(interp, spec.expr) is None else "violated"
        else:
            expected = "holds" if check_ltl(interp, spec.formula) is None else "violated"
        res = results[spec.name]
        assert res.verdict == expected, f"seed {seed} spec {spec.name}: NuSMV {res.verdict}, interpreter {expected}"
        if res.verdict == "violated":
            trace = tick_trace(model, ts, res)
            confirm(model, monitors, trace)
            assert trace.confirmed
