"""One random run of a model on its own interpreter (what `btm-verify simulate` shows).

From a random initial state, each tick draws every choice at random, ticks
the tree, and records the invariant specs that fail before the tick, the
monitor statements run and those whose verdict is unsafe. LTL and CTL specs
are not judged on one finite run.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field

from .errors import BtmError


@dataclass
class SimResult:
    """What a simulation run saw."""

    states: list = field(default_factory=list)        # n + 1 states
    results: list = field(default_factory=list)       # n TickResults
    unsafe: dict = field(default_factory=dict)        # monitor -> number of unsafe verdicts
    monitor_steps: dict = field(default_factory=dict)  # monitor -> number of monitor statements run
    violations: dict = field(default_factory=dict)    # invariant spec -> list of tick indices
    checked_specs: list = field(default_factory=list)
    skipped_specs: list = field(default_factory=list)  # ltl / ctl: not judged on one run


def run_simulation(model, monitors: dict, ticks: int, seed: int, on_tick=None) -> SimResult:
    """Run `ticks` ticks from a random initial state with random choices.

    ``on_tick(index, state, result, violated_specs, unsafe_count)`` is called after each tick.
    """
    from .interp import Interpreter
    from .interp.expr import EvalError

    it = Interpreter(model, monitors)
    rng = random.Random(seed)
    out = SimResult()
    invariants = [s for s in model.specs.values() if s.kind == "invariant"]
    out.checked_specs = [s.name for s in invariants]
    out.skipped_specs = [s.name for s in model.specs.values() if s.kind != "invariant"]
    out.violations = {s.name: [] for s in invariants}
    out.unsafe = {k: 0 for k in it.monitor_names}
    out.monitor_steps = {k: 0 for k in it.monitor_names}
    state = it.random_initial_state(rng)
    out.states.append(state)
    for i in range(ticks):
        choices = it.random_choices(rng)
        try:
            r = it.tick(state, choices)
        except EvalError as exc:
            raise BtmError(f"tick {i}: {exc.message}", exc.loc) from None
        violated = []
        for spec in invariants:
            if not it.holds(spec.expr, state, r):
                out.violations[spec.name].append(i)
                violated.append(spec.name)
        n_unsafe = 0
        for step in r.monitor_steps():
            out.monitor_steps[step.monitor] += 1
            if step.verdict == "unsafe":
                out.unsafe[step.monitor] += 1
                n_unsafe += 1
        out.results.append(r)
        if on_tick is not None:
            on_tick(i, state, r, violated, n_unsafe)
        state = r.next_state
        out.states.append(state)
    return out
