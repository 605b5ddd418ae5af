"""Strong LTL semantics on a finite word, for syntactically co-safe formulas.

The word is positions 0..n-1 and nothing after them. A co-safe formula (in
negation normal form: atoms, negated atoms, and, or, X, F, U) holds
*strongly* at i when the finite word already shows it: ``X a`` needs a
position i+1 where a holds, ``F a`` a position j >= i, ``a U b`` a position
j >= i with b, and a at i..j-1. A word that satisfies ``nnf(not φ)`` strongly
is a bad prefix of φ (every infinite continuation violates φ): this is how a
finite counterexample of a safety spec is confirmed, without any automaton.
`truth(payload, i)` gives the value of an atom at position i.
"""
from __future__ import annotations

from typing import Callable

from .formula import Atom, BinOp, Const, Formula, Not, UnOp


def holds_strongly(f: Formula, n: int, truth: Callable[[object, int], bool]) -> bool:
    """Truth of the co-safe NNF formula f at position 0 of the finite word (n >= 1)."""
    cache: dict = {}

    def val(g: Formula) -> list[bool]:
        if g in cache:
            return cache[g]
        if isinstance(g, Const):
            v = [g.value] * n
        elif isinstance(g, Atom):
            v = [bool(truth(g.payload, i)) for i in range(n)]
        elif isinstance(g, Not) and isinstance(g.arg, Atom):
            v = [not b for b in val(g.arg)]
        elif isinstance(g, UnOp) and g.op == "X":
            a = val(g.arg)
            v = [i + 1 < n and a[i + 1] for i in range(n)]
        elif isinstance(g, UnOp) and g.op == "F":
            v = _until([True] * n, val(g.arg))
        elif isinstance(g, BinOp) and g.op == "U":
            v = _until(val(g.left), val(g.right))
        elif isinstance(g, BinOp) and g.op in ("and", "or"):
            a, b = val(g.left), val(g.right)
            v = [(x and y) if g.op == "and" else (x or y) for x, y in zip(a, b)]
        else:
            raise TypeError(f"not a co-safe formula in negation normal form: {g!r}")
        cache[g] = v
        return v

    if n < 1:
        raise ValueError("a finite word has at least one position here")
    return val(f)[0]


def _until(a: list[bool], b: list[bool]) -> list[bool]:
    """a U b on a finite word, from the last position backwards (nothing after n-1)."""
    v = [False] * len(a)
    later = False
    for i in range(len(a) - 1, -1, -1):
        later = b[i] or (a[i] and later)
        v[i] = later
    return v
