"""Lowering: checked Model + monitors → TransitionSystem (one step = one tick).

Rules (docs/ has the IR page with the full story and an emitted example):

* Node activity and status are definitions ``act_<node>`` / ``st_<node>``
  computed from the pre-tick state, the tick's choices and earlier siblings'
  stages. ``st_<node>`` is the status the node returns *if it is ticked*
  (nodes.py).
* Every write creates a stage ``<var>_s<k>`` = ``run ? value : previous stage``
  where `run` is the statement's run condition (its node is active and the
  enclosing `if` conditions hold). Reads see the latest stage. The last stage
  is the next value of a state variable (statements.py).
* Only what persists is state: memory of composites with memory (only when a
  child can return running), Repeat counters, OneShot status, monitor states
  (only when a `commit` exists), and variables whose pre-tick value can be
  observed (ir/analysis.py). Never-written variables with a fixed initial
  value become constants (this module).
* Monitor statements instantiate ``<m>_step`` modules (pure step function:
  successor and its verdict); the monitor's state lives in one
  ``<m>_monitor`` instance ``mon_<m>`` whose next value is the final monitor
  stage of the tick (monitors.py).
* Expressions: expressions.py; specs: specs.py; names, types and provenance:
  symbols.py.
"""
from __future__ import annotations

import sys

from ...dsl import model as M
from ...errors import InternalError
from ...gc_pause import paused_gc
from .. import analysis
from ..provenance import Provenance
from ..ts import TRUE, AuxVar, Const, IntT, Ref, eq, TransitionSystem, VarInfo, domain, domain_size, refs, size
from .btcpp import BtCpp
from .expressions import Expressions
from .monitors import Monitors
from .nodes import Nodes
from .options import LowerOptions
from .order import has_btcpp, subtree_blocks
from .specs import Specs
from .stages import Stages
from .statements import Statements
from .symbols import Symbols

__all__ = ["LowerOptions", "lower"]


def lower(model: M.Model, monitors: dict, options: LowerOptions | None = None) -> TransitionSystem:
    with paused_gc():  # many small IR nodes, no cycles worth collecting meanwhile (gc_pause.py)
        return _Lowerer(model, monitors, options or LowerOptions()).run()


