"""`btm-verify check FILE --spec NAME …`: verify specs with the model checker.

Pipeline: load and check the .bt file → drop the monitors named by
--without-monitor → build each monitor's automaton → lower to the IR → write
the .smv → run the engine → turn each counterexample into a tick trace,
replay it through the interpreter, print it. Exit code 0 if every checked spec
holds, 1 if one is violated, 2 on any error (also when a verdict is unknown).
"""
from __future__ import annotations

import json
from dataclasses import replace
import tempfile
import time
from pathlib import Path

from rich.table import Table

from .. import terminal
from ..errors import BtmError, EngineError
from ..ir.lower import LowerOptions
from ..pipeline import add_model_arguments, lower_model, output_path
from ..traces.render import render


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--spec", action="append", default=[], metavar="NAME", help="a spec to check (repeatable)")
    p.add_argument("--all", action="store_true", help="check every spec of the model (the default without --spec)")
    p.add_argument("--engine", metavar="PATH|NAME", help="model checker: a binary path, or nuxmv / nusmv")
    p.add_argument("--method", choices=["auto", "bdd", "bmc", "ic3"], default="auto")
    p.add_argument("--bound", type=int, metavar="K", help="BMC bound (default 20 with --method bmc)")
    p.add_argument("--timeout", type=float, metavar="S", help="seconds per spec")
    p.add_argument("--interactive", action="store_true", help="one interactive engine session for all specs")
    p.add_argument("--emit-smv", metavar="PATH", help="also write the generated .smv here")
    p.add_argument("--json", metavar="PATH", help="write verdicts and tick traces as JSON")
    p.add_argument("--quiet", "-q", action="store_true", help="verdicts only, no traces")


def select_specs(model, names: list[str]) -> list:
    if not model.specs:
        raise BtmError(f"{model.file}: the model has no spec", hint="add e.g. `spec safe = invariant …`")
    if not names:
        return list(model.specs.values())
    unknown = [n for n in names if n not in model.specs]
    if unknown:
        raise BtmError(f"no spec named {unknown[0]!r}", hint=f"the model's specs: {', '.join(model.specs)}")
    return [model.specs[n] for n in dict.fromkeys(names)]


def run(args) -> int:
    console, err = terminal.console(), terminal.console(stderr=True)
    started = time.monotonic()
    with err.status(Elapsed("building the model")):
        # G F p as AG AF p needs a CTL-capable method; BMC and IC3 keep the LTL form
        lowered = lower_model(args, LowerOptions(gf_as_ctl=args.method in ("auto", "bdd")))
        model, monitors, ts, smv_text = lowered.model, lowered.monitors, lowered.ts, lowered.smv
        specs = select_specs(model, args.spec)
    from ..engines import Property, find_engine

    engine = find_engine(args.engine)
    if args.emit_smv:
        out = output_path(args.emit_smv, [args.file] + ([args.json] if args.json else []))
        out.write_text(smv_text)
    smv_props = {p.spec: p for p in ts.specs}  # the SMV property of each spec (names may differ)
    properties = [Property(smv_props[s.name].name, smv_props[s.name].kind) for s in specs]
    spec_of = {smv_props[s.name].name: s for s in specs}
    bound = args.bound if args.bound is not None else (20 if args.method == "bmc" else None)
    build_seconds = time.monotonic() - started

    with tempfile.TemporaryDirectory(prefix="btm-verify-") as tmp:
        smv_path = Path(tmp) / f"{model.name}.smv"
        smv_path.write_text(smv_text)
        results, fault = run_engine(engine, smv_path, properties, args, bound, err)

    from ..traces.build import tick_trace
    from ..traces.confirm import confirm

    reports = []
    for res in results:
        spec = spec_of[res.name]
        how = f"{res.method}, as {res.kind.upper()}" if res.kind != spec.kind else res.method
        res = replace(res, name=spec.name, kind=spec.kind, method=how)
        trace = None
        if res.verdict == "violated" and res.trace is not None:
            trace = tick_trace(model, ts, res, without_monitors=args.without_monitor)
            confirm(model, monitors, trace)  # raises InternalError on a mismatch
        reports.append((res, trace))

    print_summary(console, engine, reports, build_seconds)
    if not args.quiet:
        for res, trace in reports:
            if trace is not None:
                console.print()
                console.print(render(trace))
                show_view(console, model, trace)
    if args.json:
        write_json(output_path(args.json, [args.file]), model, engine, reports, args)
    if fault is not None:
        raise fault
    verdicts = {r.verdict for r, _ in reports}
    if "violated" in verdicts:
        return 1
    return 2 if "unknown" in verdicts else 0


def run_engine(engine, smv_path, properties, args, bound, err):
    """Run the checks with a live status line; keep the results obtained before a fault."""
    done: list[str] = []
    label = Elapsed(f"{engine.name} {engine.version}: checking {properties[0].name}")
    with err.status(label):
        def on_progress(result):
            done.append(result.name)
            rest = [p.name for p in properties if p.name not in done]
            if rest:
                label.restart(f"{engine.name} {engine.version}: {len(done)}/{len(properties)} done, checking {rest[0]}")

        try:
            results = engine.check(smv_path, properties, method=args.method, bound=bound,
                                   timeout=args.timeout, interactive=args.interactive,
                                   on_progress=on_progress)
            return results, None
        except EngineError as exc:
            return exc.partial, exc


class Elapsed:
    """A status line that shows how long the current step has been running."""

    def __init__(self, label: str):
        self.restart(label)

    def restart(self, label: str):
        self.label, self.since = label, time.monotonic()

    def __rich__(self):
        return f"{self.label} … {time.monotonic() - self.since:.0f} s"


def print_summary(console, engine, reports, build_seconds):
    table = Table(title=None, show_edge=False, pad_edge=False)
    for col in ("spec", "kind", "verdict", "method", "seconds", "trace"):
        table.add_column(col)
    style = {"holds": "green", "violated": "bold red", "unknown": "yellow"}
    for res, trace in reports:
        verdict = res.verdict if res.verdict != "unknown" or not res.bound else f"unknown (no cex ≤ {res.bound})"
        where = "—"
        if trace is not None:
            n = len(trace.ticks)
            where = f"{n} tick{'s' if n != 1 else ''}" + (", lasso" if trace.loop_start is not None else "")
            where += ", confirmed" if trace.confirmed else ""
        table.add_row(res.name, res.kind, f"[{style[res.verdict]}]{verdict}[/]", res.method,
                      f"{res.seconds:.2f}", where)
    console.print(f"engine: {engine.name} {engine.version} ({engine.path}); model built in {build_seconds:.2f} s")
    console.print(table)


def show_view(console, model, trace):
    """The model's picture of the run (e.g. the drone's grid), if it has a view."""
    from .. import views

    picture = views.render(model, trace.states(), loop_start=trace.loop_start) if model.views else None
    if picture is not None:
        console.print(picture)


def write_json(path, model, engine, reports, args):
    data = {
        "model": model.name,
        "file": args.file,
        "engine": {"name": engine.name, "version": engine.version, "path": str(engine.path)},
        "without_monitors": args.without_monitor,
        "results": [
            {
                "spec": res.name, "kind": res.kind, "verdict": res.verdict, "method": res.method,
                "seconds": res.seconds, "bound": res.bound, "message": res.message,
                "trace": trace.to_dict() if trace is not None else None,
            }
            for res, trace in reports
        ],
    }
    path.write_text(json.dumps(data, indent=2, default=str))
