"""Exact LTL semantics on an ultimately periodic word (a lasso).

The word is positions 0..n-1; after position n-1 it continues at `loop`
(so positions loop..n-1 repeat forever). `truth(payload, i)` gives the value
of an atom at position i. Used to confirm counterexamples, independently of
any automaton.
"""
from __future__ import annotations

from typing import Callable

from .formula import Atom, BinOp, Const, Formula, Not, UnOp


def evaluate(f: Formula, n: int, loop: int, truth: Callable[[object, int], bool]) -> bool:
    """Truth of f at position 0 of the lasso word."""
    succ = [i + 1 for i in range(n - 1)] + [loop]
    cache: dict = {}

    def val(g: Formula) -> list[bool]:
        if g in cache:
            return cache[g]
        if isinstance(g, Const):
            v = [g.value] * n
        elif isinstance(g, Atom):
            v = [bool(truth(g.payload, i)) for i in range(n)]
        elif isinstance(g, Not):
            v = [not b for b in val(g.arg)]
        elif isinstance(g, UnOp) and g.op == "X":
            a = val(g.arg)
            v = [a[succ[i]] for i in range(n)]
        elif isinstance(g, UnOp):  # G a = false R a, F a = true U a
            op = "R" if g.op == "G" else "U"
            v = val(BinOp(op, Const(g.op == "F"), g.arg))
        elif isinstance(g, BinOp) and g.op in ("and", "or", "implies", "iff"):
            a, b = val(g.left), val(g.right)
            fn = {"and": lambda x, y: x and y, "or": lambda x, y: x or y,
                  "implies": lambda x, y: (not x) or y, "iff": lambda x, y: x == y}[g.op]
            v = [fn(x, y) for x, y in zip(a, b)]
        elif isinstance(g, BinOp) and g.op == "W":  # a W b = b R (a or b)
            v = val(BinOp("R", g.right, BinOp("or", g.left, g.right)))
        elif isinstance(g, BinOp) and g.op == "U":
            v = _until(val(g.left), val(g.right), succ)
        elif isinstance(g, BinOp) and g.op == "R":
            # a R b = not (not a U not b)
            na = [not x for x in val(g.left)]
            nb = [not x for x in val(g.right)]
            v = [not x for x in _until(na, nb, succ)]
        else:
            raise TypeError(f"not an LTL formula: {g!r}")
        cache[g] = v
        return v

    return val(f)[0]


def _until(a: list[bool], b: list[bool], succ: list[int]) -> list[bool]:
    """a U b as the least fixpoint of  v = b or (a and v∘succ)."""
    v = list(b)
    changed = True
    while changed:
        changed = False
        for i in range(len(v)):
            if not v[i] and a[i] and v[succ[i]]:
                v[i] = True
                changed = True
    return v
