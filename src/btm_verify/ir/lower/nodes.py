"""Lowering of tree nodes: each node's activity and status as definitions.

``act_<node>`` holds when the node is ticked, ``st_<node>`` is the status it
returns *if* ticked (computed from the pre-tick state, the tick's choices and
the earlier siblings' stages). Node memory (composites with memory, Repeat
counters, OneShot latches) is state whose next value is defined after the
node's status exists (`_after_status` callbacks).
"""
from __future__ import annotations

from ...dsl import model as M
from ...errors import BtmError, InternalError
from ...semantics import INVERTED, Status
from .. import analysis
from ..provenance import Provenance
from ..ts import (
    BOOL, FALSE, STATUS_T, TRUE, Case, Const, Define, EnumT, IntT, Op, Ref, and_, eq, ite, ne, not_, or_,
)

S, F, R = analysis.S, analysis.F, analysis.R
K = Status.SKIPPED.value
STATUS4_T = EnumT("Status", STATUS_T.members + (K,))


class Nodes:
    """Mixin of the lowering (needs `Symbols`, `Expressions`, `Statements`).

    Every node is lowered with `alive`: the condition that all its ancestors
    return running in this tick. A node that finishes (success or failure)
    stops its running descendants, which resets their memory (py_trees
    stop(INVALID)); so memory is kept only when the node is ticked, returns
    running and `alive` holds — OneShot's latch excepted, which survives a stop."""

    _bt_run = ""  # the run being lowered ("" the first; BT.CPP re-runs in one tick: ir/lower/btcpp.py)

    def node(self, n, act, env, alive=TRUE) -> dict:
        """Lower node n ticked when `act` holds; returns the variable stages after it."""
        run = self._bt_run
        if run and not isinstance(n, M.BtNode) and analysis.has_memory(n, self.poss):
            raise BtmError(f"{n.kind} '{n.name}' has memory and is below a BT.CPP node that ticks it again in "
                           "the same tick", n.loc, "use the BT.CPP kinds there (the lowering re-runs only "
                           "their memory)")
        act_name = self.define(f"act_{n.id}", act, BOOL, Provenance("active", node=n.id, run=run),
                               comment=f"{n.kind} {n.name} is ticked" + (f" (run {run})" if run else ""))
        A = act if isinstance(act, Const) else Ref(act_name)
        st_name = self.namer.fresh(f"st_{n.id}")
        poss = self.poss[n.id]
        if R not in poss:
            below = FALSE
        elif len(poss) == 1:
            below = alive
        else:
            below = and_(alive, eq(Ref(st_name), Const(R)))
        status, env = self._node_body(n, A, env, alive, below)
        if len(poss) == 1:
            status = Const(next(iter(poss)))
        st_t = STATUS4_T if K in poss else STATUS_T  # skipped: BT.CPP kinds only
        d = Define(st_name, st_t, status, f"status of {n.kind} {n.name} (if ticked)")
        self.ts.defines.append(d)
        self.def_by_name[st_name] = d
        self.types[st_name] = st_t
        self.prov[st_name] = Provenance("status", node=n.id, run=run)
        self.ts.nodes[n.id] = (st_name, act_name)
        self.__dict__.setdefault("node_runs", {}).setdefault(n.id, []).append((st_name, act_name))
        # memory next-values need st_name: done after the define exists
        pending, self._after_status = self._after_status, []
        for fn in pending:
            fn()
        return env

    def _st(self, n):
        return self._sref(self.ts.nodes[n.id][0])

    def _act(self, n):
        return self._sref(self.ts.nodes[n.id][1])

    def _node_body(self, n, A, env, alive, below):
        """(status expression, stages after n); `below`: alive for n's children."""
        if isinstance(n, M.Check):
            c = self.expr(n.cond, env)
            return ite(c, Const(S), Const(F)), env
        if isinstance(n, M.Action):
            returns: list = []
            env = self.stmts(n.body, A, TRUE, env, n, returns)
            arms = []
            for pc, st in returns:
                arms.append((pc, st))
                if pc == TRUE:
                    break
            return case(arms, Const(S)), env
        if isinstance(n, (M.Sequence, M.Selector)):
            return self._seq_sel(n, A, env, alive, below)
        if isinstance(n, M.Parallel):
            return self._parallel(n, A, env, alive, below)
        if isinstance(n, (M.Inverter, M.Force)):
            env = self.node(n.child, A, env, below)
            sc = self._st(n.child)
            if isinstance(n, M.Inverter):
                mapping = dict(INVERTED)
            else:
                mapping = {S: S, F: F, R: R, n.source: n.target}
            return map_status(sc, mapping), env
        if isinstance(n, (M.Repeat, M.Retry)):
            return self._counter(n, A, env, alive, below)
        if isinstance(n, M.Timeout):
            return self._timeout(n, A, env, alive, below)
        if isinstance(n, M.OneShot):
            return self._one_shot(n, A, env, below)
        if isinstance(n, M.BtNode):  # BehaviorTree.CPP / Nav2 kinds: ir/lower/btcpp.py
            return self._btcpp(n, A, env, alive, below)
        if isinstance(n, M.EternalGuard):  # false guard: failure, child not ticked
            c = self.expr(n.cond, env)
            env = self.node(n.child, and_(A, c), env, below)
            return ite(c, self._st(n.child), Const(F)), env
        raise InternalError(f"unknown node {n!r}")

    def _seq_sel(self, n, A, env, alive, below):
        cont = S if isinstance(n, M.Sequence) else F
        memory = analysis.has_memory(n, self.poss)
        mem = None
        if memory:
            k = len(n.children)
            mem = self.state_var(f"mem_{n.id}", IntT(0, k - 1), (0,), Provenance("memory", node=n.id, detail="index"),
                                 comment=f"{n.kind} {n.name}: child to resume at")
            M_ = Ref(mem.name)
        arms = []
        prev = None
        for i, c in enumerate(n.children):
            if i == 0:
                a = and_(A, eq(M_, Const(0))) if memory else A
            else:
                pc, pst = prev
                go_on = and_(pc, eq(pst, Const(cont)))
                a = and_(A, or_(eq(M_, Const(i)), go_on)) if memory else go_on
            env = self.node(c, a, env, below)
            ca, cs = self._act(c), self._st(c)
            arms.append((and_(ca, ne(cs, Const(cont))), cs))
            prev = (ca, cs)
        status = case([x for x in arms if x[0] != FALSE], Const(cont))
        if memory:
            def latch(n=n, mem=mem):
                marms = []
                for i, c in enumerate(n.children):
                    if i > 0 and R in self.poss[c.id]:
                        marms.append((and_(alive, self._act(c), eq(self._st(c), Const(R))), Const(i)))
                nxt = self.define(f"mem_{n.id}_next", case(marms, Const(0)), mem.type,
                                  Provenance("memory", node=n.id, detail="index_next"))
                mem.next = Ref(nxt)
            self._after_status.append(latch)
        return status, env

    def _parallel(self, n, A, env, alive, below):
        memory = analysis.has_memory(n, self.poss)
        dones = []
        effs = []
        for i, c in enumerate(n.children):
            if memory:
                d = self.state_var(f"done_{n.id}_{i}", BOOL, (False,), Provenance("memory", node=n.id, detail=f"done[{i}]"),
                                   comment=f"parallel {n.name}: child {i} already succeeded")
                dones.append(d)
                a = and_(A, not_(Ref(d.name)))
            else:
                a = A
            env = self.node(c, a, env, below)
            cs = self._st(c)
            effs.append(ite(Ref(dones[i].name), Const(S), cs) if memory else cs)
        status = parallel_status(n, effs)
        if memory:
            def latch(n=n, dones=dones):
                keep = and_(alive, self._act(n), eq(self._st(n), Const(R)))
                for i, (c, d) in enumerate(zip(n.children, dones)):
                    nxt = self.define(f"done_{n.id}_{i}_next", and_(keep, or_(Ref(d.name), eq(self._st(c), Const(S)))),
                                      BOOL, Provenance("memory", node=n.id, detail=f"done[{i}]_next"))
                    d.next = Ref(nxt)
            self._after_status.append(latch)
        return status, env

    def _counter(self, n, A, env, alive, below):
        """Repeat (counts successes) and Retry (counts failures): the n-th
        counted status of the run passes, earlier ones return running."""
        env = self.node(n.child, A, env, below)
        sc = self._st(n.child)
        if not analysis.has_memory(n, self.poss):
            return sc, env
        counted = S if isinstance(n, M.Repeat) else F
        what = "successes" if counted == S else "failures"
        cnt = self.state_var(f"cnt_{n.id}", IntT(0, n.n - 1), (0,), Provenance("memory", node=n.id, detail="count"),
                             comment=f"{n.kind} {n.name}: {what} so far")
        C = Ref(cnt.name)
        status = case([(and_(eq(sc, Const(counted)), eq(C, Const(n.n - 1))), Const(counted)),
                       (eq(sc, Const(counted)), Const(R))], sc)

        def latch():
            a = and_(alive, self._act(n))
            nxt = case([(and_(a, eq(sc, Const(counted)), Op("lt", (C, Const(n.n - 1)))), Op("add", (C, Const(1)))),
                        (and_(a, eq(sc, Const(R))), C)], Const(0))
            cnt.next = Ref(self.define(f"cnt_{n.id}_next", nxt, cnt.type, Provenance("memory", node=n.id, detail="count_next")))
        self._after_status.append(latch)
        return status, env

    def _timeout(self, n, A, env, alive, below):
        """Timeout in ticks: a child still running in tick n+1 of the run fails."""
        env = self.node(n.child, A, env, below)
        sc = self._st(n.child)
        if not analysis.has_memory(n, self.poss):
            return (map_status(sc, {S: S, F: F, R: F}) if n.n < 1 else sc), env
        tk = self.state_var(f"ticks_{n.id}", IntT(0, n.n), (0,), Provenance("memory", node=n.id, detail="count"),
                            comment=f"timeout {n.name}: ticks the child has been running")
        T = Ref(tk.name)
        status = case([(and_(eq(sc, Const(R)), eq(T, Const(n.n))), Const(F))], sc)

        def latch():
            a = and_(alive, self._act(n), eq(sc, Const(R)), Op("lt", (T, Const(n.n))))
            tk.next = Ref(self.define(f"ticks_{n.id}_next", case([(a, Op("add", (T, Const(1))))], Const(0)), tk.type,
                                      Provenance("memory", node=n.id, detail="count_next")))
        self._after_status.append(latch)
        return status, env

    def _one_shot(self, n, A, env, below):
        t = EnumT("OneShot", (self.ts.symbol_names["pending"], S, F))
        os_ = self.state_var(f"os_{n.id}", t, (t.members[0],), Provenance("memory", node=n.id, detail="oneshot"),
                             comment=f"one_shot {n.name}: pending or the child's final status")
        O = Ref(os_.name)
        pending = Const(t.members[0])
        env = self.node(n.child, and_(A, eq(O, pending)), env, below)
        sc, ca = self._st(n.child), self._act(n.child)
        status = case([(eq(O, pending), sc)], O)
        nxt = case([(and_(ca, eq(sc, Const(s))), Const(s)) for s in (S, F) if s in n.latches], O)
        os_.next = Ref(self.define(f"os_{n.id}_next", nxt, t, Provenance("memory", node=n.id, detail="oneshot_next")))
        return status, env


