"""`btm-verify simulate FILE --ticks N --seed S`: run the model's own interpreter
with a random environment, show the tick trace, count monitor interventions
(verdict unsafe) and invariant violations.

Exit code 0 if no invariant was violated during the run, 1 if one was,
2 on an input error.
"""
from __future__ import annotations

import json
import random
from dataclasses import dataclass, field

from .. import terminal
from ..errors import BtmError
from ..interp import monitors_used
from ..pipeline import add_model_arguments, build_monitors, load_model


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--ticks", type=int, default=20, metavar="N", help="number of ticks (default 20)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--json", metavar="PATH", help="also write the trace as JSON")
    p.add_argument("--animate", type=float, default=0.2, metavar="S",
                   help="on a terminal, redraw the view every S seconds per tick (0: final picture only)")
    p.add_argument("--quiet", "-q", action="store_true", help="print the summary only")
    p.add_argument("--no-view", action="store_true", help="do not draw the model's view (e.g. grid)")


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


def simulate(model, monitors: dict, ticks: int, seed: int, on_tick=None) -> SimResult:
    """Run `ticks` ticks from a random initial state with random choices.

    ``on_tick(index, state, result, violated_specs, unsafe_count)`` is called after each tick.
    """
    from ..interp import Interpreter
    from ..interp.expr import EvalError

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


def animate(console, model, states, seconds_per_tick: float):
    """Redraw the model's view tick by tick in place (terminals only)."""
    import time

    from rich.live import Live

    from .. import views

    with Live(console=console, auto_refresh=False) as live:
        for i in range(1, len(states) + 1):
            picture = views.render(model, states[:i])
            if picture is None:
                return
            live.update(picture, refresh=True)
            time.sleep(seconds_per_tick)


def run(args) -> int:
    from rich.table import Table

    from ..interp.render import print_tick, tick_json

    if args.ticks < 0:
        raise BtmError("--ticks must be at least 0")
    model = load_model(args)
    monitors = build_monitors(model, args, monitors_used(model))

    console = terminal.console()
    trace = []

    def on_tick(i, state, r, violated, n_unsafe):
        if args.json:
            trace.append(tick_json(i, state, r))
        if not args.quiet:
            print_tick(console, model, i, r, violated, n_unsafe)

    res = simulate(model, monitors, args.ticks, args.seed, on_tick)

    if model.views and not args.no_view and not args.quiet:
        from .. import views

        if console.is_terminal and args.animate:
            animate(console, model, res.states, args.animate)
        else:
            picture = views.render(model, res.states)
            if picture is not None:
                console.print(picture)

    table = Table(title=f"{model.name}: {args.ticks} ticks, seed {args.seed}", title_justify="left")
    table.add_column("what")
    table.add_column("count", justify="right")
    table.add_column("ticks / note")
    for name in res.unsafe:
        table.add_row(f"monitor {name}: interventions (unsafe)", str(res.unsafe[name]),
                      f"of {res.monitor_steps[name]} monitor statements run")
    for name in args.without_monitor:
        table.add_row(f"monitor {name}", "-", "removed (--without-monitor)")
    for name, ticks in res.violations.items():
        shown = ", ".join(map(str, ticks[:10])) + (" …" if len(ticks) > 10 else "")
        table.add_row(f"spec {name} violated", str(len(ticks)),
                      shown, style="bold red" if ticks else None)
    for name in res.skipped_specs:
        table.add_row(f"spec {name}", "-", "ltl/ctl: not judged on a finite run")
    console.print(table)

    if args.json:
        doc = {"model": model.name, "file": model.file, "seed": args.seed, "ticks": args.ticks,
               "encoding": args.encoding, "without_monitor": args.without_monitor,
               "trace": trace,
               "summary": {"unsafe": res.unsafe, "monitor_steps": res.monitor_steps,
                           "violations": res.violations}}
        try:
            with open(args.json, "w") as f:
                json.dump(doc, f, indent=1)
        except OSError as exc:
            raise BtmError(f"cannot write {args.json}: {exc.strerror}") from None
    return 1 if any(res.violations.values()) else 0
