"""`btm-verify replay REPORT.json`: show a saved counterexample again, tick by tick.

The report is shape-checked (traces/report_file.py). When the model file is
still there, its view (e.g. the drone's grid) is drawn too, but only if the
model is the one the report was made from: its files' sha256 is stored in the
report, and a changed model, or a trace naming variables the model does not
have, is a one-line error (exit 2; `--no-view` shows the saved trace alone).
"""
from __future__ import annotations

import os

from .. import terminal
from ..errors import BtmError
from ..traces.render import render
from ..traces.report_file import load_report, model_digest
from ._shared import add_force_argument, show_view


def add_arguments(p):
    p.add_argument("trace", help="a JSON file written by `btm-verify check --json`")
    p.add_argument("--spec", help="which spec's trace to show (default: every saved trace)")
    p.add_argument("--no-view", action="store_true",
                   help="show the saved trace only, without the model's picture (e.g. after the model changed)")
    p.add_argument("--html", metavar="PATH", help="also write the report as an interactive HTML page (one file)")
    add_force_argument(p)


def run(args) -> int:
    report = load_report(args.trace)
    traces = report.traces
    if args.spec:
        traces = [t for t in traces if t.spec == args.spec]
    if not traces:
        raise BtmError(f"{args.trace}: no counterexample" + (f" for spec {args.spec}" if args.spec else ""))
    console = terminal.console()
    for trace in traces:
        model = None if args.no_view else _model_of(trace, report)
        console.print(render(trace))
        if model is not None:
            try:
                show_view(console, model, trace)
            except (KeyError, ValueError, TypeError, IndexError) as exc:
                raise BtmError(f"{args.trace}: the trace does not fit the model {trace.file} ({exc})",
                               hint="run `check` again, or pass --no-view") from None
    if args.html:
        _write_html(args, report, traces[0])
    return 0


def _write_html(args, report, trace):
    """--html: the saved report as a page; the model (full tree, views) as for the terminal view."""
    import json

    from ..outputs import model_inputs, write_text
    from ..report import saved_report_html

    model = None if args.no_view else _model_of(trace, report)
    with open(args.trace, encoding="utf-8-sig") as fh:
        data = json.load(fh)  # load_report checked its shape
    inputs = [args.trace] + (model_inputs(model) if model is not None else [])
    write_text(args.html, saved_report_html(data, model, args.spec), inputs=inputs, force=args.force,
               option="--html")


def _model_of(trace, report):
    """The trace's model, for its view, if the .bt file is still there, loads, and is unchanged."""
    from ..dsl import load

    if not os.path.isfile(trace.file):
        return None
    try:
        model = load(trace.file, spec_files=report.spec_files)  # as `check` loaded it (--specs)
    except BtmError:
        return None
    if report.model_sha256 is not None and model_digest(model) != report.model_sha256:
        raise BtmError(f"the model {trace.file} changed since the report {report.path} was written",
                       hint="run `check` again for a current counterexample, or pass --no-view")
    names = set(model.variables)
    unknown = sorted(v for v in trace.states()[0] if v not in names) if trace.ticks or trace.final_state else []
    if unknown:
        raise BtmError(f"the report {report.path} names variable {unknown[0]!r}, which the model "
                       f"{trace.file} does not have (the model changed since the report)",
                       hint="run `check` again, or pass --no-view")
    return model