class _Lowerer(Stages, Symbols, Expressions, Nodes, BtCpp, Statements, Monitors, Specs):
    """The lowering of one model: the parts' mixins over one shared `Symbols` state."""

    def run(self) -> TransitionSystem:
        model = self.model
        self._symbols()
        self.poss = analysis.possible_statuses(model.root)
        live, written = analysis.state_variables(model, self.poss)
        all_stmts = model.statements()
        for s in all_stmts:
            if isinstance(s, M.MonitorStmt) and s.mode == "commit":
                self.mon_commit.add(s.monitor)
        env = self._variables(live, written)
        self._initial_constraints(env)
        for name in dict.fromkeys(s.monitor for s in all_stmts if isinstance(s, M.MonitorStmt)):
            self._monitor_modules(name)
        # the tick
        prereq = model.prerequisite
        act_root = TRUE if prereq is None else self.expr(prereq, env)
        env = self.node(model.root, act_root, env)
        env = self.stmts(model.environment, TRUE, TRUE, env, None, [])
        self._latch(env)
        self.specs(env)
        self.materialize()
        if self.opts.subtree_order and has_btcpp(model.root):
            self.ts.var_blocks = subtree_blocks(self.ts, model, getattr(self, "_bt_owner", {}))
            if self.safety_vars:  # after the tree's blocks: they read the whole tick's statuses
                self.ts.var_blocks.append(("spec monitors (ir/lower/safety.py)", list(self.safety_vars)))
        self.ts.defines = topo(self.ts.defines)
        return self.ts

    def _variables(self, live: set, written: set) -> dict:
        """Each model variable as a constant, a state variable or a per-tick
        definition; returns the pre-tick environment (variable → IR expression)."""
        env: dict = {}
        self.state_of: dict = {}
        for v in self.model.variables.values():
            typ = self.conv_type(v.type)
            init = None
            if v.init is not None:
                init = (self.sval(v.init),)
            elif isinstance(v.init_choices, range) and isinstance(typ, IntT) and v.init_choices.step == 1:
                r = v.init_choices  # an interval: the whole domain is "any value", else its values
                whole = r and r[0] <= typ.lo and r[-1] >= typ.hi
                init = None if whole else tuple(r)
            elif v.init_choices:
                init = tuple(self.sval(x) for x in v.init_choices)
            if domain_size(typ) == 1:
                init = (domain(typ)[0],)
            if (v.name not in written and init is not None and len(init) == 1) or domain_size(typ) == 1:
                name = self.define(v.name, Const(init[0]), typ, Provenance("var", var=v.name),
                                   comment="never written: constant")
                env[v.name] = Const(init[0])
                self.ts.variables[v.name] = VarInfo(v.name, "constant", name, name, v.init)
            elif v.name in live or not self.opts.liveness:
                sv = self.state_var(v.name, typ, init, Provenance("var", var=v.name),
                                    comment=("environment " if v.env else "") + "variable")
                self.state_of[v.name] = sv
                env[v.name] = Ref(sv.name)
                self.ts.variables[v.name] = VarInfo(v.name, "state", sv.name, sv.name, v.init)
            else:
                dont_care = init[0] if init else domain(typ)[0]
                env[v.name] = Const(dont_care)
                initial = v.init if v.init is not None else (v.init_choices[0] if v.init_choices else None)
                self.ts.variables[v.name] = VarInfo(v.name, "derived", None, "", initial)
                self.ts.notes.append(f"variable {v.name} is not state: it is written before it is read in every tick")
        return env

    def _initial_constraints(self, env: dict):
        """`x: T = y`: INIT x = (y's expression over the initial state), for every
        state variable whose initial value is an expression (others are not observed)."""
        for v in self.model.variables.values():
            if v.init_expr is not None and self.ts.variables[v.name].kind == "state" and v.name in self.state_of:
                self.ts.inits.append(eq(Ref(self.state_of[v.name].name), self.expr(v.init_expr, env)))

    def _latch(self, env: dict):
        """Next values: each state variable's final stage; derived variables' final symbol."""
        for vname, info in self.ts.variables.items():
            final = env[vname]
            if info.kind == "constant":
                continue
            if info.kind == "derived":
                if not isinstance(final, Ref):
                    final = Ref(self.define(f"{vname}_final", final, prov=Provenance("stage", var=vname, detail="final")))
                info.final = final.name
                self._mark_final(final.name)
                continue
            sv = self.state_of[vname]
            sv.next = final
            if isinstance(final, Ref) and final.name != sv.name:
                info.final = final.name
                self._mark_final(final.name)
        for mname, info in self.ts.monitors.items():
            if info.state_instance is not None:
                inst = next(i for i in self.ts.instances if i.name == info.state_instance)
                inst.args = list(self.mon_env[mname])

    def _mark_final(self, name: str):
        from dataclasses import replace

        p = self.prov.get(name)
        if p is not None and p.kind == "stage":
            self.prov[name] = replace(p, detail="final")

    def materialize(self):
        """A big define read in several places becomes one VAR pinned by one INVAR.

        NuSMV expands a DEFINE at every use site; a VAR constrained by
        ``INVAR v = expr`` is built once (docs: IR and SMV, performance facts)."""
        limit = self.opts.materialize_size
        if limit is None:
            return
        uses: dict = {}

        def count(e):
            for r in refs(e):
                uses[r] = uses.get(r, 0) + 1

        for d in self.ts.defines:
            count(d.expr)
        for v in self.ts.state_vars:
            if v.next is not None:
                count(v.next)
        for a in self.ts.aux_vars:
            count(a.expr)
        for i in self.ts.instances:
            for a in i.args:
                count(a)
        for p in self.ts.specs:
            count(p.expr)
        keep = []
        for d in self.ts.defines:
            if uses.get(d.name, 0) >= 2 and size(d.expr) >= limit and domain_size(d.type) > 1 \
                    and not reads_instance(d.expr):
                self.ts.aux_vars.append(AuxVar(d.name, d.type, d.expr, d.comment or "shared: VAR + INVAR"))
                self.ts.notes.append(f"{d.name} is a VAR pinned by an INVAR (size {size(d.expr)}, {uses[d.name]} uses)")
            else:
                keep.append(d)
        self.ts.defines = keep


def reads_instance(e) -> bool:
    return any("." in r for r in refs(e))


def topo(defines):
    """Stable topological order (each define after the defines it reads)."""
    by = {d.name: d for d in defines}
    out, done, busy = [], set(), set()

    def visit(d):
        if d.name in done:
            return
        if d.name in busy:
            raise InternalError(f"cyclic definition {d.name}")
        busy.add(d.name)
        for r in sorted(refs(d.expr)):
            if r in by:
                visit(by[r])
        busy.discard(d.name)
        done.add(d.name)
        out.append(d)

    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 10000 + 4 * len(defines)))
    try:
        for d in defines:
            visit(d)
    finally:
        sys.setrecursionlimit(old)
    return out
