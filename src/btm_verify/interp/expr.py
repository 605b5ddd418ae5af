"""Evaluation of checked `dsl.model` expressions.

`compile_expr(e, tables)` turns an `Expr` into a Python closure
``fn(values, statuses) -> value``: ``values`` maps variable names to their
current stage, ``statuses`` maps node ids to the status of the tick being
judged (only `NodeStatus`, which appears in specs only, reads it).

Integer division truncates toward zero and `mod` takes the dividend's sign
(C, NuSMV 2.5.4): ``-7 div 2 = -3``, ``-7 mod 2 = -1``, ``7 mod -2 = 1``.
"""
from __future__ import annotations

from typing import Callable

from ..dsl import model as m
from ..errors import InternalError
from ..semantics import ACTIVE, BINARY_OPS, EvalError, ExprVisitor, c_div, c_mod
from ..semantics import in_domain as _in_domain


# The operators are the shared ones (semantics/); the interpreter keeps its own
# copy of the tree semantics only.
div_trunc, mod_trunc = c_div, c_mod

_INT_OPS = {o.symbol: o.fn for o in BINARY_OPS if o.symbol not in ("and", "or", "implies")}

Fn = Callable[[dict, dict], object]


def compile_expr(e: m.Expr, tables: dict) -> Fn:
    """Compile `e` (see module doc)."""
    return _Compiler(tables).visit(e)


class _Compiler(ExprVisitor):
    """One closure per expression kind; `tables` maps table names to `m.Table`s."""

    def __init__(self, tables: dict):
        self.tables = tables

    def generic_visit(self, e, *args, **kw):
        raise InternalError(f"interpreter: cannot evaluate {type(e).__name__}")

    def visit_Lit(self, e: m.Lit) -> Fn:
        v = e.value
        return lambda vals, sts: v

    def visit_Var(self, e: m.Var) -> Fn:
        return _read(e.name, f"interpreter: unknown variable {e.name!r}")

    def visit_Unary(self, e: m.Unary) -> Fn:
        a = self.visit(e.arg)
        if e.op == "not":
            return lambda vals, sts: not a(vals, sts)
        if e.op == "neg":
            return lambda vals, sts: -a(vals, sts)
        if e.op == "abs":
            return lambda vals, sts: abs(a(vals, sts))
        raise InternalError(f"interpreter: unknown unary operator {e.op!r}")

    def visit_Binary(self, e: m.Binary) -> Fn:
        a = self.visit(e.left)
        b = self.visit(e.right)
        op = e.op
        if op == "and":
            return lambda vals, sts: bool(a(vals, sts)) and bool(b(vals, sts))
        if op == "or":
            return lambda vals, sts: bool(a(vals, sts)) or bool(b(vals, sts))
        if op == "implies":
            return lambda vals, sts: (not a(vals, sts)) or bool(b(vals, sts))
        f = _INT_OPS.get(op)
        if f is None:
            raise InternalError(f"interpreter: unknown binary operator {op!r}")
        where = f" at {e.loc}" if e.loc else ""

        if op in ("div", "mod"):
            def divmod_(vals, sts):
                try:
                    return f(a(vals, sts), b(vals, sts))
                except EvalError as exc:
                    raise EvalError(f"{exc.message}{where}", e.loc) from None
            return divmod_
        return lambda vals, sts: f(a(vals, sts), b(vals, sts))

    def visit_Ite(self, e: m.Ite) -> Fn:
        c = self.visit(e.cond)
        t = self.visit(e.then)
        o = self.visit(e.other)
        return lambda vals, sts: t(vals, sts) if c(vals, sts) else o(vals, sts)

    def visit_InSet(self, e: m.InSet) -> Fn:
        elems = [self.visit(x) for x in e.elems]
        members = e.members
        return lambda vals, sts: tuple(x(vals, sts) for x in elems) in members

    def visit_TableCall(self, e: m.TableCall) -> Fn:
        try:
            table = self.tables[e.table]
        except KeyError:
            raise InternalError(f"interpreter: unknown table {e.table!r}") from None
        args = [self.visit(x) for x in e.args]

        def call(vals, sts):
            key = tuple(x(vals, sts) for x in args)
            v = table.lookup(key)
            if v is None:
                raise EvalError(f"table {table.name} has no row for {key}", e.loc)
            return v
        return call

    def visit_Stage(self, e: m.Stage) -> Fn:
        key = stage_key(e)
        return _read(key, f"interpreter: stage {key!r} evaluated without its tick")

    def visit_NodeStatus(self, e: m.NodeStatus) -> Fn:
        node, status = e.node, e.status

        def node_status(vals, sts):
            if sts is None:
                raise InternalError("node-status atom evaluated without a tick")
            s = sts.get(node)  # a status, or the frozenset of the statuses of all its runs
            if isinstance(s, frozenset):
                return bool(s) if status == ACTIVE else status in s
            return s is not None if status == ACTIVE else s == status
        return node_status


def _read(key, missing: str) -> Fn:
    """``values[key]``; a missing key is an InternalError saying `missing`."""
    def read(vals, sts):
        try:
            return vals[key]
        except KeyError:
            raise InternalError(missing) from None
    return read


def stage_key(e: m.Stage) -> tuple:
    """The key under which `Interpreter.holds` passes a stage's value (stages.py)."""
    return ("@stage", e.name, e.at)


def evaluate(e: m.Expr, values: dict, statuses: dict | None = None, tables: dict | None = None):
    """One-off evaluation (compiles each time; the interpreter caches)."""
    return compile_expr(e, tables or {})(values, statuses)


def in_domain(t: m.Type, v) -> bool:
    """v is a value of t (semantics.in_domain)."""
    return _in_domain(t, v)
