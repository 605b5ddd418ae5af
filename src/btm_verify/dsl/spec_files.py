"""Spec files (`specs/drone.spec`): named specs shared by several models.

A spec file holds only `spec NAME = invariant|ltl|ctl …` and `lemma NAME = …`
declarations (and comments), in the same syntax as in a model. Its specs join a model's in two
ways, both before the model is checked, so that each spec is checked against
the model it is applied to:

* the model says ``import specs "path"`` (relative to the model's folder);
* the caller passes ``spec_files`` to `dsl.load` (`check MODEL --specs FILE`;
  relative to the current folder).

Every location in a spec file's specs names the spec file, so a syntax error,
an unknown variable or a spec name the model already has is reported at
``drone.spec:LINE:COL``. A file imported twice (by path) counts once.
"""
from __future__ import annotations

import os
from pathlib import Path

from ..errors import BtmError, Location
from . import ast_nodes as P

SUFFIX_HINT = "a spec file holds only `spec NAME = invariant|ltl|ctl …` and `lemma NAME = …` declarations"


def read_spec_file(path: Path, shown: str, loc: Location | None, hint: str) -> list[P.SpecDecl]:
    """The spec declarations of the file at `path` (`shown`: how errors name it;
    `loc`: where it was asked for, for a missing file)."""
    from .parser import parse

    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise BtmError(f"no such spec file: {shown}", loc, hint) from None
    except IsADirectoryError:
        raise BtmError(f"the spec file {shown} is a folder", loc, hint) from None
    except UnicodeDecodeError as exc:
        raise BtmError(f"the spec file {shown} is not UTF-8 text ({exc.reason} at byte {exc.start})",
                       Location(shown, 1, 1)) from None
    except OSError as exc:
        raise BtmError(f"cannot read the spec file {shown}: {exc.strerror}", loc) from None
    ast = parse(text, shown)
    if ast.header is not None:
        raise BtmError("a spec file has no `model` header", ast.header.loc, SUFFIX_HINT)
    for d in ast.decls:
        if not isinstance(d, P.SpecDecl):
            word = "import" if isinstance(d, P.ImportDecl) else type(d).__name__.removesuffix("Decl").lower()
            raise BtmError(f"a {word} declaration in a spec file", d.loc, SUFFIX_HINT)
    return list(ast.decls)


def with_spec_files(ast: P.ModelAst, base_dir: Path, spec_files=()) -> P.ModelAst:
    """`ast` with each `import specs "…"` replaced by that file's specs, and the
    specs of `spec_files` appended (see module doc)."""
    seen: set[str] = set()

    def take(path: Path, shown: str, loc, hint: str) -> list:
        real = os.path.realpath(path)
        if real in seen:
            return []
        seen.add(real)
        return read_spec_file(path, shown, loc, hint)

    decls = []
    for d in ast.decls:
        if not isinstance(d, P.ImportDecl):
            decls.append(d)
            continue
        if d.what != "specs":
            raise BtmError(f"`import {d.what}`: only spec files can be imported", d.loc,
                           'write `import specs "file.spec"`')
        path = Path(d.file) if os.path.isabs(d.file) else base_dir / d.file
        decls += take(path, str(path), d.file_loc, "the path is relative to the model's folder")
    for f in spec_files:
        decls += take(Path(f), str(f), None, "check the path given to --specs")
    return P.ModelAst(ast.file, ast.header, decls)
