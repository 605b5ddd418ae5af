"""What several commands share: the model options, --force, the model's view, a status line.

Not a command itself (commands never import each other; they import this).
"""
from __future__ import annotations

import time

from ..pipeline import MonitorOptions


def add_model_arguments(p, translator: bool = True, without: bool = True):
    """The options that choose the pipeline's front: the file, --without-monitor,
    --encoding, --translator, --translator-path."""
    p.add_argument("file", help="the .bt model")
    if without:
        p.add_argument("--without-monitor", action="append", default=[], metavar="NAME",
                       help="remove this monitor's statements from the tree (repeatable)")
    p.add_argument("--encoding", choices=["dfa", "subset"], default="dfa",
                   help="monitor encoding: dfa, the exact LTL3 automaton (default); subset, the paper's")
    if translator:
        p.add_argument("--translator", choices=["builtin", "ltl2ba", "spin"], default="builtin",
                       help="LTL to Büchi translator for the monitors (default builtin)")
        p.add_argument("--translator-path", metavar="PATH", help="path of the ltl2ba or spin binary")


def add_nodes_arguments(p):
    """--nodes and --leaves: how a BT.CPP XML file is imported (import, check; docs/btcpp-import.md)."""
    p.add_argument("--nodes", action="append", default=[], metavar="FILE",
                   help="a node library in nav2_tree_nodes.xml's format (repeatable; Nav2's is built in)")
    p.add_argument("--leaves", metavar="FILE.bt",
                   help="a .bt side file for an XML tree: leaf bodies, blackboard variables, an environment")


def add_force_argument(p):
    p.add_argument("--force", action="store_true",
                   help="replace existing output files that btm-verify did not write")


def monitor_options(args) -> MonitorOptions:
    return MonitorOptions(args.encoding, getattr(args, "translator", "builtin"),
                          getattr(args, "translator_path", None))


def model_kwargs(args) -> dict:
    """The model options as keyword arguments of the `btm_verify.api` functions."""
    opts = monitor_options(args)
    return {"without_monitors": list(getattr(args, "without_monitor", [])), "encoding": opts.encoding,
            "translator": opts.translator, "translator_path": opts.translator_path}


def show_view(console, model, trace):
    """The model's picture of the run (e.g. the drone's grid), if it has a view."""
    from .. import views

    picture = views.render(model, trace.states(), loop_start=trace.loop_start) if model.views else None
    if picture is not None:
        console.print(picture)


class Elapsed:
    """A status line that shows how long the current step has been running."""

    def __init__(self, label: str):
        self.restart(label)

    def restart(self, label: str):
        self.label, self.since = label, time.monotonic()

    def __rich__(self):
        return f"{self.label} … {time.monotonic() - self.since:.0f} s"


def nonnegative_int(text: str) -> int:
    """argparse type: an integer >= 0 (a usage error, exit 2, otherwise)."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text} is negative (give 0 or more)")
    return value


def nonnegative_seconds(text: str) -> float:
    """argparse type: a finite number of seconds >= 0."""
    import argparse
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"{text} is not a number of seconds >= 0")
    return value
