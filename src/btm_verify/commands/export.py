"""`btm-verify export MODEL.bt --format btcpp [-o TREE.xml]`: the tree as
BehaviorTree.CPP 4 XML, Groot 2 compatible (docs/btcpp-import.md).

Every node kind with a BT.CPP counterpart is written; a py_trees kind is a
located error naming the node. Without -o the XML goes to stdout; -o follows
outputs.py (never over an input of the model, never over a file btm-verify
did not write unless --force).
"""
from __future__ import annotations

import sys

from .. import api
from ..outputs import Outputs
from ._shared import add_force_argument


def add_arguments(p):
    p.add_argument("file", help="the .bt model (or a BT.CPP XML file, imported first)")
    p.add_argument("--format", choices=["btcpp"], default="btcpp",
                   help="btcpp: BehaviorTree.CPP 4 XML (the only format so far)")
    p.add_argument("-o", "--output", metavar="TREE.xml", help="write here instead of stdout")
    add_force_argument(p)


def run(args) -> int:
    from ..btcpp import export_xml

    model = api.load(args.file)
    text = export_xml(model, source=args.file)
    if not args.output:
        sys.stdout.write(text)
        return 0
    outputs = Outputs.for_model(model, force=args.force)
    out = outputs.file(args.output, "-o")
    outputs.write_text(out, text)
    print(f"wrote {out} (BehaviorTree.CPP 4 XML)", file=sys.stderr)
    return 0
