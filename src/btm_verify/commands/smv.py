"""`btm-verify smv FILE [-o OUT.smv]`: write the .smv model of a .bt file.

The same lowering `check` uses: monitors named by --without-monitor are
removed first, the others are built in the chosen encoding, the model is
lowered to the transition-system IR and rendered. Without -o the text goes to
stdout. The input file is never overwritten.
"""
from __future__ import annotations

import sys
from pathlib import Path

from ..errors import BtmError
from ..pipeline import add_model_arguments, lower_model, output_path


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("-o", "--output", metavar="OUT.smv", help="write here instead of stdout")
    p.add_argument("--provenance", metavar="PATH", help="also write the symbol provenance map as JSON")


def run(args) -> int:
    lowered = lower_model(args)
    ts, text = lowered.ts, lowered.smv
    if args.output:
        out = output_path(args.output, [args.file])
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

        pv = output_path(args.provenance, [args.file, args.output])
        pv.write_text(json.dumps({k: v.to_json() for k, v in ts.provenance.items()}, indent=1), encoding="utf-8")
    return 0
