"""`btm-verify smv FILE [-o OUT.smv]`: write the .smv model of a .bt file.

The same lowering `check` uses (btm_verify.api.lower): monitors named by
--without-monitor are removed first, the others are built in the chosen
encoding, the model is lowered to the transition-system IR and rendered.
Without -o the text goes to stdout. Outputs follow outputs.py: never over an
input, never over a file btm-verify did not write (unless --force).
"""
from __future__ import annotations

import json
import sys

from .. import api
from ..outputs import JSON_FIELD, GENERATOR, Outputs
from ._shared import add_force_argument, add_model_arguments, model_kwargs


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("-o", "--output", metavar="OUT.smv", help="write here instead of stdout")
    p.add_argument("--provenance", metavar="PATH", help="also write the symbol provenance map as JSON")
    add_force_argument(p)


def run(args) -> int:
    lowered = api.lower(args.file, **model_kwargs(args))
    ts, text = lowered.ts, lowered.smv
    outputs = Outputs.for_model(lowered.model, force=args.force)
    out = outputs.file(args.output, "-o") if args.output else None
    pv = outputs.file(args.provenance, "--provenance") if args.provenance else None
    if out is not None:
        outputs.write_text(out, text)
        print(f"wrote {out} ({len(text.splitlines())} lines, {len(ts.state_vars)} state variables, "
              f"{len(ts.choices)} choices, {len(ts.specs)} specs)", file=sys.stderr)
    else:
        sys.stdout.write(text)
    if pv is not None:
        doc = {JSON_FIELD: GENERATOR, "symbols": {k: v.to_json() for k, v in ts.provenance.items()}}
        outputs.write_text(pv, json.dumps(doc, indent=1))
    return 0
