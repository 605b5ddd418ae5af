"""Expressions of the checked model (each carries its type), and the one variables-read walker."""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Union

from ...errors import Location
from ...semantics import ExprVisitor
from .types import BOOL, Type


@dataclass(frozen=True)
class Expr:
    """Base of expressions. Subclasses set `type`; `loc` is excluded from equality."""


@dataclass(frozen=True)
class Lit(Expr):
    value: Union[int, bool, str]
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Var(Expr):
    """A blackboard or environment variable (its latest stage in the tick)."""

    name: str
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Unary(Expr):
    """op: 'not' (bool), 'neg' (int), 'abs' (int)."""

    op: str
    arg: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Binary(Expr):
    """op: '+', '-', '*', 'div', 'mod', 'min', 'max' (int → int);
    '==', '!=' (any equal types → bool); '<', '<=', '>', '>=' (int → bool);
    'and', 'or', 'implies', 'iff' (bool → bool).

    `div` truncates toward zero and `mod` takes the dividend's sign (as C and
    NuSMV 2.5.4 do); dividing by zero is rejected by the checker when the
    divisor's range contains 0.
    """

    op: str
    left: Expr
    right: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Ite(Expr):
    cond: Expr
    then: Expr
    other: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class InSet(Expr):
    """`(e1, ..., ek) in S` for a constant set S of k-tuples (k = 1: plain values).

    `members` is a set of tuples, even for k = 1: a `valueset.ValueSet` from
    the checker (the boxes as written, `.cover`, plus `.cover_points`; ranges
    are never enumerated unless the set is counted or iterated), or any
    frozenset of tuples. The checker clips it to what the left side can
    take, so it has at most `limits.MAX_DOMAIN` members.
    """

    elems: tuple[Expr, ...]
    members: frozenset  # or a ValueSet (a collections.abc.Set of tuples)
    type: Type = BOOL
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Stage(Expr):
    """Only in specs: variable `name` at a stage of the tick taken from the
    current state. `at` None: its value at the end of the tick (`after(x)`,
    `x'`: the next state's value); `at` a node id: its value right after that
    node's place in the tick (`after(x, n)`): the stages written by n and every
    node ticked before it (n ticked several times in the tick by a BT.CPP
    loop: after its last run); when n is not ticked in this tick, the value at
    that point anyway (what the nodes before it wrote). Without `after`, a
    spec reads the value before the tick."""

    name: str
    type: Type
    at: str | None = None
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class TableCall(Expr):
    """Lookup `table(args...)`; see `Table`."""

    table: str
    args: tuple[Expr, ...]
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class NodeStatus(Expr):
    """Only in specs: `success(n)`, `failure(n)`, `running(n)` — node n returned
    that status in the tick taken from the current state; `active(n)` — n was
    ticked in it. `node` is the node's unique id (see `Node.id`)."""

    status: str  # 'success' | 'failure' | 'running' | 'active'
    node: str
    type: Type = BOOL
    loc: Location | None = field(default=None, compare=False)


class VariablesRead(ExprVisitor):
    """The one "which variables does this read" walker over model expressions.

    `vars` maps each variable read to its first `Var`, in order of first
    appearance; table arguments are read, node-status atoms read no variable.
    Subclasses override `visit_TableCall` / `visit_NodeStatus` to treat those
    differently (as opaque inputs, or as an error)."""

    def __init__(self):
        self.vars: dict = {}

    def visit_Lit(self, e):
        pass

    def visit_Var(self, e):
        self.vars.setdefault(e.name, e)

    def visit_Unary(self, e):
        self.visit(e.arg)

    def visit_Binary(self, e):
        self.visit(e.left)
        self.visit(e.right)

    def visit_Ite(self, e):
        self.visit(e.cond)
        self.visit(e.then)
        self.visit(e.other)

    def visit_InSet(self, e):
        for x in e.elems:
            self.visit(x)

    def visit_TableCall(self, e):
        for x in e.args:
            self.visit(x)

    def visit_NodeStatus(self, e):
        pass

    def visit_Stage(self, e):  # a stage of the tick may be the pre-tick value: counted as read
        self.vars.setdefault(e.name, Var(e.name, e.type, e.loc))


def variables_read(*exprs) -> dict:
    """Variable name -> its first `Var`, over every expression (None ignored)."""
    v = VariablesRead()
    for e in exprs:
        if e is not None:
            v.visit(e)
    return v.vars


def subexpressions(e: Expr):
    """`e` and every expression inside it, in pre-order (fields that hold an
    `Expr` or a tuple of them)."""
    yield e
    for f in fields(e):
        v = getattr(e, f.name)
        for x in v if isinstance(v, tuple) else (v,):
            if isinstance(x, Expr):
                yield from subexpressions(x)
