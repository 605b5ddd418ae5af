"""Choices that only pick a variable's next value: written as a set in `next()`, not as state.

The lowering gives every `any` statement a free variable (`ch_…`, a VAR of the
.smv, pinned by an INVAR when its statement does not run). When the choice
is the variable's last write of the tick and nothing but `next(v)` reads that
stage (no later statement, spec, monitor, INVAR or other define), the VAR
carries no information a spec can see in the state it is in: NuSMV only needs
"the next value of v is any of these". So

    ch : 0..19;  v_s1 := (rc ? ch : v);  next(v) := v_s1;  INVAR (rc | ch = 0)

is written as ``next(v) := (rc ? 0..19 : v);`` — the same transition
relation projected on the remaining variables, without the choice in every
state. (This is how BehaVerify writes an environment update's choice, and
why its .smv was faster on CTL specs such as `AG AX p`: docs/migrating-from-behaverify.md.)

`fold_choices(ts)` only finds these; smv/emit.py writes them, and a
counterexample's values of a folded choice and of its stages are read back
from the next state (traces/build.py). The AIGER path is unchanged (there a
choice is an input, never state).

*Stage folds* (`Folded.stages`): a choice whose only write is a stage that is
also read elsewhere in the tick (the drone's ``goal_x_s1``, read by the policy)
cannot become a set in next(). When the choice has the stage's type and the
stage otherwise keeps a state variable v, the stage itself becomes the VAR and
the choice disappears:

    ch : 0..19;  v_s1 := (rc ? ch : v);  INVAR (rc | ch = 0)
    -->  v_s1 : 0..19;  INVAR (rc | v_s1 = v)

(states x choice values and states x stage values are in one-to-one
correspondence, so every verdict is the same; the choice's value in a tick is
the stage's, traces/build.py). Only done when smv/order.py gives an order,
which interleaves the stage's bits with its variable's: then the policy reads
one variable per bit position instead of an if-then-else over a choice placed
last (dense 15x15 `AG AF` liveness 35 -> 6 s CPU, docs/engines-abc.md).
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

from ..ir.ts import BoolT, Const, Ite, Op, Ref, refs


@dataclass
class Fold:
    choice: str       # the choice VAR that disappears
    var: str          # the state variable whose next() takes the set
    cond: object      # Expr: the statement runs (None: always)
    prev: object      # Expr: the value otherwise (None: always)
    defines: list = field(default_factory=list)  # the stage defines that disappear (first = the write)


@dataclass
class StageFold:
    choice: str       # the choice VAR that disappears
    stage: str        # the stage define that becomes a VAR of the same type
    cond: object      # Expr: the statement runs (None: always)
    prev: object      # Expr: the stage's value otherwise (None: always)


@dataclass
class Folded:
    folds: list = field(default_factory=list)
    removed: set = field(default_factory=set)    # every symbol no longer in the .smv (a folded stage: a VAR now)
    invars: set = field(default_factory=set)     # indexes of ts.invars that disappear (the pins)
    stages: list = field(default_factory=list)   # StageFold

    def by_var(self) -> dict:
        return {f.var: f for f in self.folds}


def _users(ts) -> dict:
    """symbol -> list of (kind, who) reading it."""
    users = defaultdict(list)

    def add(expr, who):
        for name in refs(expr):
            users[name].append(who)
    for d in ts.defines:
        add(d.expr, ("define", d.name))
    for v in ts.state_vars:
        if v.next is not None:
            add(v.next, ("next", v.name))
    for a in ts.aux_vars:
        add(a.expr, ("aux", a.name))
    for i, e in enumerate(ts.invars):
        add(e, ("invar", i))
    for e in ts.inits:
        add(e, ("init", None))
    for p in ts.specs:
        add(p.expr, ("spec", p.name))
    for inst in ts.instances:
        for a in inst.args:
            add(a, ("instance", inst.name))
    return users


def _is_pin(e, choice: str) -> bool:
    """`rc | choice = CONST`, or `rc | !choice` for a boolean (statements.py's pin of an unused choice)."""
    if not (isinstance(e, Op) and e.op == "or"):
        return False
    hits = [a for a in e.args if choice in refs(a)]
    if len(hits) != 1 or not isinstance(hits[0], Op):
        return False
    pin = hits[0]
    if pin.op in ("not", "!") and pin.args == (Ref(choice),):
        return True
    return (pin.op in ("=", "==", "eq") and Ref(choice) in pin.args and any(isinstance(x, Const) for x in pin.args))


def fold_choices(ts) -> Folded:
    """The folds of `ts`: sets in next(), and stage folds when smv/order.py gives an order."""
    out, stages = _scan(ts)
    if stages and not ts.var_blocks:
        from .order import variable_order

        if variable_order(ts) is not None:  # it interleaves each stage with its variable
            for s, pins in stages:
                out.stages.append(s)
                out.removed |= {s.choice, s.stage}
                out.invars |= set(pins)
    return out


def stage_folds(ts) -> list:
    """The stage folds `fold_choices` makes when an order is given (smv/order.py places them)."""
    return [s for s, _ in _scan(ts)[1]]


def _scan(ts):
    """The folds into next(), and the stage fold candidates with the indexes of their pins."""
    out, stages = Folded(), []
    users = _users(ts)
    defines = {d.name: d for d in ts.defines}
    nexts = {v.name: v for v in ts.state_vars}
    for c in ts.choices:
        uses = users.get(c.name, [])
        writes = [w for w in uses if w[0] == "define"]
        pins = [w for w in uses if w[0] == "invar" and _is_pin(ts.invars[w[1]], c.name)]
        if len(writes) != 1 or len(writes) + len(pins) != len(uses):
            continue
        d = defines[writes[0][1]]
        e = d.expr
        if e == Ref(c.name):  # the statement always runs
            cond, prev = None, None
        elif isinstance(e, Ite) and e.then == Ref(c.name) and c.name not in refs(e.cond) | refs(e.other):
            cond, prev = e.cond, e.other
        else:
            continue
        chain, name = [d.name], d.name
        while True:  # aliases `v_s2 := v_s1` down to `next(v) := v_sK`
            u = users.get(name, [])
            if len(u) != 1:
                chain = None
                break
            kind, who = u[0]
            if kind == "next" and nexts[who].next == Ref(name):
                var = who
                break
            if kind == "define" and defines[who].expr == Ref(name):
                chain.append(who)
                name = who
                continue
            chain = None
            break
        if chain is None:  # the stage is read elsewhere too; folded when it keeps a state variable
            if c.type == d.type and isinstance(prev, Ref) and prev.name in nexts:  # (order.py interleaves them)
                stages.append((StageFold(c.name, d.name, cond, prev), [w[1] for w in pins]))
            continue
        out.folds.append(Fold(c.name, var, cond, prev, chain))
        out.removed |= {c.name, *chain}
        out.invars |= {w[1] for w in pins}
    return out, stages


def choice_set(t, type_str) -> str:
    """The SMV set of every value of type `t`."""
    return "{TRUE, FALSE}" if isinstance(t, BoolT) else type_str(t)
