"""Parse a BehaVerify .tree file with BehaVerify's own grammar and print it as JSON.

Runs in a Python that has PyPI `behaverify` 1.0.0 (the optional extra
`btm-verify[behaverify]`, or BehaVerify's own virtual environment): it
imports nothing from btm_verify, so `python dump.py MODEL.tree` works there.

BehaVerify's metamodel (behaverify/data/metamodel/behaverify.tx, textX) parses
the file and BehaVerify's validator (check_grammar.validate_model) checks it,
so a model BehaVerify rejects is rejected here with BehaVerify's message.
The textX objects are printed as plain JSON: each object is
``{"_": CLASS, "_at": [line, col], attr: value, ...}``, a cross-reference is
``{"_ref": NAME, "_": CLASS}``; strings, numbers, booleans and lists as they are.
On an error the output is ``{"error": MESSAGE, "_at": [line, col] | null}``.
"""
from __future__ import annotations

import contextlib
import json
import os
import sys


def _metamodel_file() -> str:
    import behaverify

    return os.path.join(os.path.dirname(behaverify.__file__), "data", "metamodel", "behaverify.tx")


def _plain(obj, seen):
    from textx import get_location

    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, list):
        return [_plain(x, seen) for x in obj]
    cls = type(obj)
    out = {"_": cls.__name__}
    try:
        loc = get_location(obj)
        out["_at"] = [loc["line"], loc["col"]]
    except Exception:  # objects without a position (rare): no location
        out["_at"] = None
    for name, attr in getattr(cls, "_tx_attrs", {}).items():
        value = getattr(obj, name, None)
        if attr.cont:
            out[name] = _plain(value, seen)
        elif isinstance(value, list):
            out[name] = [{"_ref": getattr(v, "name", None), "_": type(v).__name__} for v in value]
        elif value is not None:
            out[name] = {"_ref": getattr(value, "name", None), "_": type(value).__name__}
        else:
            out[name] = None
    return out


def dump(path: str) -> dict:
    """The parsed, validated model at `path` as plain data (see the module doc)."""
    from behaverify.check_grammar import validate_model

    with contextlib.redirect_stdout(sys.stderr):
        model, _variables, _constants, _enums = validate_model(_metamodel_file(), path, 1000)
    return _plain(model, set())


def _error(exc) -> dict:
    line = getattr(exc, "line", None)
    col = getattr(exc, "col", None)
    msg = getattr(exc, "message", None) or str(exc)
    if hasattr(exc, "last_message"):  # BehaVerify's BTreeException
        msg = exc.last_message
    return {"error": " ".join(str(msg).split()), "_at": [line, col] if line else None}


def main(argv) -> int:
    sys.setrecursionlimit(10000)
    try:
        data = dump(argv[1])
    except Exception as exc:  # every BehaVerify/textX failure becomes one JSON error
        data = _error(exc)
    json.dump(data, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
