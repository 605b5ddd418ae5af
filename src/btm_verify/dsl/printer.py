"""Checked expressions back to DSL text (for messages and `ltl2ba --model`).

Defines are already substituted and `clamp` is min/max, so the text is the
condition as the checker sees it; it parses back to an equal expression.
"""
from __future__ import annotations

import itertools

from ..semantics import ExprVisitor
from . import model as m
from .valueset import Span

_INFIX = {"+": "+", "-": "-", "*": "*", "div": "div", "mod": "mod", "==": "==", "!=": "!=",
          "<": "<", "<=": "<=", ">": ">", ">=": ">=", "and": "and", "or": "or",
          "implies": "->", "iff": "<->"}


def _value(v) -> str:
    return ("true" if v else "false") if isinstance(v, bool) else str(v)


def _item(cols) -> str:
    return cols[0] if len(cols) == 1 else "(" + ", ".join(cols) + ")"


def _members(members) -> str:
    """A set literal; a ValueSet's written boxes stay ranges (`{0..1000000000}`), never enumerated."""
    points = getattr(members, "cover_points", members)
    items = [_item([_value(v) for v in t]) for t in sorted(points, key=repr)]
    for box in getattr(members, "cover", ()):  # as written (clipped), ranges kept
        # a column of several bool/enum values becomes one item per value (few of them)
        cols = [[f"{c.lo}..{c.hi}" if c.lo != c.hi else str(c.lo)] if isinstance(c, Span)
                else sorted(map(_value, c)) for c in box]
        items += [_item(list(combo)) for combo in itertools.product(*cols)]
    return "{" + ", ".join(items) + "}"


class _Printer(ExprVisitor):
    """Model expression → DSL text; an unknown expression kind raises InternalError."""

    def visit_Lit(self, e):
        return _value(e.value)

    def visit_Var(self, e):
        return e.name

    def visit_Unary(self, e):
        arg = self.visit(e.arg)
        return {"not": f"not ({arg})", "neg": f"-({arg})", "abs": f"abs({arg})"}[e.op]

    def visit_Binary(self, e):
        if e.op in ("min", "max"):
            return f"{e.op}({self.visit(e.left)}, {self.visit(e.right)})"
        return f"({self.visit(e.left)} {_INFIX[e.op]} {self.visit(e.right)})"

    def visit_Ite(self, e):
        return f"(if {self.visit(e.cond)} then {self.visit(e.then)} else {self.visit(e.other)})"

    def visit_InSet(self, e):
        left = self.visit(e.elems[0]) if len(e.elems) == 1 else "(" + ", ".join(map(self.visit, e.elems)) + ")"
        return f"({left} in {_members(e.members)})"

    def visit_TableCall(self, e):
        return f"{e.table}({', '.join(map(self.visit, e.args))})"

    def visit_NodeStatus(self, e):
        return f"{e.status}({e.node})"

    def visit_Stage(self, e):
        return f"after({e.name})" if e.at is None else f"after({e.name}, {e.at})"


_PRINTER = _Printer()


def expr_text(e: m.Expr) -> str:
    """The DSL text of a checked expression (parses back to an equal one)."""
    return _PRINTER.visit(e)
