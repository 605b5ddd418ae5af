"""Lowering of runtime monitors and monitor statements.

Each monitor used by a statement gets a pure step module ``<m>_step``
(parameters: the monitor state and the atoms; defines: the successor and
its verdict). Each statement instantiates it on the current monitor state
and the atoms' values at that point of the tick. When some statement
`commit`s, the state lives in one ``<m>_monitor`` instance ``mon_<m>``
whose next value is the state after the tick's last commit; otherwise it
never advances and is a constant.
"""
from __future__ import annotations

from dataclasses import dataclass

from ...dsl import model as M
from ...errors import BtmError, InternalError
from ...monitors.base import DfaMonitor, SubsetMonitor
from ...semantics import Verdict
from ..names import Namer, sanitize
from ..provenance import Provenance
from ..ts import (
    BOOL, FALSE, TRUE, VERDICT_T, Case, Const, Define, Instance, IntT, Member, ModuleDef, MonitorInfo, Ref,
    StateVar, and_, domain_size, eq, ite, not_, or_, size,
)
from .nodes import case

UNSAFE, SAFE, UNKNOWN = Verdict.UNSAFE.value, Verdict.SAFE.value, Verdict.UNKNOWN.value


@dataclass
class StepModule:
    """A monitor's step module and what its instances provide."""

    module: ModuleDef
    succ_names: list  # defines holding the successor state (one per state symbol)
    init_vals: list  # initial value of each state symbol (Const)
    state_types: list
    state_meaning: list  # 'q' (dfa) or the Büchi state of each boolean (subset)
    state_params: list  # formal parameters holding the pre-step state
    verdict_of: object  # state params' Refs -> verdict expression


def dfa_successor(dfa: DfaMonitor, q, guard):
    """The successor of the DFA state `q` (an IR expression) as one case expression;
    `guard(g)` is the IR condition of a DNF guard g on the current letter."""
    arms = []
    for src in range(dfa.n_states):
        by_dst: dict = {}
        for s_, g, d in dfa.delta:
            if s_ == src:
                by_dst.setdefault(d, []).extend(g)
        # the guards of one source partition the letters: the last group needs no guard;
        # a self-loop group goes last and needs no arm (the default is `q`)
        items = sorted(by_dst.items(), key=lambda kv: (kv[0] == src, kv[0]))
        for j, (d, g) in enumerate(items):
            if j < len(items) - 1:
                cond = and_(eq(q, Const(src)), guard(tuple(g)))
                if cond != FALSE:  # a guard over constant atoms can fold away
                    arms.append((cond, Const(d)))
            elif d != src:
                arms.append((eq(q, Const(src)), Const(d)))
    return Case(tuple(arms), q) if arms else q


