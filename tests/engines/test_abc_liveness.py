"""`G F p` on ABC (liveness to safety, aiger/liveness.py) against NuSMV and the interpreter.

Each random model of tests/randmodels.py gets specs ``G F inv`` for its
invariant conditions; ABC's verdict (pdr on the liveness-to-safety product)
must equal NuSMV's and the interpreter's lasso search, and every ABC lasso
must replay (loop closing) in the interpreter.
"""
from __future__ import annotations

from dataclasses import replace

import pytest

from btm_verify.aiger import AigerProblem
from btm_verify.dsl.model import Spec
from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.ltl.formula import Atom, UnOp
from btm_verify.smv.emit import render
from btm_verify.traces.build import tick_trace
from btm_verify.traces.confirm import confirm
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(15)



def gf_model(seed):
    case = random_case(seed)
    model = case.model
    specs = {f"gf{i}": Spec(f"gf{i}", "ltl", formula=UnOp("G", UnOp("F", Atom(s.expr))))
             for i, s in enumerate(model.specs.values()) if s.kind == "invariant"}
    return replace(model, specs=specs), case.monitors("dfa")


@pytest.mark.parametrize("seed", SEEDS)
def test_gf_agrees_with_nusmv_and_interpreter(seed, abc, nusmv, tmp_path):
    model, monitors = gf_model(seed)
    ts = lower(model, monitors)  # G F p becomes AG AF p for NuSMV's BDDs
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    props = [Property(p.name, p.kind) for p in ts.specs]
    by_nusmv = {r.name: r.verdict for r in nusmv.check(smv, props)}
    results = abc.check(AigerProblem(ts, smv), props, method="pdr", timeout=60)
    interp = Interpreter(model, monitors)
    spec_of = {p.name: p.spec for p in ts.specs}
    for res in results:
        spec = model.specs[spec_of[res.name]]
        expected = "holds" if check_ltl(interp, spec.formula) is None else "violated"
        assert (res.verdict, by_nusmv[res.name]) == (expected, expected), \
            f"seed {seed} {spec.name}: ABC {res.verdict}, NuSMV {by_nusmv[res.name]}, interpreter {expected}"
        if res.verdict == "violated":
            res.name, res.kind = spec.name, spec.kind
            trace = tick_trace(model, ts, res)
            assert trace.loop_start is not None
            confirm(model, monitors, trace)
            assert trace.confirmed


@pytest.mark.parametrize("seed", range(6))
def test_bmc_pdr_agrees_with_nusmv(seed, abc, nusmv, tmp_path, monkeypatch):
    """`bmc-pdr` (the liveness default): bmc3 finds the lassos, pdr proves the rest."""
    import btm_verify.engines.abc as abc_module

    monkeypatch.setattr(abc_module, "LASSO_SLICE", 1.0)
    model, monitors = gf_model(seed)
    ts = lower(model, monitors)
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    props = [Property(p.name, p.kind) for p in ts.specs]
    by_nusmv = {r.name: r.verdict for r in nusmv.check(smv, props)}
    assert abc.auto_method("ctl") == "bmc-pdr"
    for res in abc.check(AigerProblem(ts, smv), props, method="auto", timeout=60):
        assert res.verdict == by_nusmv[res.name], f"seed {seed} {res.name}: ABC {res.message}"
        assert res.method == "bmc-pdr"
        found_by = "bmc3 found it" if res.verdict == "violated" else "none in 1 s of bmc3, pdr:"
        assert res.message.startswith(f"bmc-pdr: {found_by}"), res.message
