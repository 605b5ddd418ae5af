"""The front of the pipeline that every command shares, with plain parameters.

    .bt ──load_model──▶ Model (minus --without-monitor monitors) ──build_monitors──▶ automata
        ──lower_model──▶ TransitionSystem ──render──▶ .smv text

The public entry points over these are in `btm_verify.api`; the command-line
options that choose this path are in `commands/_shared.py`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable


@dataclass(frozen=True)
class MonitorOptions:
    """How monitors become automata: `encoding` dfa (exact LTL3, default) or subset
    (the paper's); `translator` builtin, ltl2ba or spin (binary at `translator_path`)."""

    encoding: str = "dfa"
    translator: str = "builtin"
    translator_path: str | None = None


def foreign_format(path) -> str | None:
    """Which importer reads `path`: "btcpp-xml" (.xml, btcpp/), "behaverify"
    (.tree, behaverify/; also an older BehaVerify's .behave dump, which the import explains),
    or None for a .bt model. The one place that dispatches."""
    suffix = Path(str(path)).suffix.lower()
    return {".xml": "btcpp-xml", ".tree": "behaverify", ".behave": "behaverify"}.get(suffix)


def load_model(path, without_monitors: Iterable[str] = (), spec_files: Iterable[str] = (),
               nodes: Iterable[str] = (), leaves: str | None = None):
    """The checked model of the .bt file at `path` (plus the specs of
    `spec_files`, dsl/spec_files.py) without the named monitors. A `.xml`
    path is BehaviorTree.CPP XML, imported first (btcpp/, with the node
    libraries `nodes` and the leaves side file `leaves`)."""
    from .dsl import load

    spec_files = list(spec_files)
    fmt = foreign_format(path)
    if fmt == "btcpp-xml":
        from .btcpp import load_xml

        model = load_xml(path, spec_files, list(nodes), leaves)
    elif fmt == "behaverify":
        from .behaverify import load_tree

        model = load_tree(path, spec_files)
    else:
        model = load(str(path), spec_files=spec_files) if spec_files else load(str(path))
    without = list(without_monitors)
    return model.without_monitors(without) if without else model


def build_monitors(model, options: MonitorOptions = MonitorOptions(), names=None) -> dict:
    """Each monitor of `model` (or just `names`) as an automaton, per `options`."""
    from .monitors.build import build_monitor

    names = list(model.monitors) if names is None else names
    return {
        name: build_monitor(model.monitors[name], encoding=options.encoding,
                            translator=options.translator, translator_path=options.translator_path)
        for name in names
    }


@dataclass
class Lowered:
    """A model lowered for the engine: its automata, transition system and .smv text."""

    model: object
    monitors: dict
    ts: object
    smv: str
    without_monitors: list = field(default_factory=list)


def lower_model(model, options: MonitorOptions = MonitorOptions(), lower_options=None,
                without_monitors: Iterable[str] = ()) -> Lowered:
    """Build the automata, lower to the IR (`lower_options`: ir.lower.LowerOptions) and
    render the .smv. `without_monitors` only records what was already removed."""
    from .ir.lower import lower
    from .smv.emit import render

    monitors = build_monitors(model, options)
    ts = lower(model, monitors, lower_options)
    return Lowered(model, monitors, ts, render(ts), list(without_monitors))
