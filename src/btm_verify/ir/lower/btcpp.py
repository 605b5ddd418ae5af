"""Lowering of BehaviorTree.CPP/Nav2 nodes (`model.BtNode`) from their
transition table (ir/btcpp_paths.py).

For a node n ticked when A holds: one memory variable `bt_<n>` (the index of
its memory value in interp/btcpp.domain(n)), one free choice `btch_<n>` for
kinds with a per-tick choice, and, per path p of the table, the condition
`cond(p)` = A & memory = p.mem & choice = p.choice & Switch case & the
statuses of the children p ticked. Then:

* child j is ticked iff some path's prefix before its step holds;
* st_n = the status of the path whose condition holds;
* the next memory: the path's new memory if n was ticked (its halt() value,
  interp/btcpp.halted, when n returned running but an ancestor did not),
  else `not_ticked(old)`, or the old value in a branch WhileDoElse left
  running untouched ("frozen") and below a PathLongerOnApproach that left
  its running child alone (memory 2, kept until it is ticked open).
RoundRobin and RecoveryNode may tick their children in another order than
the children's; there the lowering refuses children that read what a
sibling writes (the stages would be out of order).

A child that n ticks again in the same tick (Repeat/Retry/RecoveryNode:
a path whose steps name the child twice) is lowered once per run k
(interp/btcpp_runs.run_slots, step_slots), in tick order (`position`: by k, and
a RecoveryNode whose children write has its recovery's run k right before
main's run k, so a resumed recovery comes first): run k >= 2 is a copy of
the child's subtree named `@<n>.<k>` (`_bt_rerun`), active when some path
prefix before its step holds; cond(p) reads each step's run. A BT.CPP node's memory is
one VAR; each run's next value reads the value the last run left
(`_bt_mem_cur`) and keeps it when its run does not happen (`_bt_guard`);
the last run's value is the VAR's next.
"""
from __future__ import annotations

from ...dsl import model as M
from ...errors import BtmError
from ...interp import btcpp as B
from ...interp import btcpp_runs as runs
from .. import analysis
from ..btcpp_paths import OTHER, paths
from ..provenance import Provenance
from ..ts import BOOL, FALSE, TRUE, AuxVar, ChoiceVar, Const, Define, IntT, Ref, and_, eq, not_, or_, refs
from .nodes import case

S, F, R, K = "success", "failure", "running", "skipped"
_REORDERING = ("RoundRobin", "RecoveryNode")


