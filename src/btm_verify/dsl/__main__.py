"""`python -m btm_verify.dsl FILE...`: parse and check models, print a summary.

Exit 0 if every file is fine, 2 on the first error (one line, as the CLI)."""
from __future__ import annotations

import sys

from ..errors import BtmError
from . import load
from .model import walk


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        print("usage: python -m btm_verify.dsl FILE.bt ...", file=sys.stderr)
        return 2
    for path in argv:
        try:
            model = load(path)
        except BtmError as exc:
            print(exc.one_line(), file=sys.stderr)
            return 2
        nodes = list(walk(model.root))
        print(f"{path}: model {model.name}: {len(model.variables)} variables, {len(nodes)} nodes, "
              f"{len(model.monitors)} monitors, {len(model.tables)} tables, {len(model.specs)} specs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
