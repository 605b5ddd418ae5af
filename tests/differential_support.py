"""The differential check shared by the random-model tests: NuSMV on the lowering
against the independent interpreter's exhaustive search.

Every spec's NuSMV verdict must equal the interpreter's, and every NuSMV
counterexample must become a tick trace that the interpreter confirms
(traces.confirm raises on any difference).
"""
from __future__ import annotations

from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_invariant, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from btm_verify.traces.build import tick_trace
from btm_verify.traces.confirm import confirm


def interpreter_verdict(interp, spec) -> str:
    """"holds" or "violated": the interpreter's exhaustive search on an invariant or LTL spec."""
    found = check_invariant(interp, spec.expr) if spec.kind == "invariant" else check_ltl(interp, spec.formula)
    return "holds" if found is None else "violated"


def interpreter_verdicts(model, monitors=None) -> dict:
    """{spec name: interpreter_verdict} for every spec of `model`."""
    interp = Interpreter(model, monitors or {})
    return {name: interpreter_verdict(interp, spec) for name, spec in model.specs.items()}


def assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, tmp_path, label: str) -> None:
    """Lower `model` with `monitors`, check every spec on NuSMV and assert the verdicts
    and confirmed counterexamples described above (`label` names the case in failures)."""
    ts = lower(model, monitors)
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    props = [Property(p.name, p.kind) for p in ts.specs]  # G F p specs are checked as AG AF p
    by_name = {r.name: r for r in nusmv.check(smv, props)}
    interp = Interpreter(model, monitors)
    for p in ts.specs:
        spec = model.specs[p.spec]
        expected = interpreter_verdict(interp, spec)
        res = by_name[p.name]
        assert res.verdict == expected, f"{label} spec {spec.name}: NuSMV {res.verdict}, interpreter {expected}"
        if res.verdict == "violated":
            trace = tick_trace(model, ts, res)
            confirm(model, monitors, trace)
            assert trace.confirmed