def parallel_status(n, effs):
    """A Parallel's status from its children's effective statuses (dsl/model.Parallel)."""
    def any_is(s, xs=effs):
        return or_(*[eq(x, Const(s)) for x in xs])

    def all_are(s, xs):
        return and_(*[eq(x, Const(s)) for x in xs])

    if n.policy == "success_on_all":
        return case([(any_is(F), Const(F)), (any_is(R), Const(R))], Const(S))
    if n.policy == "success_on_one_or_all_fail":
        return case([(any_is(S), Const(S)), (any_is(R), Const(R))], Const(F))
    if n.policy == "success_on_one":
        return case([(any_is(F), Const(F)), (any_is(S), Const(S))], Const(R))
    if n.policy == "success_on_selected":
        return case([(any_is(F), Const(F)), (all_are(S, [effs[i] for i in n.selected]), Const(S))], Const(R))
    raise BtmError(f"unknown parallel policy {n.policy!r}", n.loc)


def case(arms, default):
    """A `Case` of the arms with constant conditions folded and trailing default arms dropped."""
    out = []
    for c, v in arms:
        if c == FALSE:
            continue
        if c == TRUE:
            default = v
            break
        out.append((c, v))
    while out and out[-1][1] == default:
        out.pop()
    if not out:
        return default
    if len(out) == 1:
        return ite(out[0][0], out[0][1], default)
    return Case(tuple(out), default)


def map_status(sc, mapping):
    """Status expression sc with its values renamed by `mapping` (Inverter, Force)."""
    if isinstance(sc, Const):
        return Const(mapping[sc.value])
    arms = [(eq(sc, Const(k)), Const(v)) for k, v in mapping.items() if k != v]
    if not arms:
        return sc
    return case(arms, sc)
