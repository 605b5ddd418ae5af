"""`btm-verify check FILE --spec NAME …`: verify specs with the model checker.

Pipeline (btm_verify.api.check): load and check the .bt file → drop the
monitors named by --without-monitor → build each monitor's automaton → lower
to the IR → write the .smv → run the engine → turn each counterexample into a
tick trace, replay it through the interpreter; this command prints them.
The model's lemmas are proved first and assumed by the specs after them
(lemmas.py), also with --spec.
Exit code 0 if every checked spec holds, 1 if one is violated, 2 on any error
(also when a verdict is unknown).
"""
from __future__ import annotations

import sys
import threading
import time

from rich.table import Table

from .. import api, terminal
from ..campaign.session import add_execution_arguments, check_campaign, wants_campaign
from ..engines.base import timeout_arg, timeout_help
from ..lemmas import plan as lemma_plan
from ..outputs import Outputs
from ..traces.render import header, render
from ..traces.report_file import report_text
from ._shared import (Elapsed, add_force_argument, add_model_arguments, add_nodes_arguments, model_kwargs,
                      nonnegative_int, show_view)


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--spec", action="append", default=[], metavar="NAME",
                   help="a spec to check (repeatable); the model's lemmas are always checked first")
    p.add_argument("--specs", action="append", default=[], metavar="FILE",
                   help="add the specs of a spec file, e.g. specs/drone.spec (repeatable)")
    add_nodes_arguments(p)  # for a BT.CPP XML file (docs/btcpp-import.md)
    p.add_argument("--all", action="store_true", help="check every spec of the model (the default without --spec)")
    p.add_argument("--engine", metavar="PATH|NAME", help="model checker: a binary path, or nuxmv / nusmv / abc / portfolio")
    p.add_argument("--method", choices=["auto", "bdd", "bmc", "ic3", "pdr", "int", "bmc3", "dprove", "kind", "bmc-pdr"],
                   default="auto",
                   help="auto (the default): NuSMV's BDDs race ABC on 2+ cores unless --engine or "
                        "BTM_VERIFY_ENGINE names one engine; bdd, bmc, ic3: the BDD engine's; pdr, int, "
                        "bmc3, dprove, kind, bmc-pdr: ABC's (docs/checking-and-engines.md)")
    p.add_argument("--bound", type=nonnegative_int, metavar="K", help="BMC bound (default 20 with --method bmc); k-induction depth with kind (default 3)")
    p.add_argument("--timeout", type=timeout_arg, metavar="S", help=timeout_help())
    p.add_argument("--interactive", action="store_true", help="one interactive engine session for all specs")
    p.add_argument("--emit-smv", metavar="PATH", help="also write the generated .smv here")
    p.add_argument("--json", metavar="PATH", help="write verdicts and tick traces as JSON")
    p.add_argument("--quiet", "-q", action="store_true", help="verdicts only, no traces")
    p.add_argument("--html", metavar="PATH", help="write an interactive HTML report (one self-contained file)")
    p.add_argument("--junit", metavar="PATH", help="write JUnit XML for CI: one test case per spec")
    add_force_argument(p)
    # several models, or --without-monitor each/none/all: a campaign (docs/campaigns.md)
    p.add_argument("more_files", nargs="*", metavar="FILE", help="more .bt models, checked as a campaign")
    add_execution_arguments(p, where="with several models or each/none/all: ")


def run(args) -> int:
    if wants_campaign(args):
        return check_campaign(args)
    console, err = terminal.console(), terminal.console(stderr=True)
    started = time.monotonic()
    with err.status(Elapsed("building the model")):
        # G F p as AG AF p needs a CTL-capable method; BMC and IC3 keep the LTL form
        xml_opts = {"nodes": args.nodes, "leaves": args.leaves} if args.nodes or args.leaves else {}
        model = api.load(args.file, spec_files=args.specs, **xml_opts) if args.specs or xml_opts else args.file
        lowered = api.lower(model, gf_as_ctl=args.method in ("auto", "bdd"), **model_kwargs(args))
        first = lemma_plan(lowered.model, api.select_specs(lowered.model, args.spec)).order[0].name
    given = [args.file, *args.specs, *args.nodes, args.leaves]  # the XML import's files too
    outputs = Outputs.for_model(lowered.model, inputs=given, force=args.force)
    smv_out = outputs.file(args.emit_smv, "--emit-smv") if args.emit_smv else None
    json_out = outputs.file(args.json, "--json") if args.json else None
    html_out = outputs.file(args.html, "--html") if args.html else None
    junit_out = outputs.file(args.junit, "--junit") if args.junit else None
    from ..engines.abc import choose_engine

    engine = choose_engine(args.engine, args.method, timeout=args.timeout, race=not args.interactive)
    if smv_out is not None:
        outputs.write_text(smv_out, lowered.smv)
    build_seconds = time.monotonic() - started
    label = Elapsed(f"{engine.name} {engine.version}: checking {first}")
    lines = ProgressLines(enabled=not err.is_terminal, started=started)
    lines.start(first)
    with err.status(label):
        def on_progress(done, rest):
            lines.finish(done, rest[0] if rest else None)
            if rest:
                label.restart(f"{engine.name} {engine.version}: {done} done, checking {rest[0]}")

        try:
            result = api.check(lowered, args.spec, engine=engine, method=args.method, bound=args.bound,
                               timeout=args.timeout, interactive=args.interactive, on_progress=on_progress)
        finally:
            lines.close()
    result.build_seconds = build_seconds
    print_summary(console, engine, result.reports, build_seconds)
    if not args.quiet:
        print_traces(console, lowered.model, result.reports)
    if json_out is not None:
        outputs.write_text(json_out, report_text(result, args.file))
    if html_out is not None or junit_out is not None:
        from ..report import write_check_reports
        from ..traces.report_file import report_dict

        write_check_reports(outputs, html_out, junit_out, report_dict(result, args.file), lowered.model,
                            api.select_specs(lowered.model, args.spec), result.fault)
    if result.fault is not None:
        raise result.fault
    return result.exit_code


