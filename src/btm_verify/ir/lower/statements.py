"""Lowering of statements: every write is a stage, every choice a free variable.

A write to `var` makes the stage ``<var>_s<k>`` = ``run ? value : previous
stage`` where `run` is the statement's run condition (its node is active
and the enclosing `if` conditions hold); later reads see the latest stage.
"""
from __future__ import annotations

from ...dsl import model as M
from ...errors import BtmError, InternalError
from ..provenance import Provenance
from ..ts import BOOL, TRUE, Case, ChoiceVar, Const, EnumT, IntT, Ref, and_, domain, eq, int_type_of, ite, not_, or_
from .symbols import with_map


class Statements:
    """Mixin of the lowering (needs `Symbols`, `Expressions`, `Monitors`)."""

    def stage(self, var, stmt, node, rc, value, env):
        """A new stage of `var`: `value` when rc holds, else the previous stage."""
        k = self.stage_count[var] = self.stage_count.get(var, 0) + 1
        prev = env[var]
        typ = self.conv_type(self.model.variables[var].type)
        name = self.define(f"{var}_s{k}", ite(rc, value, prev), typ,
                           Provenance("stage", var=var, node=node.id if node else None, stmt=stmt.id, stage=k,
                                      run=self._bt_run if node else ""))
        self.ts.variables[var].stages.append((stmt.id, node.id if node else None, name))
        env = dict(env)
        env[var] = Ref(name)
        return env

    def ran(self, s, node, rc, monitor=None):
        """`ran_<stmt>`: statement s runs in this tick (traces show only the choices
        and monitor steps of statements that ran)."""
        self.define(f"ran_{s.id}", rc, BOOL, Provenance("aux", monitor=monitor, stmt=s.id,
                                                        node=node.id if node else None, detail="ran",
                                                        run=self._bt_run if node else ""),
                    comment=f"{s.id} runs in this tick")

    def stmts(self, body, rc, pc, env, node, returns) -> dict:
        """rc: run condition (node active and path); pc: path condition inside the node."""
        for s in body:
            if isinstance(s, M.Assign):
                env = self.stage(s.var, s, node, rc, self.expr(s.expr, env), env)
            elif isinstance(s, M.Choose):
                env = self.stage(s.var, s, node, rc, self._choice(s, node, rc), env)
            elif isinstance(s, M.ChooseExpr):  # `any {y, z + 1}`: an option index, then that option
                options = [self.expr(o, env) for o in s.options]
                if len(options) == 1:
                    value = options[0]
                else:
                    k = self._choice_var(s, node, rc, IntT(0, len(options) - 1))
                    value = Case(tuple((eq(k, Const(i)), o) for i, o in enumerate(options[:-1])), options[-1])
                env = self.stage(s.var, s, node, rc, value, env)
            elif isinstance(s, M.If):
                c = self.expr(s.cond, env)
                if not isinstance(c, (Const, Ref)):
                    c = Ref(self.define(f"c_{s.id}", c, BOOL, Provenance("aux", node=node.id if node else None, stmt=s.id,
                                                                         detail="if condition")))
                env = self.stmts(s.then, and_(rc, c), and_(pc, c), env, node, returns)
                env = self.stmts(s.other, and_(rc, not_(c)), and_(pc, not_(c)), env, node, returns)
            elif isinstance(s, M.Return):
                returns.append((pc, self.expr(s.status, env)))
            elif isinstance(s, M.MonitorStmt):
                if self._bt_run and node is not None:
                    raise BtmError(f"monitor statement {s.id} in {node.name}, which a BT.CPP node ticks again in "
                                   "the same tick", getattr(s, "loc", None) or node.loc,
                                   "the lowering re-runs leaves without monitor statements only")
                env = self.monitor_stmt(s, rc, env, node)
            else:
                raise InternalError(f"unknown statement {s!r}")
        return env

    def _choice(self, s: M.Choose, node, rc):
        """The value a `choose` statement writes: a constant, or a fresh choice variable."""
        if isinstance(s.values, range) and s.values.step == 1:  # an interval: never enumerated
            if len(s.values) == 1:
                return Const(s.values[0])
            typ = IntT(s.values[0], s.values[-1])
            return self._choice_var(s, node, rc, typ)
        vals = tuple(self.sval(v) for v in s.values)
        if len(set(vals)) == 1:
            return Const(vals[0])
        typ = self.conv_type(self.model.variables[s.var].type)
        if isinstance(typ, IntT):
            typ = int_type_of(vals)
        elif isinstance(typ, EnumT):
            typ = EnumT(typ.name, tuple(m for m in typ.members if m in vals))
        return self._choice_var(s, node, rc, typ)

    def _choice_var(self, s: M.Choose, node, rc, typ):
        """A fresh choice variable of type `typ` for statement s."""
        name = self.namer.fresh(f"ch_{s.choice}")
        self.ts.choices.append(ChoiceVar(name, typ, f"choice of {s.id}"))
        self.types[name] = typ
        run = self._bt_run if node else ""
        self.prov[name] = with_map(Provenance("choice", var=s.var, stmt=s.id, node=node.id if node else None,
                                              detail=s.choice + run, run=run), self.dmap(typ))
        value = Ref(name)
        self.ran(s, node, rc)
        if self.opts.pin_unused_choices and rc != TRUE:
            # a choice matters only when its statement runs: elsewhere pin it to one
            # value, so the reachable set does not carry every irrelevant value
            self.ts.invars.append(or_(rc, eq(value, Const(domain(typ)[0]))))
        return value
