"""The transition table of a BehaviorTree.CPP/Nav2 node (`model.BtNode`), for
the lowering and the status analysis.

A BT.CPP node's tick is a small program over its memory, its choice (time,
goals: Delay, Timeout, gates), a Switch's variable and the statuses its
children return. `paths(n, poss)` runs that program, interp/btcpp.py's tick
function, on every combination (children's statuses limited to `poss`) and
returns one `Path` per distinct run: what it read, which children it ticked
with which status, what it returned and the memory it left. The lowering
turns the paths into SMV definitions (ir/lower/btcpp.py). So the semantics
of each kind is written once (interp/btcpp.py, checked tick by tick against
real BT.CPP by tests/btcpp/test_btcpp_oracle.py on the interpreter *and* NuSMV);
what the differential tests check on top is this table and its encoding.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..dsl import model as M
from ..interp import btcpp as B

OTHER = "<other>"  # a Switch variable value equal to no case


@dataclass(frozen=True)
class Path:
    mem: object  # memory value before the tick (None: the node has none)
    choice: object  # the choice's value, None if the tick did not read it
    case: object  # Switch: the variable's value (a case, or OTHER); else None
    steps: tuple  # ((child index, status), ...) in tick order (a child ticked again in the tick: again)
    status: str
    new_mem: object  # memory after the tick (as the tick leaves it)
    frozen: tuple  # child indices left running untouched (WhileDoElse)


class _Need(Exception):
    pass


class _Ip:
    """Stands in for the interpreter: children return the forced statuses."""

    def __init__(self, n, forced, case):
        self.n, self.forced, self.case, self.steps = n, forced, case, []

    def _node(self, child, t, mem):
        i = next(j for j, c in enumerate(self.n.children) if c is child)
        if len(self.steps) == len(self.forced):
            raise _Need(i)
        s = self.forced[len(self.steps)]
        self.steps.append((i, s))
        return s

    def _rerun(self, child, _run, t, mem):  # a re-run of a child in the same tick: one more step
        return self._node(child, t, mem)

    def _fn(self, _expr):
        return lambda values, statuses: self.case


class _T:
    def __init__(self, choices):
        self.new_mem, self.choices, self.used, self.frozen, self.values = {}, choices, {}, set(), {}
        self.run = ""


def paths(n: M.BtNode, poss: dict) -> list[Path]:
    mems = B.domain(n) if B.default(n) is not None else (None,)
    name = B.choice_name(n)
    out = []
    for case in _cases(n):
        for mv in mems:
            for cv in ((False, True) if name else (None,)):
                out += _runs(n, poss, mv, cv, case, name)
    return _dedup(out)


def _cases(n):
    k = B.switch_cases(n.bt)
    if not k:
        return (None,)
    vals = [n.port(f"case_{i}") for i in range(1, k + 1)]
    t = n.var.type
    size = (t.hi - t.lo + 1) if isinstance(t, M.IntType) else len(t.members)
    distinct = list(dict.fromkeys(vals))
    return tuple(distinct) + ((OTHER,) if size > len(distinct) else ())


def _runs(n, poss, mv, cv, case, name):
    out, stack = [], [()]
    while stack:
        forced = stack.pop()
        ip = _Ip(n, forced, case)
        t = _T({name: cv} if name else {})
        try:
            status = B.tick(ip, n, t, {n.id: mv})
        except _Need as need:
            for s in sorted(poss[n.children[need.args[0]].id], reverse=True):
                stack.append(forced + (s,))
            continue
        frozen = tuple(i for i, c in enumerate(n.children) if c.id in t.frozen)
        read = cv if name in t.used else None
        out.append(Path(mv, read, case, tuple(ip.steps), status, t.new_mem.get(n.id), frozen))
    return out


def _dedup(ps):
    return list(dict.fromkeys(ps))


def statuses(n: M.BtNode, poss: dict) -> frozenset:
    """Every status n can return, given its children's possible statuses."""
    return frozenset(p.status for p in paths(n, poss))
