"""Replay a tick trace through the independent interpreter of the model.

The trace comes from the model checker (via the IR and the .smv); the
interpreter executes the checked Model directly. Confirmation means: from the
trace's initial state, with the trace's choices, every tick runs the same
nodes to the same statuses, gives the same monitor verdicts and reaches the
same next state; a lasso closes (the state after the last tick is the
loop-start state, memory and monitor states included); and the spec is
false on the replayed run (invariants on the last state, LTL on the lasso;
a finite path of a syntactically safe LTL spec is a bad prefix: the
negated formula holds on it with strong finite semantics, ltl/finite.py).
Any difference is a bug in btm-verify: `InternalError` with both states.
"""
from __future__ import annotations

from ..errors import InternalError
from ..ltl.finite import holds_strongly
from ..ltl.lasso import evaluate
from ..ltl.safety import is_safety, nnf
from .ticktrace import TickTrace


def _mismatch(trace: TickTrace, tick: int, what: str, engine_side, interp_side):
    raise InternalError(
        f"counterexample for spec {trace.spec} not confirmed at tick {tick}: {what}: "
        f"model checker {engine_side!r} but interpreter {interp_side!r}"
    )


def _diff(a: dict, b: dict) -> dict:
    return {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)}


def _persistent(state, trace: TickTrace):
    """What must be equal for a lasso to close: all but the variables that are
    overwritten before being read in every tick (the model checker drops them)."""
    return (tuple(kv for kv in state.vars if kv[0] not in trace.derived), state.memory, state.monitors)


def _choices(interp, given: dict) -> dict:
    """Choices with a single possible value do not appear in engine traces."""
    fixed = {k: v[0] for k, v in interp.choice_domains().items() if len(set(v)) == 1}
    return {**fixed, **given}


def confirm(model, monitors, trace: TickTrace) -> None:
    """Replay `trace`; set `trace.confirmed` or raise InternalError."""
    from ..interp import Interpreter

    interp = Interpreter(model, monitors)
    start = trace.ticks[0].state if trace.ticks else trace.final_state
    domains = interp.init_domains()
    if set(start) != set(domains) or any(start[v] not in domains[v] for v in start):
        raise InternalError(f"counterexample for spec {trace.spec}: {start} is not an initial state of the model")
    state = interp.make_state(start)  # node memory and monitors start in their initial states
    states, results = [], []
    for tick in trace.ticks:
        values = state.values_dict()
        if values != tick.state:
            _mismatch(trace, tick.index, "state before the tick", tick.state, _diff(tick.state, values))
        result = interp.tick(state, _choices(interp, tick.choices))
        ran = {(n.id, n.run): n.status for n in tick.nodes}  # every run of every node (BT.CPP re-runs)
        got = dict(result.runs)
        if ran != got:
            _mismatch(trace, tick.index, "node statuses", ran, got)
        verdicts = [(m.stmt, m.verdict) for m in tick.monitors]
        replayed = [(e.stmt, e.verdict) for e in result.events if type(e).__name__ == "MonitorStep"]
        if verdicts != replayed:
            _mismatch(trace, tick.index, "monitor verdicts", verdicts, replayed)
        states.append(state)
        results.append(result)
        state = result.next_state
    after = state.values_dict()
    ends_with_tick = bool(trace.ticks) and trace.final_state == {}
    if not ends_with_tick and after != trace.final_state:
        _mismatch(trace, len(trace.ticks) - 1, "state after the last tick", trace.final_state, _diff(trace.final_state, after))
    if trace.loop_start is not None and _persistent(state, trace) != _persistent(states[trace.loop_start], trace):
        _mismatch(trace, len(trace.ticks) - 1, "lasso does not close (memory or monitor state)",
                  states[trace.loop_start], state)
    _confirm_violation(model, interp, trace, states, results, state)
    trace.confirmed = True


def _confirm_violation(model, interp, trace, states, results, last_state):
    spec = model.specs[trace.spec]
    if spec.kind == "invariant":
        if trace.final_state == {}:  # the spec reads the last tick's statuses
            state, result = states[-1], results[-1]
        else:
            state = last_state
            result = interp.tick(state, _choices(interp, trace.final_choices))
        if interp.holds(spec.expr, state, result):
            raise InternalError(f"counterexample for invariant {spec.name}: the interpreter says it holds in the last state")
    elif spec.kind == "ltl" and trace.loop_start is not None:
        n = len(states)
        if evaluate(spec.formula, n, trace.loop_start, lambda e, i: interp.holds(e, states[i], results[i])):
            raise InternalError(f"counterexample for LTL spec {spec.name}: the formula holds on the replayed lasso")
    elif spec.kind == "ltl" and is_safety(spec.formula):
        # a finite path: a bad prefix, shown by the negation (co-safe) holding strongly on it
        positions = list(zip(states, results))
        if trace.final_state != {}:  # the last position is the state after the last tick
            positions.append((last_state, interp.tick(last_state, _choices(interp, trace.final_choices))))
        if not holds_strongly(nnf(spec.formula, neg=True), len(positions),
                              lambda e, i: interp.holds(e, *positions[i])):
            raise InternalError(f"counterexample for LTL spec {spec.name}: the replayed {len(positions)} "
                                "positions are not a bad prefix (the negated formula does not hold "
                                "strongly on them)")
    # CTL counterexamples and finite prefixes of other LTL specs: the path itself is confirmed above.
