"""Static analyses over the checked Model used by the lowering.

* `possible_statuses`: for every node, a sound over-approximation of the
  statuses it can return when ticked (used to fold constant statuses and
  activity conditions, and to drop memory that can never be kept).
* `state_variables`: the dataflow-liveness pass. A model variable must be
  state iff its pre-tick value can be observed: it may be read before being
  written in some tick (including the implicit read of the final stage when
  a path does not write it, e.g. a false prerequisite), or a spec reads it.
  Everything else is a definition of the tick (its pre-tick value in trace
  state i is the final stage of state i-1).
"""
from __future__ import annotations

from ..dsl import model as M
from ..semantics import INVERTED, TICK_STATUSES, Status
from . import btcpp_paths

S, F, R = Status.SUCCESS.value, Status.FAILURE.value, Status.RUNNING.value  # plain strs (IR constants)
ALL = frozenset(s.value for s in TICK_STATUSES)


def expr_vars(e, out: set | None = None) -> set:
    """Model variables an Expr reads (adds them to `out` when given)."""
    if out is None:
        out = set()
    out.update(M.variables_read(e))
    return out


def formula_vars(f, out: set) -> set:
    from ..ltl.formula import atoms

    for a in atoms(f):
        if isinstance(a.payload, M.Expr):
            expr_vars(a.payload, out)
    return out


def _lit_statuses(e) -> frozenset:
    if isinstance(e, M.Lit):
        return frozenset([e.value])
    if isinstance(e, M.Ite):
        return _lit_statuses(e.then) | _lit_statuses(e.other)
    return ALL


def _body_statuses(stmts) -> tuple[frozenset, bool]:
    """(statuses of a first Return that may run, whether one always runs)."""
    out: frozenset = frozenset()
    for s in stmts:
        if isinstance(s, M.Return):
            return out | _lit_statuses(s.status), True
        if isinstance(s, M.If):
            a, da = _body_statuses(s.then)
            b, db = _body_statuses(s.other)
            out |= a | b
            if da and db:
                return out, True
    return out, False


def possible_statuses(root) -> dict:
    poss: dict = {}

    def go(n) -> frozenset:
        if isinstance(n, M.Check):
            c = n.cond
            p = frozenset([S if c.value else F]) if isinstance(c, M.Lit) else frozenset((S, F))
        elif isinstance(n, M.Action):
            rs, always = _body_statuses(n.body)
            p = rs if always else rs | {S}
        elif isinstance(n, (M.Sequence, M.Selector)):
            cont = S if isinstance(n, M.Sequence) else F
            ps = [go(c) for c in n.children]
            if n.memory and any(R in x for x in ps):
                p = frozenset().union(*ps)
            else:
                p = set()
                reach = True
                for x in ps:
                    if not reach:
                        break
                    p |= x - {cont}
                    reach = cont in x
                if reach:
                    p.add(cont)
                p = frozenset(p)
        elif isinstance(n, M.Parallel):
            ps = [go(c) for c in n.children]
            if n.memory:
                ps = [x | {S} if R in x else x for x in ps]  # done children count as success
            p = parallel_statuses(n, ps)
        elif isinstance(n, M.Inverter):
            c = go(n.child)
            p = frozenset(INVERTED[x] for x in c)
        elif isinstance(n, M.Force):
            c = go(n.child)
            p = frozenset(n.target if x == n.source else x for x in c)
        elif isinstance(n, M.Repeat):
            c = go(n.child)
            p = set(c)
            if S in c and n.n > 1:
                p.add(R)
            p = frozenset(p)
        elif isinstance(n, M.Retry):
            c = go(n.child)
            p = c | {R} if F in c and n.n > 1 else c
        elif isinstance(n, M.Timeout):
            c = go(n.child)
            if R in c:
                p = (c | {F}) if n.n >= 1 else (c - {R}) | {F}
            else:
                p = c
        elif isinstance(n, M.OneShot):
            p = go(n.child)
        elif isinstance(n, M.BtNode):  # BehaviorTree.CPP / Nav2: from its transition table
            for c in n.children:
                go(c)
            p = btcpp_paths.statuses(n, poss)
        elif isinstance(n, M.EternalGuard):
            c = go(n.child)
            cond = n.cond.value if isinstance(n.cond, M.Lit) else None
            p = c if cond is True else frozenset([F]) if cond is False else c | {F}
        else:
            raise TypeError(n)
        poss[n.id] = p
        return p

    go(root)
    return poss


