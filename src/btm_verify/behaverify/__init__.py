"""BehaVerify .tree files to .bt models (`btm-verify import MODEL.tree`, `check MODEL.tree`).

parse.py runs BehaVerify's own parser (the optional `behaverify` package, in a
subprocess) and reads its model back as JSON; translate.py and its mixins
(decls, leaves, tree, exprs) write readable .bt text; load_tree checks that
text with the ordinary .bt checker. docs/migrating-from-behaverify.md lists
every construct and the semantic differences.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Imported:
    """The .bt text of an imported .tree file."""

    file: Path
    text: str


def import_text(path) -> Imported:
    """The .bt translation of the BehaVerify model at `path` (a located BtmError if it has no counterpart)."""
    from .parse import parse_tree
    from .translate import Translator

    data = parse_tree(path)
    lines = Translator(data, str(path)).lines()
    return Imported(Path(path), "\n".join(lines) + "\n")


def load_tree(path, spec_files=()):
    """The checked model of a BehaVerify .tree file (translated, then checked as .bt)."""
    import dataclasses

    from ..dsl import loads

    import sys

    imp = import_text(path)
    # BehaVerify models hold table-shaped DEFINEs (the paper drone's policy: a case of ~600
    # arms) that become nested conditionals; the recursive visitors of dsl/ and ir/ need
    # more frames than Python's default 1000 for them.
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))
    base = str(Path(path).resolve().parent)
    kw = {"spec_files": list(spec_files)} if spec_files else {}
    model = loads(imp.text, file=f"{path} (imported)", base_dir=base, **kw)
    return dataclasses.replace(model, file=str(path))
