"""The front of the pipeline that every command shares.

    .bt ──load──▶ Model ──without_monitors──▶ Model ──build_monitor──▶ monitors
        ──lower──▶ TransitionSystem ──render──▶ .smv text

`add_model_arguments` gives a subcommand the options that choose this path
(the file, --without-monitor, --encoding, --translator, --translator-path).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .errors import BtmError


def add_model_arguments(p, translator: bool = True, without: bool = True):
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


def load_model(args):
    """The checked model of `args.file` without the --without-monitor monitors."""
    from .dsl import load

    model = load(args.file)
    without = getattr(args, "without_monitor", [])
    return model.without_monitors(without) if without else model


def build_monitors(model, args, names=None) -> dict:
    """Each monitor of `model` (or just `names`) in the chosen encoding."""
    from .monitors.build import build_monitor

    names = list(model.monitors) if names is None else names
    return {
        name: build_monitor(model.monitors[name], encoding=args.encoding,
                            translator=getattr(args, "translator", "builtin"),
                            translator_path=getattr(args, "translator_path", None))
        for name in names
    }


@dataclass
class Lowered:
    model: object
    monitors: dict
    ts: object
    smv: str


def lower_model(args, options=None) -> Lowered:
    """Load, drop monitors, build automata, lower to the IR (`options`: ir.lower.LowerOptions)
    and render the .smv."""
    from .ir.lower import lower
    from .smv.emit import render

    model = load_model(args)
    monitors = build_monitors(model, args)
    ts = lower(model, monitors, options)
    return Lowered(model, monitors, ts, render(ts))


def output_path(path: str, inputs: list) -> Path:
    """`path` as an output file, refusing to write over any of `inputs`."""
    out = Path(path)
    for given in inputs:
        if given and out.exists() and os.path.exists(given) and os.path.samefile(out, given):
            raise BtmError(f"refusing to overwrite the input file {given}", hint="choose another output path")
    return out