def parallel_statuses(n, ps: list) -> frozenset:
    """The statuses a Parallel can return given its children's effective
    possible statuses `ps` (a sound over-approximation; see dsl/model.Parallel)."""
    def anyof(s, xs=ps):
        return any(s in x for x in xs)

    def allof(s, xs=ps):
        return all(s in x for x in xs)

    p = set()
    if n.policy == "success_on_one_or_all_fail":
        for s, possible in ((S, anyof(S)), (R, anyof(R)), (F, allof(F))):
            if possible:
                p.add(s)
        return frozenset(p)
    if anyof(F):
        p.add(F)
    if n.policy == "success_on_all":
        done, undone = allof(S), anyof(R)
    elif n.policy == "success_on_one":
        done, undone = anyof(S), allof(R)
    elif n.policy == "success_on_selected":
        sel = [ps[i] for i in n.selected]
        done, undone = allof(S, sel), anyof(R, sel)
    else:
        raise TypeError(f"unknown parallel policy {n.policy!r}")
    if done:
        p.add(S)
    if undone:
        p.add(R)
    return frozenset(p)


def has_memory(n, poss) -> bool:
    """Does this node need a memory state variable at all?"""
    if isinstance(n, (M.Sequence, M.Selector, M.Parallel)):
        return n.memory and any(R in poss[c.id] for c in n.children)
    if isinstance(n, M.Repeat):
        return n.n > 1 and S in poss[n.child.id]
    if isinstance(n, M.Retry):
        return n.n > 1 and F in poss[n.child.id]
    if isinstance(n, M.Timeout):
        return n.n >= 1 and R in poss[n.child.id]
    if isinstance(n, M.OneShot):
        return True
    return False


def state_variables(model: M.Model, poss: dict) -> tuple[set, set]:
    """(variables whose pre-tick value is observable, variables written somewhere)."""
    lv = _Liveness(model, poss)
    prereq = model.prerequisite
    if isinstance(prereq, M.Lit) and prereq.value is True:
        prereq = None
    lv.check(prereq, frozenset())
    m = lv.node(model.root, frozenset())
    if prereq is not None:
        m = frozenset()  # the path where the tree is not ticked writes nothing
    m = lv.stmts(model.environment, m)
    live = lv.live
    for v in model.variables:
        if v not in m:
            live.add(v)
    for v in model.variables.values():  # an initial constraint reads the initial values
        if v.init_expr is not None:
            live |= expr_vars(v.init_expr)
    for spec in model.specs.values():
        if spec.expr is not None:
            live |= expr_vars(spec.expr)
        if spec.formula is not None:
            formula_vars(spec.formula, live)
    return live, lv.written


class _Liveness:
    """The must-write pass of `state_variables`: each method takes the set of
    variables surely written so far in the tick (`must`) and returns it after
    the construct; a read of a variable not in `must` makes it live."""

    def __init__(self, model: M.Model, poss: dict):
        self.model = model
        self.poss = poss
        self.live: set = set()
        self.written: set = set()

    def check(self, e, must):
        if e is not None:
            for v in expr_vars(e):
                if v not in must:
                    self.live.add(v)

    def _write(self, var, must) -> frozenset:
        self.written.add(var)
        return must | {var}

    def stmts(self, body, must: frozenset) -> frozenset:
        for s in body:
            if isinstance(s, M.Assign):
                self.check(s.expr, must)
                must = self._write(s.var, must)
            elif isinstance(s, M.Choose):
                must = self._write(s.var, must)
            elif isinstance(s, M.ChooseExpr):
                for o in s.options:
                    self.check(o, must)
                must = self._write(s.var, must)
            elif isinstance(s, M.If):
                self.check(s.cond, must)
                must = self.stmts(s.then, must) & self.stmts(s.other, must)
            elif isinstance(s, M.MonitorStmt):
                decl = self.model.monitors.get(s.monitor)
                if decl is not None:
                    for a in decl.atoms.values():
                        self.check(a, must)
                must = self._write(s.var, must)
            elif isinstance(s, M.Return):
                self.check(s.status, must)
        return must

    def node(self, n, must: frozenset) -> frozenset:
        if isinstance(n, M.Check):
            self.check(n.cond, must)
            return must
        if isinstance(n, M.Action):
            return self.stmts(n.body, must)
        if isinstance(n, (M.Sequence, M.Selector, M.Parallel)):
            return self._composite(n, must)
        if isinstance(n, (M.Inverter, M.Force, M.Repeat, M.Retry, M.Timeout)):
            return self.node(n.child, must)
        if isinstance(n, M.OneShot):
            self.node(n.child, must)
            return must
        if isinstance(n, M.BtNode):  # children run conditionally (a Switch reads its variable first)
            self.check(n.var, must)
            for c in n.children:
                self.node(c, must)
            return must
        if isinstance(n, M.EternalGuard):  # the guard reads, then the child may not run
            self.check(n.cond, must)
            self.node(n.child, must)
            return must
        raise TypeError(n)

    def _composite(self, n, must: frozenset) -> frozenset:
        """A child surely runs only while every earlier sibling surely continued."""
        if has_memory(n, self.poss):
            for c in n.children:
                self.node(c, must)
            return must
        cont = {M.Sequence: S, M.Selector: F}.get(type(n))
        m, result, definite = must, must, True
        for c in n.children:
            m = self.node(c, m)
            if definite:
                result = m
            if cont is not None:
                definite = definite and self.poss[c.id] == frozenset([cont])
        return result
