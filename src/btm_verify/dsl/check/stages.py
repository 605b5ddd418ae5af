"""Spec expressions over the stages of a tick, and counting conditions.

* `after(e)` / `e'`: every variable read in `e` is read at the end of the
  tick (the next state's value); `after(e, n)`: right after node n's place in
  the tick (`model.Stage`). Only in specs (the tick is the one taken from the
  state the spec is judged in); a plain variable in a spec is its value
  before the tick, as everywhere else.
* `count(c1, c2, …)`: how many of the conditions hold (0..k), an integer
  expression `(if c1 then 1 else 0) + …`.

`after` and `count` are built-in only while the model declares no table of
that name (a model's own `count` variable or table keeps working).
"""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from .common import _err


class Stages:
    """Part of `Checker` (called from `Expressions._e_Call`)."""

    _stage_at: tuple | None = None  # (node id | None,) while typing the inside of after(…)

    def _e_after(self, ast: P.Call, ctx) -> m.Expr:
        if not getattr(ctx, "stages", False):
            raise _err(f"after(…) can only be used in specs, not in {ctx.where}", ast.loc,
                       "statements and monitors already read the latest stage; a spec reads "
                       "the value before the tick, after(x) the value at its end")
        if self._stage_at is not None:
            raise _err("after(…) inside after(…)", ast.loc, "write after(…) once around the expression")
        if len(ast.args) not in (1, 2):
            raise _err("after takes an expression and optionally a node: after(x) or after(x, node)",
                       ast.loc)
        at = None
        if len(ast.args) == 2:
            ref = ast.args[1]
            if not isinstance(ref, P.Name):
                raise _err("the second argument of after(…) is the name of a node", ref.loc,
                           "write after(x, node_name) or after(x, node_name@2)")
            at = self._node_id(ref.name, ref.loc)
        self._stage_at = (at,)
        try:
            return self._expr(ast.args[0], ctx)
        finally:
            self._stage_at = None

    def _stage_var(self, var: m.Variable, loc) -> m.Expr:
        """A variable read inside after(…) (see `_e_Name`)."""
        return m.Stage(var.name, var.type, self._stage_at[0], loc)

    def _node_id(self, ref: str, loc) -> str:
        """The node id a spec names: an id (`bump@2`) or a name (its first copy)."""
        if ref in self.all_ids:
            return ref
        if ref in self.node_ids:
            return self.node_ids[ref][0]
        d = self.decls.get(ref)
        if d is not None and d[0] in ("check", "env_check", "action", "subtree"):
            raise _err(f"{d[0]} '{ref}' is not part of the tree", loc,
                       "use it in the `tree` or refer to a node that is")
        raise self._undefined(ref, loc, "node", pool=sorted(self.all_ids))

    def _e_count(self, ast: P.Call, ctx) -> m.Expr:
        if not ast.args:
            raise _err("count needs at least one condition: count(a, b, …)", ast.loc)
        acc = None
        for a in ast.args:
            c = self._bool(a, ctx)
            one = m.Lit(1, m.IntType(1, 1), a.loc)
            zero = m.Lit(0, m.IntType(0, 0), a.loc)
            term = (one if c.value else zero) if isinstance(c, m.Lit) else m.Ite(c, one, zero, m.IntType(0, 1), a.loc)
            acc = term if acc is None else self._binary("+", acc, term, ast.loc)
        return acc
