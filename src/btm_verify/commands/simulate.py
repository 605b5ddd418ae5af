"""`btm-verify simulate FILE --ticks N --seed S`: run the model's own interpreter
with a random environment, show the tick trace, count monitor interventions
(verdict unsafe) and invariant violations.

Exit code 0 if no invariant was violated during the run, 1 if one was,
2 on an input error.
"""
from __future__ import annotations

import json

from .. import api, terminal
from ..outputs import GENERATOR, JSON_FIELD, Outputs
from ..simulation import SimResult, run_simulation
from ._shared import add_force_argument, add_model_arguments, model_kwargs, nonnegative_int, nonnegative_seconds

simulate = run_simulation  # the run itself lives in simulation.py (tests call it by this name)
__all__ = ["add_arguments", "run", "simulate", "SimResult"]


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--ticks", type=nonnegative_int, default=20, metavar="N", help="number of ticks (default 20)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--json", metavar="PATH", help="also write the trace as JSON")
    p.add_argument("--animate", type=nonnegative_seconds, default=0.2, metavar="S",
                   help="on a terminal, redraw the view every S seconds per tick (0: final picture only)")
    p.add_argument("--quiet", "-q", action="store_true", help="print the summary only")
    p.add_argument("--no-view", action="store_true", help="do not draw the model's view (e.g. grid)")
    add_force_argument(p)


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

    model = api.load(args.file, args.without_monitor)
    outputs = Outputs.for_model(model, force=args.force)
    json_out = outputs.file(args.json, "--json") if args.json else None
    kw = model_kwargs(args)
    del kw["without_monitors"]  # already removed from `model`

    console = terminal.console()
    trace = []

    def on_tick(i, state, r, violated, n_unsafe):
        if args.json:
            trace.append(tick_json(i, state, r))
        if not args.quiet:
            print_tick(console, model, i, r, violated, n_unsafe)

    res = api.simulate(model, args.ticks, args.seed, on_tick=on_tick, **kw)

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
        doc = {JSON_FIELD: GENERATOR, "model": model.name, "file": model.file, "seed": args.seed,
               "ticks": args.ticks, "encoding": args.encoding, "without_monitor": args.without_monitor,
               "trace": trace,
               "summary": {"unsafe": res.unsafe, "monitor_steps": res.monitor_steps,
                           "violations": res.violations}}
        outputs.write_text(json_out, json.dumps(doc, indent=1))
    return 1 if any(res.violations.values()) else 0
