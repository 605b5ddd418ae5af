"""Helpers shared by the checker's parts: errors, type words, value tests, contexts."""
from __future__ import annotations

from ...errors import BtmError
from ...semantics import ACTIVE, NODE_STATUSES, in_domain
from .. import model as m
from ..valueset import Span

BUILTIN_FUNCS = {"min", "max", "abs", "clamp"}
STATUS_FUNCS = {s.value for s in NODE_STATUSES} | {ACTIVE}  # success(n) … skipped(n), active(n) in specs
RESERVED = BUILTIN_FUNCS | STATUS_FUNCS | {"Status", "Verdict"}


def _err(msg, loc, hint=None):
    return BtmError(msg, loc, hint)


def _tname(t) -> str:
    if isinstance(t, m.IntType):
        return "an integer" if t.lo != t.hi else f"the integer {t.lo}"
    if isinstance(t, m.BoolType):
        return "a boolean"
    if isinstance(t, m.EnumType):
        return f"a {t.name} value"
    if isinstance(t, m.TupleType):
        return f"a {len(t.elems)}-tuple"
    return str(t)


def _kind(t) -> str:
    return "int" if isinstance(t, m.IntType) else "bool" if isinstance(t, m.BoolType) else (
        t.name if isinstance(t, m.EnumType) else "tuple")


def _a(word: str) -> str:
    return ("an " if word[0] in "aeiou" else "a ") + word


def _value_type(v):
    if isinstance(v, bool):
        return m.BOOL
    if isinstance(v, int):
        return m.IntType(v, v)
    raise TypeError(v)


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, tuple):
        if len(v) == 1:
            return _fmt(v[0])
        return "(" + ", ".join(_fmt(x) for x in v) + ")"
    return str(v)


def _in_domain(value, t) -> bool:
    return in_domain(t, value)


class Ctx:
    """Where an expression is: what it may read."""

    def __init__(self, where: str, vars=True, env=True, status=False, const=False, stages=False):
        self.where = where
        self.vars = vars
        self.env = env
        self.status = status
        self.const = const
        self.stages = stages  # after(x) allowed (specs: check/stages.py)


CONST_CTX = Ctx("a constant", vars=False, env=False)


def type_column(t):
    """The values of a (non-tuple) type as a ValueSet column, without enumerating."""
    if isinstance(t, m.IntType):
        return Span(t.lo, t.hi)
    return frozenset(t.values())


def domain_values(t):
    """Every value of a type, in its order: a lazy `range` for integers, else a tuple."""
    if isinstance(t, m.IntType):
        return range(t.lo, t.hi + 1) if t.sparse is None else t.sparse
    return tuple(t.values())


def value_column(v):
    """One value as a ValueSet column."""
    return Span(v, v) if isinstance(v, int) and not isinstance(v, bool) else frozenset({v})


def input_file(base_dir, file: str, loc, what: str):
    """The path of a file the model reads (`from "…"`, `never "…"`), relative
    to the model's folder; a missing file or a folder is a located error.
    Paths may leave the model's folder (docs/language.md, "Files a model reads")."""
    path = base_dir / file
    if path.is_dir():
        raise _err(f"{what} \"{file}\" is a folder, not a file ({path})", loc,
                   "name the file inside it")
    if not path.is_file():
        raise _err(f"{what} \"{file}\" not found (looked for {path})", loc,
                   "the path is relative to the model's folder")
    return path
