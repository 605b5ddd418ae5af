"""Checked expressions back to DSL text (for messages and `ltl2ba --model`).

Defines are already substituted and `clamp` is min/max, so the text is the
condition as the checker sees it; it parses back to an equal expression.
"""
from __future__ import annotations

import itertools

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
    """A set literal; a ValueSet's boxes stay ranges (`{0..1000000000}`), never enumerated."""
    points = getattr(members, "points", members)
    items = [_item([_value(v) for v in t]) for t in sorted(points, key=repr)]
    for box in getattr(members, "boxes", ()):
        # a column of several bool/enum values becomes one item per value (few of them)
        cols = [[f"{c.lo}..{c.hi}"] if isinstance(c, Span) else sorted(map(_value, c)) for c in box]
        items += [_item(list(combo)) for combo in itertools.product(*cols)]
    return "{" + ", ".join(items) + "}"


def expr_text(e: m.Expr) -> str:
    if isinstance(e, m.Lit):
        return ("true" if e.value else "false") if isinstance(e.value, bool) else str(e.value)
    if isinstance(e, m.Var):
        return e.name
    if isinstance(e, m.Unary):
        arg = expr_text(e.arg)
        return {"not": f"not ({arg})", "neg": f"-({arg})", "abs": f"abs({arg})"}[e.op]
    if isinstance(e, m.Binary):
        if e.op in ("min", "max"):
            return f"{e.op}({expr_text(e.left)}, {expr_text(e.right)})"
        return f"({expr_text(e.left)} {_INFIX[e.op]} {expr_text(e.right)})"
    if isinstance(e, m.Ite):
        return f"(if {expr_text(e.cond)} then {expr_text(e.then)} else {expr_text(e.other)})"
    if isinstance(e, m.InSet):
        left = expr_text(e.elems[0]) if len(e.elems) == 1 else "(" + ", ".join(map(expr_text, e.elems)) + ")"
        return f"({left} in {_members(e.members)})"
    if isinstance(e, m.TableCall):
        return f"{e.table}({', '.join(map(expr_text, e.args))})"
    if isinstance(e, m.NodeStatus):
        return f"{e.status}({e.node})"
    raise TypeError(f"not an expression: {e!r}")
