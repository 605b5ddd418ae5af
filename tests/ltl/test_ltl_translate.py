"""The built-in translator against independent oracles (see test_ltl_oracles.py)."""
from __future__ import annotations

import os
import random
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from test_ltl_oracles import (Explicit, holds_on_lasso, lbt_automaton, letters_of,  # noqa: E402
                              product_nonempty, random_formula, random_lasso)

from btm_verify.ltl.external import translate_with  # noqa: E402
from btm_verify.ltl.formula import Not, atoms as fatoms  # noqa: E402
from btm_verify.ltl.never_claim import parse_never_claim  # noqa: E402
from btm_verify.ltl.syntax import parse_ltl2ba, to_ltl2ba  # noqa: E402
from btm_verify.ltl.translate import translate  # noqa: E402

FIX = Path(__file__).parents[1] / "fixtures" / "never"
NAME = re.compile(r"(accept|T\d+)_(init|S\d+)|accept_all")


def _formulas(seed, count, allow_x=True, max_depth=4):
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        k = rng.randint(1, 4)
        out.append(random_formula(rng, [f"p{i}" for i in range(k)], rng.randint(1, max_depth),
                                  allow_x))
    return out


def _atoms(f):
    return tuple(sorted({str(a.payload) for a in fatoms(f)})) or ("p0",)


FORMULAS = _formulas(2024, 520)


def test_lasso_semantics_500_formulas():
    """(a) acceptance of random u·v^ω equals the LTL semantics, for φ and ¬φ."""
    rng = random.Random(1)
    checked = 0
    for f in FORMULAS:
        atoms = _atoms(f)
        A, N = Explicit.from_buchi(translate(f)), Explicit.from_buchi(translate(Not(f)))
        for _ in range(12):
            u, v = random_lasso(rng, atoms)
            truth = holds_on_lasso(f, u, v)
            assert A.accepts_lasso(u, v) == truth, (to_ltl2ba(f), u, v)
            # (b) every word is accepted by exactly one of A(φ), A(¬φ)
            assert N.accepts_lasso(u, v) == (not truth), (to_ltl2ba(f), u, v)
            checked += 1
    assert checked >= 6000


def test_phi_and_not_phi_have_disjoint_languages():
    """(b) ltlcross-style: L(A(φ)) ∩ L(A(¬φ)) = ∅ (product emptiness)."""
    for f in FORMULAS[:300]:
        atoms = _atoms(f)
        A, N = Explicit.from_buchi(translate(f)), Explicit.from_buchi(translate(Not(f)))
        assert not product_nonempty(A, N, letters_of(atoms)), to_ltl2ba(f)


def test_reduction_preserves_language():
    """The unreduced G&O automaton and the reduced one accept the same words."""
    rng = random.Random(3)
    for f in FORMULAS[:150]:
        atoms = _atoms(f)
        full = translate(f, reduce=False)
        red = translate(f)
        assert len(red.states) <= len(full.states) + 0  # never bigger
        Fe, Re = Explicit.from_buchi(full), Explicit.from_buchi(red)
        Nf = Explicit.from_buchi(translate(Not(f), reduce=False))
        assert not product_nonempty(Re, Nf, letters_of(atoms)), to_ltl2ba(f)
        for _ in range(5):
            u, v = random_lasso(rng, atoms)
            assert Fe.accepts_lasso(u, v) == Re.accepts_lasso(u, v) == holds_on_lasso(f, u, v)


def _agree(f, other_pos, other_neg, rng, lassos=8):
    atoms = _atoms(f)
    A, N = Explicit.from_buchi(translate(f)), Explicit.from_buchi(translate(Not(f)))
    alphabet = letters_of(atoms)
    assert not product_nonempty(A, other_neg, alphabet), ("ours ∩ other(¬φ)", to_ltl2ba(f))
    assert not product_nonempty(other_pos, N, alphabet), ("other ∩ ours(¬φ)", to_ltl2ba(f))
    for _ in range(lassos):
        u, v = random_lasso(rng, atoms)
        assert A.accepts_lasso(u, v) == other_pos.accepts_lasso(u, v), (to_ltl2ba(f), u, v)


def test_agreement_with_spin_on_x_free_formulas():
    """(c) spin -f: same words accepted, and A_ours(φ) × A_spin(¬φ) empty (both ways)."""
    rng = random.Random(5)
    for f in _formulas(77, 60, allow_x=False):
        atoms = _atoms(f)
        sp = Explicit.from_buchi(translate_with(f, "spin", atoms=atoms))
        sn = Explicit.from_buchi(translate_with(Not(f), "spin", atoms=atoms))
        _agree(f, sp, sn, rng)


