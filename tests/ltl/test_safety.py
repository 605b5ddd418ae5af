"""Syntactic safety (ltl/safety.py), strong finite semantics (ltl/finite.py) and the
safety monitors (monitors/safety.py), against the independent lasso oracle of
tests/test_ltl_oracles.py on random safe formulas and random lassos."""
from __future__ import annotations

import os
import random
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

sys.path.insert(0, os.path.dirname(__file__))
from test_ltl_oracles import holds_on_lasso, random_formula, random_lasso  # noqa: E402

from btm_verify.ltl.finite import holds_strongly  # noqa: E402
from btm_verify.ltl.formula import FALSE, TRUE, Atom, BinOp, Not, UnOp  # noqa: E402
from btm_verify.ltl.safety import is_co_safety, is_safety, nnf, safety_conjuncts  # noqa: E402
from btm_verify.monitors.safety import safety_monitors  # noqa: E402

ATOMS = ("p0", "p1", "p2")
p, q = Atom("p0"), Atom("p1")


def _lit(rng):
    a = Atom(rng.choice(ATOMS))
    return Not(a) if rng.random() < 0.4 else a


def random_safe(rng, depth):
    """A random syntactically safe formula: X G W R and/or over safe parts, `not`
    of a co-safe part, co-safe -> safe."""
    if depth <= 0 or rng.random() < 0.2:
        return _lit(rng)
    k = rng.choice(["and", "or", "X", "G", "W", "R", "not", "implies"])
    if k in ("and", "or", "W", "R"):
        return BinOp(k, random_safe(rng, depth - 1), random_safe(rng, depth - 1))
    if k in ("X", "G"):
        return UnOp(k, random_safe(rng, depth - 1))
    if k == "not":
        return Not(random_co_safe(rng, depth - 1))
    return BinOp("implies", random_co_safe(rng, depth - 1), random_safe(rng, depth - 1))


def random_co_safe(rng, depth):
    if depth <= 0 or rng.random() < 0.2:
        return _lit(rng)
    k = rng.choice(["and", "or", "X", "F", "U"])
    if k in ("and", "or", "U"):
        return BinOp(k, random_co_safe(rng, depth - 1), random_co_safe(rng, depth - 1))
    return UnOp(k, random_co_safe(rng, depth - 1))


def test_classification():
    assert is_safety(UnOp("G", p)) and is_safety(BinOp("W", p, q)) and is_safety(BinOp("R", p, q))
    assert is_safety(Not(UnOp("F", p))) and is_safety(Not(BinOp("U", p, q)))
    assert is_safety(BinOp("implies", UnOp("F", p), UnOp("X", q)))  # not F p or X q
    assert not is_safety(UnOp("F", p)) and not is_safety(BinOp("U", p, q))
    assert not is_safety(UnOp("G", UnOp("F", p))) and not is_safety(Not(BinOp("W", p, q)))
    assert not is_safety(BinOp("iff", UnOp("G", p), q))  # iff needs both polarities
    assert is_co_safety(nnf(UnOp("G", BinOp("W", p, q)), neg=True))


def test_constants_and_literals_fold():
    assert nnf(UnOp("X", FALSE)) == FALSE and nnf(BinOp("W", p, FALSE)) == UnOp("G", p)
    assert nnf(BinOp("and", p, Not(p))) == FALSE and nnf(UnOp("G", BinOp("or", Not(q), q))) == TRUE
    assert safety_conjuncts(UnOp("G", BinOp("and", p, UnOp("X", q)))) == [UnOp("G", p), UnOp("G", UnOp("X", q))]


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 10**9))
def test_nnf_and_conjuncts_keep_the_meaning(seed):
    rng = random.Random(seed)
    f = random_formula(rng, ATOMS, 4)
    u, v = random_lasso(rng, ATOMS)
    truth = holds_on_lasso(f, u, v)
    assert holds_on_lasso(nnf(f), u, v) == truth
    assert holds_on_lasso(nnf(f, neg=True), u, v) == (not truth)
    s = random_safe(rng, 4)
    assert is_safety(s)
    assert all(holds_on_lasso(c, u, v) for c in safety_conjuncts(s)) == holds_on_lasso(s, u, v)


def _death(monitors, word):
    """The first position where some conjunct monitor is dead, or None."""
    first = None
    for m in monitors:
        q = m.dfa.initial
        for i, letter in enumerate(word):
            q = m.dfa.step(q, {a: m.payloads[a] in letter for a in m.payloads})
            if q == m.dead:
                first = i if first is None else min(first, i)
                break
    return first


@settings(max_examples=400, deadline=None)
@given(st.integers(0, 10**9))
def test_monitor_dies_iff_the_lasso_violates(seed):
    """On u v^K (K past the monitors' size, so every state cycle is seen) some
    conjunct monitor dies iff u v^ω violates the formula; a dead prefix is a bad
    prefix, and the lasso word has an informative one (syntactically safe formulas
    are not pathological): the negation holds strongly on it (ltl/finite.py)."""
    rng = random.Random(seed)
    f = random_safe(rng, 4)
    u, v = random_lasso(rng, ATOMS)
    mons = safety_monitors("s", f)
    word = list(u) + list(v) * (max([m.dfa.n_states for m in mons] or [0]) + 2)
    death = _death(mons, word)
    assert (death is not None) == (not holds_on_lasso(f, u, v)), (f, u, v)
    if death is not None:
        assert holds_strongly(nnf(f, neg=True), len(word), lambda a, i: a in word[i])
        # the dead prefix itself extended any way stays violating
        for _ in range(3):
            tail = [frozenset(a for a in ATOMS if rng.random() < 0.5) for _ in range(3)]
            assert not holds_on_lasso(f, word[:death + 1] + tail[:1], tail[1:])


def test_strong_semantics_known_cases():
    a = lambda *ws: (lambda x, i: x in ws[i])  # noqa: E731
    assert holds_strongly(UnOp("F", p), 3, a(set(), set(), {"p0"}))
    assert not holds_strongly(UnOp("F", p), 2, a(set(), set()))
    assert not holds_strongly(UnOp("X", p), 1, a({"p0"}))  # no next position: strong X fails
    assert holds_strongly(BinOp("U", p, q), 3, a({"p0"}, {"p0"}, {"p1"}))
    assert not holds_strongly(BinOp("U", p, q), 3, a({"p0"}, set(), {"p1"}))
    with pytest.raises(TypeError):
        holds_strongly(UnOp("G", p), 1, a(set()))


def test_not_safe_or_too_many_atoms_has_no_monitor():
    assert safety_monitors("s", UnOp("G", UnOp("F", p))) is None
    many = UnOp("G", BinOp("or", Atom("a0"), UnOp("X", Atom("a1"))))
    for i in range(2, 18):
        many = BinOp("and", many, UnOp("G", BinOp("or", Atom(f"a{i}"), Atom(f"a{i - 1}"))))
    assert safety_monitors("s", many) is not None  # split: each conjunct is small
    wide = UnOp("G", Not(BinOp("and", Atom("a0"), UnOp("X", Atom("a1")))))
    for i in range(2, 18):
        wide = UnOp("G", BinOp("or", wide, UnOp("X", Atom(f"a{i}"))))
    assert safety_monitors("s", wide) is None  # one conjunct over 17 atoms
