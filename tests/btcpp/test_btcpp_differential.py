"""The differential test (tests/ir/test_differential.py) on random models with the
BehaviorTree.CPP / Nav2 kinds (tests/randmodels.py `random_case(btcpp=True)`):
every spec's NuSMV verdict equals the interpreter's exhaustive search, and
every counterexample (node choices of gates, Delay and Timeout included) is
replayed and confirmed by the interpreter."""
from __future__ import annotations

import pytest
from randmodels import random_case

from btm_verify.dsl import model as m
from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_invariant, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from btm_verify.traces.build import tick_trace
from btm_verify.traces.confirm import confirm

pytestmark = pytest.mark.engine

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_nusmv_agrees_with_interpreter_on_btcpp_kinds(seed, nusmv, tmp_path):
    case = random_case(seed, btcpp=True)
    model, monitors = case.model, case.monitors("dfa")
    ts = lower(model, monitors)
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    by_name = {r.name: r for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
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


def test_the_random_models_cover_every_kind():
    kinds = {n.bt for s in SEEDS for n in random_case(s, btcpp=True).model.nodes() if isinstance(n, m.BtNode)}
    assert len(kinds) >= 30, kinds