def print_traces(console, model, reports) -> None:
    """Each violated spec's tick trace; a trace equal to one printed above (a lemma that
    states the spec, as the drone's `drone_free` does) is named, not printed again."""
    shown: dict[tuple, str] = {}
    for rep in reports:
        trace = rep.trace
        if trace is None:
            continue
        console.print()
        key = (repr(trace.ticks), repr(trace.final_state), trace.loop_start)
        if key in shown:
            console.print(header(trace))
            console.print(f"  the same tick trace as spec {shown[key]} above", style="dim")
            continue
        shown[key] = trace.spec
        console.print(render(trace))
        show_view(console, model, trace)


class ProgressLines:
    """On a non-terminal stderr (a log, CI), a line when a spec has been checking for
    `QUIET` seconds and one when it finishes, with the run's elapsed time and the spec's
    own (the spinner shows nothing there). Quick specs stay silent, so a short run's
    stderr holds only its result or its one error line."""

    QUIET = 2.0

    def __init__(self, enabled: bool, started: float):
        self.enabled, self.started, self.spec_start = enabled, started, started
        self._timer: threading.Timer | None = None
        self._announced = False

    def _print(self, text: str) -> None:
        print(f"[{time.monotonic() - self.started:8.1f} s] {text}", file=sys.stderr, flush=True)

    def _announce(self, spec: str) -> None:
        self._announced = True
        self._print(f"checking {spec}")

    def start(self, spec: str) -> None:
        self.spec_start, self._announced = time.monotonic(), False
        if self.enabled:
            self._timer = threading.Timer(self.QUIET, self._announce, (spec,))
            self._timer.daemon = True
            self._timer.start()

    def finish(self, spec: str, following: str | None) -> None:
        self.close()
        if self._announced:
            self._print(f"finished {spec} in {time.monotonic() - self.spec_start:.2f} s")
        if following is not None:
            self.start(following)

    def close(self) -> None:
        """Stop a pending announcement; one already being printed is waited for."""
        if self._timer is not None:
            self._timer.cancel()
            self._timer.join()
            self._timer = None


def print_summary(console, engine, reports, build_seconds):
    lemmas = any(rep.result.kind == "lemma" for rep in reports)  # the `assumes` column only then
    table = Table(title=None, show_edge=False, pad_edge=False)
    for col in ("spec", "kind", "verdict", "method", "seconds", "trace") + (("assumes",) if lemmas else ()):
        table.add_column(col)
    style = {"holds": "green", "violated": "bold red", "unknown": "yellow", "timeout": "yellow"}
    for rep in reports:
        res, trace = rep.result, rep.trace
        verdict = res.verdict if res.verdict != "unknown" or not res.bound else f"unknown (no cex ≤ {res.bound})"
        if res.kind == "lemma":  # a proved lemma is assumed by the specs after it; any other is not
            verdict = "proved" if rep.assumed else f"{verdict} (not assumed)"
        where = "—"
        if trace is not None:
            n = len(trace.ticks)
            where = f"{n} tick{'s' if n != 1 else ''}" + (", lasso" if trace.loop_start is not None else "")
            where += ", confirmed" if trace.confirmed else ""
        extra = (", ".join(rep.assumes) or "—",) if lemmas else ()
        table.add_row(res.name, res.kind, f"[{style[res.verdict]}]{verdict}[/]", res.method,
                      f"{res.seconds:.2f}", where, *extra)
    console.print(f"engine: {engine.name} {engine.version} ({engine.path}); model built in {build_seconds:.2f} s")
    console.print(table)