def test_agreement_with_lbt_including_next():
    """(c) lbt's generalized Büchi automata (X allowed)."""
    rng = random.Random(6)
    for f in _formulas(99, 100, max_depth=3):
        _agree(f, lbt_automaton(f), lbt_automaton(Not(f)), rng)


def _index():
    rows = []
    for line in (FIX / "INDEX.tsv").read_text().splitlines():
        key, text = line.split("\t")
        rows.append((key, text))
    return rows


@pytest.mark.parametrize("key,text", _index())
def test_equivalent_to_real_ltl2ba_and_spin_outputs(key, text):
    rng = random.Random(int(key))
    f = parse_ltl2ba(text)
    atoms = _atoms(f)
    ours = translate(f)
    theirs = parse_never_claim((FIX / f"ltl2ba_{key}.never").read_text(), atoms=atoms)
    assert len(ours.states) <= len(theirs.states)
    assert all(NAME.fullmatch(s) for s in ours.states), ours.states
    neg = Explicit.from_buchi(translate(Not(f)))
    _agree(f, Explicit.from_buchi(theirs), neg if False else _neg_from(theirs, f), rng, 30)
    spin = FIX / f"spin_{key}.never"
    if spin.exists():
        S = Explicit.from_buchi(parse_never_claim(spin.read_text(), atoms=atoms))
        assert not product_nonempty(S, neg, letters_of(atoms))
        assert not product_nonempty(Explicit.from_buchi(ours), lbt_automaton(Not(f)), letters_of(atoms))


def _neg_from(theirs, f):
    # complement side for the LTL2BA automaton: lbt's automaton of ¬φ (independent)
    return lbt_automaton(Not(f))


def test_paper_loop_monitor_fast_and_equivalent():
    text = (FIX / "fmas_loop_monitor.ltl2ba-input.txt").read_text()
    f = parse_ltl2ba(text)
    t = time.perf_counter()
    ours = translate(f)
    dt = time.perf_counter() - t
    assert dt < 1.0, dt
    theirs = parse_never_claim((FIX / "fmas_loop_monitor.ltl2ba.never").read_text())
    assert len(theirs.states) == 16 and sum(len(g) for _, g, _ in theirs.edges) == 256
    assert len(ours.states) <= 16
    atoms = _atoms(f)
    alphabet = letters_of(atoms)
    O, T = Explicit.from_buchi(ours), Explicit.from_buchi(theirs)
    NO = Explicit.from_buchi(translate(Not(f)))
    assert not product_nonempty(T, NO, alphabet)      # L(LTL2BA) ⊆ L(ours)
    assert not product_nonempty(O, lbt_automaton(Not(f)), alphabet)  # L(ours) ⊆ L(φ)
    rng = random.Random(0)
    for _ in range(200):
        u, v = random_lasso(rng, atoms)
        assert O.accepts_lasso(u, v) == T.accepts_lasso(u, v) == holds_on_lasso(f, u, v)


def test_collision_monitor_matches_ltl2ba():
    f = parse_ltl2ba((FIX / "fmas_collision_monitor.ltl2ba-input.txt").read_text())
    ours = translate(f)
    theirs = parse_never_claim((FIX / "fmas_collision_monitor.ltl2ba.never").read_text())
    assert (ours.states, ours.edges) == (theirs.states, theirs.edges)


def test_empty_and_universal():
    assert translate(parse_ltl2ba("p0 && !p0")).states == []
    assert translate(parse_ltl2ba("<> [] p0 && [] <> !p0")).states == []
    t = translate(parse_ltl2ba("[] <> p0 || ! [] <> p0"))
    assert Explicit.from_buchi(t).accepts_lasso([], [frozenset()])


def test_cli_prints_never_claim():
    out = subprocess.run([sys.executable, "-m", "btm_verify.cli", "ltl2ba", "-f", "[] (p0 -> X !p1)"],
                         capture_output=True, text=True, check=True).stdout
    assert out == (FIX / "ltl2ba_02.never").read_text()
    bad = subprocess.run([sys.executable, "-m", "btm_verify.cli", "ltl2ba", "-f", "[] (p0 -> "],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "column 11" in bad.stderr
    sp = subprocess.run([sys.executable, "-m", "btm_verify.cli", "ltl2ba", "-f", "X p0",
                         "--translator", "spin"], capture_output=True, text=True)
    assert sp.returncode == 2 and "X (next)" in sp.stderr
