"""Interval narrowing on conditions, for the range check of assignments.

In `if n < 5 { n := n + 1 }` with `n: 0..5`, the assignment only runs when
n <= 4, so `n + 1` lies in 1..5 and stays in the domain. The checker keeps,
while it types a statement list, the intervals that the conditions around
the current point (and earlier assignments in the same list) prove for
integer variables, and uses them instead of the declared domain when it
computes an expression's interval (`Narrowing._interval`).

What narrows: comparisons `<`, `<=`, `>`, `>=`, `==`, `!=` of a variable with
any integer expression (a constant, or an expression whose interval is used),
either side; `not`, `and`, `or`, `implies` of those; `v in {…}` for a set of
integers (its hull). Everything else narrows nothing (sound: the declared
domain is kept). Where narrowing applies: the branches of `if` statements,
of `if-then-else` expressions and of guard `case` arms (each arm also under
the negation of the earlier ones). An assignment `v := e` sets v's interval
to e's (it was checked to lie in v's domain); `v := any` forgets it; after
an `if` statement, what holds at the end of both branches holds (the hull).
The nodes keep their declared types: only the intervals used by the check
are narrower.
"""
from __future__ import annotations

from contextlib import contextmanager

from .. import model as m

Facts = dict  # variable name -> (lo, hi); None: the condition cannot hold


def _meet(a, b):
    """Both hold: per variable the intersection; None if one cannot hold."""
    if a is None or b is None:
        return None
    out = dict(a)
    for k, (lo, hi) in b.items():
        if k in out:
            lo, hi = max(lo, out[k][0]), min(hi, out[k][1])
            if lo > hi:
                return None
        out[k] = (lo, hi)
    return out


def _join(a, b):
    """One of them holds: the variables both constrain, with the hull."""
    if a is None or b is None:
        return b if a is None else a
    return {k: (min(a[k][0], b[k][0]), max(a[k][1], b[k][1])) for k in a.keys() & b.keys()}


_MIRROR = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}
_NEGATE = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}


def _compare(op: str, var: tuple, other: tuple):
    """var's interval once `var op e` holds (var in `var`, e in `other`), or None."""
    (lo, hi), (a, b) = var, other
    if op == "<":
        hi = min(hi, b - 1)
    elif op == "<=":
        hi = min(hi, b)
    elif op == ">":
        lo = max(lo, a + 1)
    elif op == ">=":
        lo = max(lo, a)
    elif op == "==":
        lo, hi = max(lo, a), min(hi, b)
    elif a == b:  # `!=` one value: cut it off at an end
        lo, hi = lo + (lo == a), hi - (hi == a)
    return (lo, hi) if lo <= hi else None


def facts(cond: m.Expr, truth: bool, interval):
    """The intervals that `cond` having the value `truth` proves, {name: (lo, hi)},
    or None when it cannot have that value. `interval(e)` is the interval of
    an expression at this point (a variable's: its current narrowing)."""
    if isinstance(cond, m.Unary) and cond.op == "not":
        return facts(cond.arg, not truth, interval)
    if isinstance(cond, m.Lit) and isinstance(cond.value, bool):
        return {} if cond.value == truth else None
    if isinstance(cond, m.Binary) and cond.op in ("and", "or", "implies"):
        left_truth = (not truth) if cond.op == "implies" else truth
        both = truth if cond.op == "and" else not truth  # and: a∧b; or/implies false: both parts false
        fa, fb = facts(cond.left, left_truth, interval), facts(cond.right, truth, interval)
        return _meet(fa, fb) if both else _join(fa, fb)
    if isinstance(cond, m.Binary) and cond.op in _MIRROR and isinstance(cond.left.type, m.IntType):
        op = cond.op if truth else _NEGATE[cond.op]
        out: Facts | None = {}
        for side, other, o in ((cond.left, cond.right, op), (cond.right, cond.left, _MIRROR[op])):
            if isinstance(side, m.Var):
                r = _compare(o, interval(side), interval(other))
                out = _meet(out, None if r is None else {side.name: r})
        return out
    if isinstance(cond, m.InSet) and truth and len(cond.elems) == 1 and isinstance(cond.elems[0], m.Var) \
            and isinstance(cond.elems[0].type, m.IntType):
        hull = _hull(cond.members)
        if hull is None:
            return None
        r = _compare("==", interval(cond.elems[0]), hull)
        return None if r is None else {cond.elems[0].name: r}
    return {}


def _hull(members):
    """(min, max) of a set of 1-tuples of integers, or None when empty."""
    if hasattr(members, "hull"):
        hull = members.hull()
        return (hull[0].lo, hull[0].hi) if hull is not None else None
    vals = [t[0] for t in members]
    return (min(vals), max(vals)) if vals else None


class Narrowing:
    """Part of `Checker`: `self.narrow` maps integer variables to the interval
    proven at the point being typed (see the module docstring)."""

    def _interval(self, e: m.Expr) -> tuple:
        if isinstance(e, m.Var) and e.name in self.narrow:
            return self.narrow[e.name]
        return e.type.lo, e.type.hi

    @contextmanager
    def _assuming(self, conds):
        """Type under the assumption that every (cond, truth) of `conds` holds;
        yields False when they cannot all hold (the code is unreachable)."""
        saved = self.narrow
        narrow = dict(saved)
        possible = True
        for cond, truth in conds:
            self.narrow = narrow
            found = facts(cond, truth, self._interval)
            if found is None:  # this code cannot run; the declared domains are sound
                possible = False
                continue
            for name, r in found.items():
                var = self.variables.get(name)
                if var is not None and isinstance(var.type, m.IntType):
                    narrow[name] = r
        self.narrow = narrow
        try:
            yield possible
        finally:
            self.narrow = saved

    def _assigned_interval(self, name: str, e: m.Expr) -> None:
        """After `name := e`: the variable's interval is e's."""
        var = self.variables[name]
        if isinstance(var.type, m.IntType) and isinstance(e.type, m.IntType):
            lo, hi = self._interval(e)
            self.narrow = {**self.narrow, name: (max(lo, var.type.lo), min(hi, var.type.hi))}
        else:
            self._forget([name])

    def _after_branches(self, then_end, other_end) -> None:
        """After an `if`: what holds at the end of both branches (None: the
        branch cannot run)."""
        if then_end is None or other_end is None:
            if then_end is not None or other_end is not None:
                self.narrow = dict(then_end if other_end is None else other_end)
            return
        self.narrow = {k: (min(then_end[k][0], other_end[k][0]), max(then_end[k][1], other_end[k][1]))
                       for k in then_end.keys() & other_end.keys()}

    def _forget(self, names) -> None:
        if any(n in self.narrow for n in names):
            self.narrow = {k: v for k, v in self.narrow.items() if k not in names}
