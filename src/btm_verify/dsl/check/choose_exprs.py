"""`x := any {y, z + 1, 3}`: a nondeterministic choice among expressions.

A set after `any` whose elements read variables (directly or through a
define) becomes `model.ChooseExpr`: each option is typed like the right side
of an assignment to x (in x's domain, located errors), and the choice picks
an option index each tick. A set of constants stays a `Choose`.
"""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from .common import _err


class ChooseExprs:
    """Part of `Checker` (used by `Statements._stmts`)."""

    def _choice_of_exprs(self, values) -> bool:
        return isinstance(values, P.SetE) and any(
            not isinstance(it, P.RangeE) and self._reads_variable(it) for it in values.items)

    def _choose_expr(self, s: P.SChoose, var: m.Variable, sid: str, choice: str, ctx) -> m.ChooseExpr:
        options = []
        for it in s.values.items:
            if isinstance(it, (P.RangeE, P.TupleE)):
                raise _err("a choice among expressions lists single values", it.loc,
                           "write each value: any {y, 0, 1} (ranges only in a set of constants)")
            e = self._expr_for(it, ctx, var.type)
            self._assignable(e, var, it.loc)
            options.append(e)
        self._forget([s.var])
        return m.ChooseExpr(sid, s.var, tuple(options), choice, s.loc)