class Monitors:
    """Mixin of the lowering (needs `Symbols`, `Expressions`)."""

    def _monitor_modules(self, name):
        """The step module of monitor `name` and, when it commits, its state module."""
        if name not in self.monitors:
            raise BtmError(f"monitor {name!r} is used but was not built",
                           hint="pass its automaton to lower(), or remove it with --without-monitor")
        mon = self.monitors[name]
        local = Namer()
        for c in self.ts.constants:
            local.reserve(c)
        atom_params = [local.fresh(a) for a in mon.atoms]
        amap = dict(zip(mon.atoms, atom_params))

        def guard(g):
            return or_(*[and_(*[Ref(amap[a]) if pol else not_(Ref(amap[a])) for a, pol in sorted(cube)]) for cube in g])

        step_mod = self.namer.fresh(f"{sanitize(name)}_step")
        if isinstance(mon, DfaMonitor):
            sm = self._dfa_step(name, mon, step_mod, local, atom_params, guard)
        elif isinstance(mon, SubsetMonitor):
            sm = self._subset_step(name, mon, step_mod, local, atom_params, guard)
        else:
            raise InternalError(f"unknown monitor type {type(mon).__name__}")
        self.ts.modules.append(sm.module)
        self.step_modules[name] = sm
        info = MonitorInfo(name, mon.encoding, None, None, [], sm.state_meaning)
        if name in self.mon_commit and sm.state_params and all(domain_size(t) > 1 for t in sm.state_types):
            self._state_module(name, sm, local, info)
        else:
            self.mon_env[name] = list(sm.init_vals)
        self.ts.monitors[name] = info

    def _verdict_consts(self) -> dict:
        return {v: Const(self.ts.symbol_names[v]) for v in VERDICT_T.members}

    def _dfa_step(self, name, mon: DfaMonitor, step_mod, local, atom_params, guard) -> StepModule:
        V = self._verdict_consts()
        qt = IntT(0, mon.n_states - 1)
        qp = local.fresh("q")
        succ = dfa_successor(mon, Ref(qp), guard)

        def verdict_of(refs):
            arms = []
            for v in (UNSAFE, SAFE):
                sts = [i for i in range(mon.n_states) if mon.verdicts[i] == v]
                if sts:
                    arms.append((member_int(refs[0], sts, mon.n_states), V[v]))
            return case(arms, V[UNKNOWN])

        step = ModuleDef(step_mod, [qp] + atom_params,
                         defines=[Define("succ", qt, succ), Define("verdict", VERDICT_T, verdict_of([Ref("succ")]))],
                         template="monitor_step.smv.j2",
                         comment=f"monitor {name} (dfa, {mon.n_states} states): one step from state {qp}")
        return StepModule(step, ["succ"], [Const(mon.initial)], [qt], ["q"], [qp], verdict_of)

    def _subset_step(self, name, mon: SubsetMonitor, step_mod, local, atom_params, guard) -> StepModule:
        V = self._verdict_consts()
        b = mon.buchi
        st_names = {s: local.fresh(f"q_{s}") for s in b.states}
        state_params = [st_names[s] for s in b.states]
        defines = []
        succ_names = []
        for d in b.states:
            e = or_(*[and_(Ref(st_names[s_]), guard(g)) for s_, g, d2 in b.edges if d2 == d])
            sn = local.fresh(f"succ_{d}")
            succ_names.append(sn)
            defines.append(Define(sn, BOOL, e))
        safe = mon.safe_states()

        def verdict_of(cells):
            return case([(not_(or_(*cells)), V[UNSAFE]),
                         (or_(*[c for s, c in zip(b.states, cells) if s in safe]), V[SAFE])], V[UNKNOWN])

        defines.append(Define("verdict", VERDICT_T, verdict_of([Ref(s) for s in succ_names])))
        step = ModuleDef(step_mod, state_params + atom_params, defines=defines, template="monitor_step.smv.j2",
                         comment=f"monitor {name} (subset of {len(b.states)} Buchi states): one step")
        return StepModule(step, succ_names, [Const(s == b.initial) for s in b.states], [BOOL] * len(b.states),
                          list(b.states), state_params, verdict_of)

    def _state_module(self, name, sm: StepModule, local, info: MonitorInfo):
        """``<m>_monitor``: the monitor's pre-tick state, advanced to the last commit's result."""
        smod = self.namer.fresh(f"{sanitize(name)}_monitor")
        nq = [local.fresh(f"n{p}") for p in sm.state_params]
        svars = [StateVar(p, t, (iv.value,), Ref(q))
                 for p, t, iv, q in zip(sm.state_params, sm.state_types, sm.init_vals, nq)]
        vdef = sm.verdict_of([Ref(p) for p in sm.state_params])
        mod = ModuleDef(smod, nq, vars=svars, defines=[Define("verdict", VERDICT_T, vdef)],
                        template="monitor_state.smv.j2",
                        comment=f"monitor {name}: state before the tick (next = last commit's result)")
        self.ts.modules.append(mod)
        inst = self.namer.fresh(f"mon_{sanitize(name)}")
        self.ts.instances.append(Instance(inst, smod, [], f"state of monitor {name}"))
        syms = [f"{inst}.{p}" for p in sm.state_params]
        for sym, t, meaning in zip(syms, sm.state_types, sm.state_meaning):
            self.types[sym] = t
            self.prov[sym] = Provenance("monitor_state", monitor=name, detail=meaning)
        self.types[f"{inst}.verdict"] = VERDICT_T
        self.prov[f"{inst}.verdict"] = Provenance("verdict", monitor=name, detail="current")
        info.state_module, info.state_instance, info.state_symbols = smod, inst, syms
        self.mon_env[name] = [Ref(s) for s in syms]

    def monitor_stmt(self, s: M.MonitorStmt, rc, env, node):
        """A `test` or `commit` of a monitor: one step-module instance; its verdict is a stage."""
        sm = self.step_modules[s.monitor]
        nid = node.id if node else None
        atoms = self._atoms_at(s, env, nid)
        q_in = self.mon_env[s.monitor]
        inst = self.namer.fresh(f"{sanitize(s.monitor)}_at_{s.id}")
        self.ts.instances.append(Instance(inst, sm.module.name, list(q_in) + atoms, f"{s.mode} {s.monitor} at {s.id}"))
        for d in sm.module.defines:
            sym = f"{inst}.{d.name}"
            self.types[sym] = d.type
            if d.name == "verdict":
                self.prov[sym] = Provenance("verdict", monitor=s.monitor, stmt=s.id, node=nid, detail="step")
            else:
                det = sm.state_meaning[sm.succ_names.index(d.name)] if d.name in sm.succ_names else d.name
                self.prov[sym] = Provenance("monitor_state", monitor=s.monitor, stmt=s.id, node=nid,
                                            detail=("succ" if det == "q" else f"succ {det}"))
        verdict = Ref(f"{inst}.verdict")
        self.ran(s, node, rc, monitor=s.monitor)
        env = self.stage(s.var, s, node, rc, verdict, env)
        self.ts.monitors[s.monitor].steps.append((s.id, nid, inst))
        if s.mode == "commit":
            self._commit(s, sm, rc, verdict, inst, q_in, nid)
        return env

    def _atoms_at(self, s: M.MonitorStmt, env, nid) -> list:
        """The IR expressions of the monitor's atoms at statement s (big ones as aux VARs)."""
        mon = self.monitors[s.monitor]
        decl = self.model.monitors[s.monitor]
        atoms = []
        for a in mon.atoms:
            if a not in decl.atoms:
                raise BtmError(f"monitor {s.monitor}: atom {a} has no condition", decl.loc)
            x = self.expr(decl.atoms[a], env)
            if size(x) > self.opts.atom_invar_size:
                x = Ref(self.aux_var(f"{sanitize(s.monitor)}_{a}_at_{s.id}", x, BOOL,
                                     Provenance("aux", monitor=s.monitor, stmt=s.id, node=nid, detail=f"atom {a}")))
            atoms.append(x)
        return atoms

    def _commit(self, s: M.MonitorStmt, sm: StepModule, rc, verdict, inst, q_in, nid):
        """After a commit the monitor state is the step's successor (or initial, per the reset policy)."""
        U, Sf = Const(self.ts.symbol_names[UNSAFE]), Const(self.ts.symbol_names[SAFE])
        if s.reset == "reset":
            reset = or_(eq(verdict, U), eq(verdict, Sf))
        elif s.reset == "reset_on_failure":
            reset = eq(verdict, U)
        elif s.reset == "no_reset":
            reset = FALSE
        else:
            raise BtmError(f"unknown reset policy {s.reset!r}", s.loc)
        new = []
        for i, (sn, iv, t, mean) in enumerate(zip(sm.succ_names, sm.init_vals, sm.state_types, sm.state_meaning)):
            e = ite(rc, ite(reset, iv, Ref(f"{inst}.{sn}")), q_in[i])
            label = "q" if mean == "q" else sanitize(mean)
            nm = self.define(f"{sanitize(s.monitor)}_{label}_after_{s.id}", e, t,
                             Provenance("monitor_state", monitor=s.monitor, stmt=s.id, node=nid,
                                        detail="after" if mean == "q" else f"after {mean}"))
            new.append(Ref(nm))
        self.mon_env[s.monitor] = new


def member_int(x, values, n):
    """x in values, for x ranging over 0..n-1."""
    values = sorted(set(values))
    if len(values) == n:
        return TRUE
    if len(values) == 1:
        return eq(x, Const(values[0]))
    return Member(x, tuple(values))
