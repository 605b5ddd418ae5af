"""The .bt modelling language: grammar (bt.lark), parser, semantic checker.

    from btm_verify.dsl import load, loads
    model = load("models/examples/counter.bt")     # -> dsl.model.Model
    model = loads(text, file="<string>")

Both raise `BtmError` (with file:line:col and a hint) for anything wrong in
the model; no other exception escapes for bad input.
"""
from __future__ import annotations

from pathlib import Path

from ..errors import BtmError, Location
from ..gc_pause import paused_gc
from .model import Model

__all__ = ["load", "loads", "Model"]


def loads(text: str, file: str = "<string>", base_dir: str | Path | None = None, spec_files=()) -> Model:
    """Parse and check model text. Relative table/never-claim/imported spec files
    are looked up in `base_dir` (default: the folder of `file`, or the current
    folder); the specs of `spec_files` are added (dsl/spec_files.py)."""
    from .check import check
    from .parser import parse
    from .spec_files import with_spec_files

    if text.startswith("\ufeff"):  # a UTF-8 byte order mark (Windows editors write one)
        text = text[1:]
    if base_dir is None:
        base_dir = Path(file).parent if file and not file.startswith("<") else Path.cwd()
    try:
        with paused_gc():  # millions of small objects, no cycles worth collecting meanwhile
            return check(with_spec_files(parse(text, file), Path(base_dir), spec_files), file, Path(base_dir))
    except RecursionError:
        raise BtmError("the model is nested too deeply", Location(file, 1, 1),
                       "split deep expressions or trees into defines or subtrees") from None


def load(path: str | Path, spec_files=()) -> Model:
    """Read, parse and check a .bt file (plus the specs of `spec_files`)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BtmError(f"no such model file: {p}", None, "check the path") from None
    except IsADirectoryError:
        raise BtmError(f"{p} is a folder, not a model file", None) from None
    except UnicodeDecodeError as exc:
        raise BtmError(f"{p} is not UTF-8 text ({exc.reason} at byte {exc.start})",
                       Location(str(p), 1, 1)) from None
    except OSError as exc:
        raise BtmError(f"cannot read {p}: {exc.strerror}", None) from None
    return loads(text, str(p), p.parent, spec_files)
