"""Statements of actions and of the environment update."""
from __future__ import annotations

from dataclasses import replace

from .. import ast_nodes as P
from .. import model as m
from .common import _err, _in_domain, _tname, domain_values


class Statements:
    """Part of `Checker`: statement ASTs → `model.Stmt`s with unique ids."""

    def _stmts(self, body, owner, ctx, counter) -> tuple:
        out = []
        for s in body:
            counter[0] += 1
            sid = f"{owner}#{counter[0]}"
            if isinstance(s, P.SAssign):
                var = self._target(s.var, s.loc)
                e = self._expr_for(s.expr, ctx, var.type)
                self._assignable(e, var, s.expr.loc)
                self._assigned_interval(s.var, e)
                out.append(m.Assign(sid, s.var, e, s.loc))
            elif isinstance(s, P.SChoose):
                var = self._target(s.var, s.loc)
                if self._choice_of_exprs(s.values):  # `any {y, z + 1}`: choose_exprs.py
                    out.append(self._choose_expr(s, var, sid, f"{owner}.{s.var}#{counter[0]}", ctx))
                    continue
                vals = domain_values(var.type) if s.values is None else self._choices(
                    s.values, var.type, f"`{s.var} := any`")
                self._forget([s.var])
                out.append(m.Choose(sid, s.var, vals, f"{owner}.{s.var}#{counter[0]}", s.loc))
            elif isinstance(s, P.SMonitor):
                var = self._target(s.var, s.loc)
                d = self.decls.get(s.monitor)
                if d is None or d[0] != "monitor":
                    if d is None:
                        raise self._undefined(s.monitor, s.monitor_loc, "monitor", pool=list(self.monitors))
                    raise _err(f"'{s.monitor}' is a {d[0]}, not a monitor", s.monitor_loc)
                if var.type != m.VERDICT:
                    raise _err(f"monitor '{s.monitor}' writes a Verdict but '{s.var}' is {var.type}",
                               s.loc, f"declare `{s.var}: Verdict = unknown` for the verdict")
                if s.mode == "test" and s.policy is not None:
                    pass  # the policy is ignored by `test`; kept for symmetry
                self.monitor_used.add(s.monitor)
                out.append(m.MonitorStmt(sid, s.var, s.monitor, s.mode, s.policy or "no_reset", s.loc))
            elif isinstance(s, P.SIf):
                c = self._bool(s.cond, ctx)
                with self._assuming([(c, True)]) as possible:
                    then = self._stmts(s.then, owner, ctx, counter)
                    then_end = self.narrow if possible else None
                with self._assuming([(c, False)]) as possible:
                    other = self._stmts(s.other, owner, ctx, counter)
                    other_end = self.narrow if possible else None
                self._after_branches(then_end, other_end)
                out.append(m.If(sid, c, then, other, s.loc))
            elif isinstance(s, P.SReturn):
                e = self._expr(s.expr, ctx)
                if e.type != m.STATUS:
                    raise _err(f"return needs a status (success, failure or running), found {_tname(e.type)}",
                               s.expr.loc, "e.g. `return if ok then success else failure`")
                out.append(m.Return(sid, e, s.loc))
        return tuple(out)

    def _body(self, body, owner, ctx) -> tuple:
        """A whole statement list (an action's, the environment update's): it
        starts with nothing known about the variables' stages."""
        saved, self.narrow = self.narrow, {}
        try:
            return self._stmts(body, owner, ctx, [0])
        finally:
            self.narrow = saved

    def _target(self, name, loc) -> m.Variable:
        var = self.variables.get(name)
        if var is None:
            d = self.decls.get(name)
            if d is not None:
                raise _err(f"cannot assign to '{name}': it is a {d[0]}", loc,
                           "only blackboard and environment variables can be assigned")
            raise self._undefined(name, loc, "variable", pool=list(self.variables))
        return var

    def _assignable(self, e, var, loc):
        t = var.type
        if not self._compatible(e.type, t) or (isinstance(t, m.EnumType) and e.type != t):
            raise _err(f"'{var.name}' is {t} but the value is {_tname(e.type)}", loc,
                       f"assign {_tname(t)} to '{var.name}'")
        if isinstance(t, m.IntType) and t.sparse is not None and not isinstance(e, m.Lit):
            self._check_sparse(e, var, loc)  # a set domain (initial.py)
        elif isinstance(t, m.IntType):
            if isinstance(e, m.Lit):
                if not _in_domain(e.value, t):
                    raise _err(f"the constant {e.value} is outside the domain {t} of '{var.name}'", loc,
                               f"use a value in {t}")
            elif self._interval(e)[0] < t.lo or self._interval(e)[1] > t.hi:
                lo, hi = self._interval(e)
                raise _err(f"the value can range over {lo}..{hi}, which leaves the "
                           f"domain {t} of '{var.name}'", loc,
                           f"use clamp(…, {t.lo}, {t.hi}) or widen the domain")


def _rename_stmts(stmts, old, new) -> tuple:
    out = []
    for s in stmts:
        sid = new + s.id[len(old):] if s.id.startswith(old + "#") else s.id
        if isinstance(s, m.If):
            out.append(replace(s, id=sid, then=_rename_stmts(s.then, old, new),
                               other=_rename_stmts(s.other, old, new)))
        elif isinstance(s, m.Choose):
            choice = new + s.choice[len(old):] if s.choice.startswith(old + ".") else s.choice
            out.append(replace(s, id=sid, choice=choice))
        else:
            out.append(replace(s, id=sid))
    return tuple(out)
