"""Syntactic safety: negation normal form, the safe fragment, conjunct splitting.

`nnf(f)` pushes negations down to atoms and constants (implies and iff
expanded; ``not (a U b) = not a R not b``, ``not (a R b) = not a U not b``,
``not (a W b) = not b U (not a and not b)``, ``not X a = X not a``,
``not G a = F not a``), folding constants on the way (``X true = true``,
``p and not p = false``, ... see `_simplify`). A formula is *syntactically safe* when its
NNF has no F and no U (only X, G, W, R and boolean connectives): every
violating word then has a finite bad prefix. Its negation is *syntactically
co-safe* (X, F, U only). `safety_conjuncts` splits a safe formula into
conjuncts (``G (a and b) = G a and G b``): a word violates the conjunction
iff it violates one conjunct, so one monitor per conjunct decides the same.

Written from the definitions, independent of the translator's own NNF
(ltl/translate.py), because the counterexample confirmation uses it.
"""
from __future__ import annotations

from .formula import FALSE, TRUE, Atom, BinOp, Const, Formula, Not, PathQ, UnOp


def nnf(f: Formula, neg: bool = False) -> Formula:
    """f (or not f, with `neg`) in negation normal form, constants folded.

    Only atoms are negated in the result (`Not(Atom)`); W and R stay as they are."""
    if isinstance(f, Const):
        return Const(f.value != neg)
    if isinstance(f, Atom):
        return Not(f) if neg else f
    if isinstance(f, Not):
        return nnf(f.arg, not neg)
    if isinstance(f, PathQ):
        raise TypeError(f"a CTL formula is not LTL: {f!r}")
    if isinstance(f, UnOp):
        a = nnf(f.arg, neg)
        op = {"X": "X", "G": "F", "F": "G"}[f.op] if neg else f.op
        return _simplify(UnOp(op, a))
    if isinstance(f, BinOp):
        if f.op == "implies":
            return nnf(BinOp("or", Not(f.left), f.right), neg)
        if f.op == "iff":
            both = BinOp("and", f.left, f.right)
            neither = BinOp("and", Not(f.left), Not(f.right))
            return nnf(BinOp("or", both, neither), neg)
        if f.op in ("and", "or"):
            op = {"and": "or", "or": "and"}[f.op] if neg else f.op
            return _simplify(BinOp(op, nnf(f.left, neg), nnf(f.right, neg)))
        if f.op in ("U", "R"):
            op = {"U": "R", "R": "U"}[f.op] if neg else f.op
            return _simplify(BinOp(op, nnf(f.left, neg), nnf(f.right, neg)))
        if f.op == "W":
            if not neg:
                return _simplify(BinOp("W", nnf(f.left), nnf(f.right)))
            nb = nnf(f.right, True)
            return _simplify(BinOp("U", nb, _simplify(BinOp("and", nnf(f.left, True), nb))))
    raise TypeError(f"not an LTL formula: {f!r}")


def _simplify(f: Formula) -> Formula:
    """One step of constant folding at the top of an NNF formula."""
    if isinstance(f, UnOp) and isinstance(f.arg, Const):
        return f.arg  # X c = G c = F c = c
    if isinstance(f, BinOp):
        a, b = f.left, f.right
        if f.op == "and":
            if a == FALSE or b == FALSE or _complementary(a, b):
                return FALSE
            return b if a == TRUE else a if b == TRUE else f
        if f.op == "or":
            if a == TRUE or b == TRUE or _complementary(a, b):
                return TRUE
            return b if a == FALSE else a if b == FALSE else f
        if f.op == "U":  # a U true = true, a U false = false, false U b = b, true U b = F b
            if isinstance(b, Const):
                return b
            return b if a == FALSE else UnOp("F", b) if a == TRUE else f
        if f.op == "R":  # a R true = true, a R false = false, true R b = b, false R b = G b
            if isinstance(b, Const):
                return b
            return b if a == TRUE else UnOp("G", b) if a == FALSE else f
        if f.op == "W":  # a W true = true, true W b = true, false W b = b, a W false = G a
            if b == TRUE or a == TRUE:
                return TRUE
            return b if a == FALSE else UnOp("G", a) if b == FALSE else f
    return f


def _complementary(a: Formula, b: Formula) -> bool:
    """a and b are an atom and its negation (p and not p)."""
    return (isinstance(a, Not) and a.arg == b) or (isinstance(b, Not) and b.arg == a)


def _ops(f: Formula):
    if isinstance(f, UnOp):
        yield f.op
    elif isinstance(f, BinOp):
        yield f.op
    for c in f.children():
        yield from _ops(c)


def is_safety(f: Formula) -> bool:
    """f is syntactically safe: its NNF has no F and no U (and f has no CTL quantifier)."""
    try:
        g = nnf(f)
    except TypeError:
        return False
    return not ({"F", "U"} & set(_ops(g)))


def is_co_safety(f: Formula) -> bool:
    """f (in NNF) is syntactically co-safe: X, F, U and boolean connectives only."""
    return not ({"G", "R", "W", "implies", "iff"} & set(_ops(f)))


def safety_conjuncts(f: Formula) -> list[Formula]:
    """The conjuncts of the NNF of a safe formula, `G` distributed over `and`
    (in order, duplicates dropped). A word satisfies f iff it satisfies all."""
    out: list = []

    def split(g, under_g):
        if isinstance(g, BinOp) and g.op == "and":
            split(g.left, under_g)
            split(g.right, under_g)
        elif isinstance(g, UnOp) and g.op == "G":
            split(g.arg, True)
        else:
            c = UnOp("G", g) if under_g and not (isinstance(g, Const) and g.value) else g
            if c != TRUE and c not in out:
                out.append(c)

    split(nnf(f), False)
    return out
