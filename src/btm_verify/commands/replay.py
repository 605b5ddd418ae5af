"""`btm-verify replay TRACE.json`: show a saved counterexample again, tick by tick."""
from __future__ import annotations

import json
import os


from .. import terminal
from ..errors import BtmError, Location
from ..traces.render import render
from .check import show_view
from ..traces.ticktrace import FORMAT, from_dict


def add_arguments(p):
    p.add_argument("trace", help="a JSON file written by `btm-verify check --json`")
    p.add_argument("--spec", help="which spec's trace to show (default: every saved trace)")


def load_traces(path: str) -> list:
    """The tick traces in a `check --json` report (or a single saved trace)."""
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except OSError as exc:
        raise BtmError(f"cannot read {path}: {exc.strerror}", hint="give the JSON file written by `check --json`")
    except json.JSONDecodeError as exc:
        raise BtmError(f"not JSON: {exc.msg}", Location(path, exc.lineno, exc.colno))
    items = [data] if data.get("format") == FORMAT else [r["trace"] for r in data.get("results", []) if r.get("trace")]
    try:
        return [from_dict(t) for t in items]
    except (KeyError, TypeError) as exc:
        raise BtmError(f"{path}: not a btm-verify trace ({exc})", hint="give the JSON file written by `check --json`")


def run(args) -> int:
    traces = load_traces(args.trace)
    if args.spec:
        traces = [t for t in traces if t.spec == args.spec]
    if not traces:
        raise BtmError(f"{args.trace}: no counterexample" + (f" for spec {args.spec}" if args.spec else ""))
    console = terminal.console()
    for trace in traces:
        console.print(render(trace))
        model = _model_of(trace)
        if model is not None:
            show_view(console, model, trace)
    return 0


def _model_of(trace):
    """The trace's model, for its view, if the .bt file is still there and loads."""
    from ..dsl import load

    try:
        return load(trace.file) if os.path.isfile(trace.file) else None
    except BtmError:
        return None
