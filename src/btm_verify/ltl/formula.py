"""Temporal formulas over opaque atoms.

An `Atom` carries any hashable payload: a name such as ``"p0"`` for the
translator, or a checked DSL condition for specs and monitors. This module
knows nothing of the DSL (ltl/ never imports dsl/).

LTL operators: X (next), G (globally), F (finally), U (until), R (release,
LTL2BA's V), W (weak until). CTL: a path quantifier A/E applied to one of
X, G, F, U. Boolean: not, and, or, implies, iff, true, false.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Hashable, Iterator


class Formula:
    """Base class of all temporal formulas (frozen dataclasses, hashable)."""

    def children(self) -> tuple["Formula", ...]:
        return ()


@dataclass(frozen=True)
class Const(Formula):
    value: bool


TRUE = Const(True)
FALSE = Const(False)


@dataclass(frozen=True)
class Atom(Formula):
    payload: Hashable


@dataclass(frozen=True)
class Not(Formula):
    arg: Formula

    def children(self):
        return (self.arg,)


@dataclass(frozen=True)
class BinOp(Formula):
    """op is one of 'and', 'or', 'implies', 'iff', 'U', 'R', 'W'."""

    op: str
    left: Formula
    right: Formula

    def children(self):
        return (self.left, self.right)


@dataclass(frozen=True)
class UnOp(Formula):
    """op is one of 'X', 'G', 'F'."""

    op: str
    arg: Formula

    def children(self):
        return (self.arg,)


@dataclass(frozen=True)
class PathQ(Formula):
    """CTL path quantifier: quant 'A' or 'E' over an UnOp (X/G/F) or a BinOp 'U'."""

    quant: str
    path: Formula

    def children(self):
        return (self.path,)


BOOLEAN_OPS = {"and", "or", "implies", "iff"}
TEMPORAL_BINARY = {"U", "R", "W"}
TEMPORAL_UNARY = {"X", "G", "F"}


def atoms(f: Formula) -> Iterator[Atom]:
    """All atoms of f, left to right, with repetitions."""
    if isinstance(f, Atom):
        yield f
    for c in f.children():
        yield from atoms(c)


def is_temporal(f: Formula) -> bool:
    """True if f contains a temporal operator or path quantifier."""
    if isinstance(f, (UnOp, PathQ)) or (isinstance(f, BinOp) and f.op in TEMPORAL_BINARY):
        return True
    return any(is_temporal(c) for c in f.children())


def map_atoms(f: Formula, fn: Callable[[Any], Formula]) -> Formula:
    """Rebuild f with every Atom(payload) replaced by fn(payload)."""
    if isinstance(f, Atom):
        return fn(f.payload)
    if isinstance(f, Const):
        return f
    if isinstance(f, Not):
        return Not(map_atoms(f.arg, fn))
    if isinstance(f, BinOp):
        return BinOp(f.op, map_atoms(f.left, fn), map_atoms(f.right, fn))
    if isinstance(f, UnOp):
        return UnOp(f.op, map_atoms(f.arg, fn))
    if isinstance(f, PathQ):
        return PathQ(f.quant, map_atoms(f.path, fn))
    raise TypeError(f)