class BtCpp:
    """Mixin of the lowering (with `Nodes`)."""

    _bt_frozen: dict = {}  # node id -> "left running untouched" condition (replaced per lowering)
    _bt_aliases: dict = {}
    _bt_owner: dict = {}  # status alias -> (the child it names, its run): ir/lower/order.py groups it there

    def _btcpp(self, n: M.BtNode, A, env, alive, below):
        if "_bt_aliases" not in self.__dict__:
            self._bt_frozen, self._bt_aliases, self._bt_owner = {}, {}, {}
            self._bt_mem_vars, self._bt_mem_cur, self._bt_guard = {}, {}, TRUE
        table = paths(n, self.poss)
        occ = {p: runs.step_slots(n, p.steps) for p in table}
        dom = B.domain(n) if B.default(n) is not None else None
        mem = old = None
        if dom is not None and len({p.mem for p in table}) > 1:
            mem = self._bt_mem_var(n, dom)
            old = self._bt_mem_cur.get(n.id, Ref(mem.name))  # a re-run: what the last run left
        guard = self._bt_guard
        ch = self._bt_choice(n) if any(p.choice is not None for p in table) else None
        var = self.expr(n.var, env) if n.var is not None else None
        if n.bt in _REORDERING:
            self._bt_check_order(n)
        # the runs of the children in tick order: (k, child), run k of the child in this tick (runs.run_slots)
        keys = sorted({(k, i) for p in table for (i, _), k in zip(p.steps, occ[p])}
                      | {(1, j) for j in range(len(n.children))}, key=lambda x: runs.position(n, x[1], x[0]))
        copy_st: dict = {}
        st_of = self._bt_status_refs(n, keys, copy_st)

        def base(p):
            parts = [A]
            if mem is not None:
                parts.append(eq(old, Const(dom.index(p.mem))))
            if p.choice is not None:
                parts.append(Ref(ch) if p.choice else not_(Ref(ch)))
            if p.case is not None:
                parts.append(self._bt_case(n, var, p.case))
            return parts

        def cond(p, upto):
            return and_(*base(p), *[eq(st_of(i, k), Const(s)) for (i, s), k in zip(p.steps[:upto], occ[p])])

        for k, j in keys:
            c = n.children[j]
            prefixes = {}
            for p in table:
                for q, ((i, _), kk) in enumerate(zip(p.steps, occ[p])):
                    if i == j and kk == k:
                        prefixes.setdefault((p.mem, p.choice, p.case, p.steps[:q]), cond(p, q))
            act = or_(*prefixes.values()) if prefixes else FALSE
            if k > 1:
                env = self._bt_rerun(n, c, k, act, env, below)
            else:
                env = self._bt_first_run(n, j, c, act, env, below, (A, table, cond, old, dom))
            copy_st[(j, k)] = self.ts.nodes[c.id][0]
        self._bt_alias_statuses(n, copy_st)
        status = case([(cond(p, len(p.steps)), Const(p.status)) for p in table], Const(table[-1].status))
        if mem is not None:
            self._after_status.append(lambda: self._bt_latch(n, mem, old, dom, table, cond, alive, guard))
        return status, env

    def _bt_first_run(self, n, j, c, act, env, below, ctx):
        """Lower child j's first run in the tick (with WhileDoElse's / PathLongerOnApproach's
        "left running untouched" condition on its subtree)."""
        A, table, cond, old, dom = ctx
        frozen_here = self._bt_frozen_children(j, table, cond, below)
        if n.bt == "PathLongerOnApproach":  # succeeded, child left running: kept until n is ticked open
            idle = and_(not_(A), eq(old, Const(dom.index(2))))
            frozen_here = {0: or_(idle, *[cond(p, len(p.steps)) for p in table if 0 in p.frozen])}
        saved = dict(self._bt_frozen)
        if j in frozen_here:
            for x in M.walk(c):
                self._bt_frozen[x.id] = or_(self._bt_frozen.get(x.id, FALSE), frozen_here[j])
        env = self.node(c, act, env, below)
        if j in frozen_here:
            self._bt_frozen = saved
        return env

    def _bt_rerun(self, n, c, k, act, env, below):
        """Lower the k-th run (k >= 2) of child c in this tick (BT.CPP's loop in
        Repeat, RetryUntilSuccessful, RecoveryNode): c's subtree once more, with
        run name `@<n>.<k>` on its symbols and choices, reading the stages and
        the memory its last run left; memory changes only if this run happens."""
        run = self._bt_run + runs.run_name(n, k)
        go = Ref(self.define(f"go_{c.id}", act, BOOL, Provenance("aux", node=c.id, detail="rerun", run=run),
                             comment=f"{c.id} ticked again in this tick by {n.bt} {n.name} (run {run})"))
        saved = self._bt_run, self._bt_guard
        self._bt_run, self._bt_guard = run, go
        try:
            return self.node(c, go, env, below)
        finally:
            self._bt_run, self._bt_guard = saved

    # ------------------------------------------------------------------ parts

    def _bt_choice(self, n) -> str:
        word, run = B.choice_name(n), self._bt_run
        name = self.namer.fresh(f"btch_{n.id}")
        self.ts.choices.append(ChoiceVar(name, BOOL, f"{n.bt} {n.name}: {word.split('.')[-1]} (time/goal)"))
        self.types[name] = BOOL
        self.prov[name] = Provenance("choice", node=n.id, detail=word + run, run=run)
        return name

    def _bt_mem_var(self, n, dom):
        """n's memory VAR (one for all runs of n in a tick)."""
        if n.id not in self._bt_mem_vars:
            self._bt_mem_vars[n.id] = self.state_var(
                f"bt_{n.id}", IntT(0, len(dom) - 1), (dom.index(B.default(n)),),
                Provenance("memory", node=n.id, detail="btcpp"),
                comment=f"{n.bt} {n.name}: memory (index into its values)")
        return self._bt_mem_vars[n.id]

    def _bt_case(self, n, var, value):
        cases = [n.port(f"case_{i}") for i in range(1, B.switch_cases(n.bt) + 1)]
        if value == OTHER:
            return and_(*[not_(eq(var, Const(self._bt_val(v)))) for v in dict.fromkeys(cases)])
        return eq(var, Const(self._bt_val(value)))

    def _bt_val(self, v):
        return self.ts.symbol_names.get(v, v) if isinstance(v, str) else v

    def _bt_status_refs(self, n, keys, copy_st):
        """(child index, run k) -> its status expression (`copy_st`: the status
        define of each lowered run; aliases where children may be ticked out of
        index order: forward references)."""
        if n.bt not in _REORDERING:
            return lambda i, k: self._sref(copy_st[(i, k)])
        names = {(i, k): self.namer.fresh(f"bst_{n.children[i].id}" + (f"_{k}" if k > 1 else ""))
                 for k, i in keys}
        self._bt_aliases[n.id] = names
        return lambda i, k: Ref(names[(i, k)])

    def _bt_alias_statuses(self, n, copy_st):
        """Define the aliases. A child's status can read its own activity (its
        writes are guarded by it), which reads a sibling's alias in another
        tick order: such a define cycle is cut by making the alias a VAR pinned
        by an INVAR (AuxVar). The memory fixes the order, so the equations have
        exactly one solution."""
        names = self._bt_aliases.pop(n.id, {})
        sts = {name: copy_st[key] for key, name in names.items()}
        for (i, k), name in names.items():
            c = n.children[i]
            self._bt_owner[name] = (c.id, self._bt_run + (runs.run_name(n, k) if k > 1 else ""))
            typ, comment = self.types[sts[name]], f"status of {c.id} (for {n.id})"
            if self._bt_reaches(sts[name], name, sts):
                self.ts.aux_vars.append(AuxVar(name, typ, self._sref(sts[name]), comment))  # name is fresh already
                self.types[name] = typ
                sts.pop(name)  # a VAR: the cycle stops here
                continue
            d = Define(name, typ, self._sref(sts[name]), comment)
            self.ts.defines.append(d)
            self.def_by_name[name] = d
            self.types[name] = d.type

    def _bt_reaches(self, start, target, pending) -> bool:
        """Whether define `start` reads `target` through defines and the
        not yet defined aliases `pending` (alias -> the status it names)."""
        seen, stack = set(), [start]
        while stack:
            x = stack.pop()
            if x == target:
                return True
            if x in seen:
                continue
            seen.add(x)
            if x in pending:
                stack.append(pending[x])
            elif x in self.def_by_name:
                stack.extend(refs(self.def_by_name[x].expr))
        return False

    @staticmethod
    def _bt_frozen_children(j, table, cond, below) -> dict:
        """{j: condition that child j is left running untouched} (WhileDoElse;
        those paths only ticked children before j)."""
        cs = [cond(p, len(p.steps)) for p in table if j in p.frozen]
        return {j: and_(below, or_(*cs))} if cs else {}

    def _bt_check_order(self, n):
        written = [runs.writes(c) for c in n.children]
        read = [_read(c) for c in n.children]
        for i, w in enumerate(written):
            for j, r in enumerate(read):
                both = sorted(w & r)
                if i != j and both:
                    raise BtmError(f"{n.bt} '{n.name}': child {n.children[j].name} reads {', '.join(both)}, "
                                   f"written by child {n.children[i].name}", n.loc,
                                   f"{n.bt} may tick its children out of order; the lowering needs "
                                   "children that do not read what a sibling writes")

    def _bt_latch(self, n, mem, old, dom, table, cond, alive, guard):
        """n's memory after this run of n: `old` before it; under a re-run
        (`guard`: that run happens) unchanged if the run does not happen."""
        st = self._st(n)
        idx = dom.index
        ran = [(cond(p, len(p.steps)), p) for p in table]
        halted = and_(eq(st, Const(R)), not_(alive))
        arms = []
        for c, p in ran:
            if p.status == R and idx(B.halted(n, p.new_mem)) != idx(p.new_mem):
                arms.append((and_(c, halted), Const(idx(B.halted(n, p.new_mem)))))
            arms.append((c, Const(idx(p.new_mem))))
        frozen = self._bt_frozen.get(n.id, FALSE)
        rest = case([(eq(old, Const(i)), Const(idx(B.not_ticked(n, v)))) for i, v in enumerate(dom)
                     if idx(B.not_ticked(n, v)) != i], old)
        nxt = case(arms + [(frozen, old)], rest) if frozen != FALSE else case(arms, rest)
        if guard != TRUE:
            nxt = case([(not_(guard), old)], nxt)
        after = Ref(self.define(f"bt_{n.id}_next", nxt, mem.type,
                                Provenance("memory", node=n.id, detail="btcpp_next", run=self._bt_run)))
        mem.next = after  # the last run's value is the next state
        self._bt_mem_cur[n.id] = after


def _read(node) -> set:
    out = set()
    for x in M.walk(node):
        if isinstance(x, M.Check):
            out |= analysis.expr_vars(x.cond)
        elif isinstance(x, M.Action):
            for s in M.statements(x.body):
                for e in (getattr(s, "expr", None), getattr(s, "cond", None), getattr(s, "status", None)):
                    if e is not None:
                        out |= analysis.expr_vars(e)
        elif isinstance(x, M.BtNode) and x.var is not None:
            out |= analysis.expr_vars(x.var)
        elif isinstance(x, M.EternalGuard):
            out |= analysis.expr_vars(x.cond)
    return out
