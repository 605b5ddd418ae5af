"""`btm-verify import TREE.xml [-o TREE.bt] [--nodes FILE] [--leaves FILE.bt]`:
BehaviorTree.CPP 3/4 XML to a readable, checkable .bt model (docs/btcpp-import.md);
`btm-verify import MODEL.tree [-o MODEL.bt]`: a BehaVerify model
(docs/migrating-from-behaverify.md). pipeline.foreign_format dispatches by suffix.

Without -o the .bt text goes to stdout. The output follows outputs.py: never
over an input (the XML, node libraries, the leaves file), never over a file
btm-verify did not write unless --force.
"""
from __future__ import annotations

import sys

from ..outputs import Outputs
from ._shared import add_force_argument, add_nodes_arguments


def add_arguments(p):
    p.add_argument("file", help="the BehaviorTree.CPP XML file, or a BehaVerify .tree file")
    p.add_argument("-o", "--output", metavar="TREE.bt", help="write here instead of stdout")
    add_nodes_arguments(p)
    add_force_argument(p)


def run(args) -> int:
    from ..pipeline import foreign_format

    if foreign_format(args.file) == "behaverify":
        return _run_behaverify(args)
    from ..btcpp import import_text

    imp = import_text(args.file, nodes=args.nodes, leaves=args.leaves)
    if not args.output:
        sys.stdout.write(imp.text)
        return 0
    outputs = Outputs([args.file, *args.nodes, args.leaves], force=args.force)
    out = outputs.file(args.output, "-o")
    outputs.write_text(out, imp.text)
    print(f"wrote {out} ({len(imp.leaf_ids)} leaves, {len(imp.lines)} lines)", file=sys.stderr)
    return 0


def _run_behaverify(args) -> int:
    """A BehaVerify .tree file to .bt (behaverify/, docs/migrating-from-behaverify.md)."""
    from ..behaverify import import_text
    from ..errors import BtmError

    if args.nodes or args.leaves:
        raise BtmError("--nodes and --leaves are for BT.CPP XML, not a BehaVerify .tree file",
                       hint="leave them out")
    outputs = Outputs([args.file], force=args.force)
    out = outputs.file(args.output, "-o") if args.output else None  # refused before BehaVerify runs
    imp = import_text(args.file)
    if out is None:
        sys.stdout.write(imp.text)
        return 0
    outputs.write_text(out, imp.text)
    print(f"wrote {out} ({len(imp.text.splitlines())} lines)", file=sys.stderr)
    return 0
