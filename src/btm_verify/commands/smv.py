"""`btm-verify smv FILE [-o OUT.smv]`: write the .smv model of a .bt file.

The same lowering `check` uses: monitors named by --without-monitor are
removed first, the others are built in the chosen encoding, the model is
lowered to the transition-system IR and rendered. Without -o the text goes to
stdout. The input file is never overwritten.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from ..errors import BtmError


def add_arguments(p):
    p.add_argument("file", help="the .bt model")
    p.add_argument("-o", "--output", metavar="OUT.smv", help="write here instead of stdout")
    p.add_argument("--without-monitor", action="append", default=[], metavar="NAME",
                   help="remove this monitor's statements from the tree (repeatable)")
    p.add_argument("--encoding", choices=["dfa", "subset"], default="dfa", help="monitor encoding (default dfa)")
    p.add_argument("--translator", choices=["builtin", "ltl2ba", "spin"], default="builtin",
                   help="LTL to Büchi translator for the monitors (default builtin)")
    p.add_argument("--translator-path", metavar="PATH", help="path of the ltl2ba or spin binary")
    p.add_argument("--provenance", metavar="PATH", help="also write the symbol provenance map as JSON")


def build(args):
    """Load, drop monitors, build automata, lower → (model, monitors, ts, text)."""
    from ..dsl import load
    from ..ir.lower import lower
    from ..monitors.build import build_monitor
    from ..smv.emit import render

    model = load(args.file)
    if args.without_monitor:
        model = model.without_monitors(args.without_monitor)
    monitors = {
        name: build_monitor(decl, encoding=args.encoding, translator=args.translator,
                            translator_path=getattr(args, "translator_path", None))
        for name, decl in model.monitors.items()
    }
    ts = lower(model, monitors)
    return model, monitors, ts, render(ts)


def _refuse_input(out: Path, file: str):
    if out.exists() and os.path.exists(file) and os.path.samefile(out, file):
        raise BtmError(f"refusing to overwrite the input file {file}", hint="choose another output path")


def run(args) -> int:
    _, _, ts, text = build(args)
    if args.output:
        out = Path(args.output)
        _refuse_input(out, args.file)
        try:
            out.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise BtmError(f"cannot write {out}: {exc.strerror}") from None
        print(f"wrote {out} ({len(text.splitlines())} lines, {len(ts.state_vars)} state variables, "
              f"{len(ts.choices)} choices, {len(ts.specs)} specs)", file=sys.stderr)
    else:
        sys.stdout.write(text)
    if args.provenance:
        import json

        pv = Path(args.provenance)
        _refuse_input(pv, args.file)
        pv.write_text(json.dumps({k: v.to_json() for k, v in ts.provenance.items()}, indent=1), encoding="utf-8")
    return 0
