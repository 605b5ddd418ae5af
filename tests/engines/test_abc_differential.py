"""Differential tests of the ABC engine: AIGER lowering + ABC against NuSMV and the interpreter.

On the random models of tests/randmodels.py every invariant's verdict from ABC
(pdr) must equal NuSMV's and the interpreter's exhaustive search; every ABC
counterexample must become a tick trace the interpreter confirms.
"""
from __future__ import annotations

import pytest

from btm_verify.aiger import AigerProblem
from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_invariant
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from btm_verify.traces.build import tick_trace
from btm_verify.traces.confirm import confirm
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(20)



def _invariants(ts, model):
    """The model's invariant specs (its LTL safety specs are invariants of the ts too:
    tests/aiger/test_safety_invariants.py checks those)."""
    return [Property(p.name, p.kind) for p in ts.specs
            if p.kind == "invariant" and model.specs[p.spec].kind == "invariant"]


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("seed", SEEDS)
def test_abc_agrees_with_nusmv_and_interpreter(seed, encoding, abc, nusmv, tmp_path):
    case = random_case(seed)
    model, monitors = case.model, case.monitors(encoding)
    ts = lower(model, monitors)
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    props = _invariants(ts, model)
    by_nusmv = {r.name: r.verdict for r in nusmv.check(smv, props)}
    results = abc.check(AigerProblem(ts, smv), props, method="pdr", timeout=60)
    interp = Interpreter(model, monitors)
    spec_of = {p.name: p.spec for p in ts.specs}
    for res in results:
        spec = model.specs[spec_of[res.name]]
        expected = "holds" if check_invariant(interp, spec.expr) is None else "violated"
        assert (res.verdict, by_nusmv[res.name]) == (expected, expected), \
            f"seed {seed} spec {spec.name}: ABC {res.verdict}, NuSMV {by_nusmv[res.name]}, interpreter {expected}"
        assert res.engine == "abc" and res.method == "pdr"
        if res.verdict == "violated":
            trace = tick_trace(model, ts, res)
            confirm(model, monitors, trace)
            assert trace.confirmed
