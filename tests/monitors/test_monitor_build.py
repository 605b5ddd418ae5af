"""Monitor encodings against a brute-force reference built from lbt's automata.

Reference (independent of our translator): after a finite trace w, w is bad
iff lbt's automaton for φ has no accepting continuation from the states it
reached, and good iff lbt's automaton for ¬φ has none.
"""
from __future__ import annotations

import os
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))
from test_ltl_oracles import lbt_automaton, letters_of, nonempty_from, random_formula, run_states  # noqa: E402

from btm_verify.dsl.model import BOOL, Binary, EnumType, Lit, MonitorDecl, Var  # noqa: E402
from btm_verify.ltl.formula import Not, atoms as fatoms  # noqa: E402
from btm_verify.ltl.guards import guard_holds  # noqa: E402
from btm_verify.ltl.syntax import parse_ltl2ba, to_ltl2ba  # noqa: E402
from btm_verify.monitors.base import DfaMonitor, SubsetMonitor  # noqa: E402
from btm_verify.monitors.build import build_monitor, feasible_letters  # noqa: E402

FIX = Path(__file__).parents[1] / "fixtures" / "never"


def _decl(f, name="m"):
    names = sorted({str(a.payload) for a in fatoms(f)}) or ["p0"]
    return MonitorDecl(name, f, {p: None for p in names})


def _run(mon, trace):
    s = mon.initial
    for letter in trace:
        s = mon.step(s, {a: a in letter for a in mon.atoms})
    return mon.verdict(s)


class Reference:
    def __init__(self, f, alphabet):
        self.A, self.N, self.alphabet = lbt_automaton(f), lbt_automaton(Not(f)), alphabet

    def verdict(self, trace):
        if not nonempty_from(self.A, run_states(self.A, trace), self.alphabet):
            return "unsafe"
        if not nonempty_from(self.N, run_states(self.N, trace), self.alphabet):
            return "safe"
        return "unknown"


def test_dfa_exact_and_subset_sound_on_random_traces():
    rng = random.Random(8)
    differ = 0
    for _ in range(150):
        k = rng.randint(1, 3)
        atoms = [f"p{i}" for i in range(k)]
        f = random_formula(rng, atoms, rng.randint(1, 3))
        decl = _decl(f)
        dfa, sub = build_monitor(decl, "dfa"), build_monitor(decl, "subset")
        assert isinstance(dfa, DfaMonitor) and isinstance(sub, SubsetMonitor)
        ref = Reference(f, letters_of(dfa.atoms))
        for _ in range(10):
            trace = [frozenset(a for a in dfa.atoms if rng.random() < 0.5)
                     for _ in range(rng.randint(0, 6))]
            want = ref.verdict(trace)
            assert _run(dfa, trace) == want, (to_ltl2ba(f), trace)
            got = _run(sub, trace)
            # our automata are pruned, so the subset's unsafe is exact; its safe is sound
            assert (got == "unsafe") == (want == "unsafe"), (to_ltl2ba(f), trace)
            assert got != "safe" or want == "safe", (to_ltl2ba(f), trace)
            differ += got != want
    assert differ > 0  # the encodings do differ somewhere


def test_guards_partition_all_valuations():
    for text in ["[] (p0 -> X !p1)", "p0 U (p1 && X p2)", "[] <> p0 || <> [] !p0", "false", "true"]:
        mon = build_monitor(_decl(parse_ltl2ba(text)))
        for s in range(mon.n_states):
            for letter in letters_of(mon.atoms):
                val = {a: a in letter for a in mon.atoms}
                hits = [d for src, g, d in mon.delta if src == s and guard_holds(g, val)]
                assert len(hits) == 1, (text, s, letter)


def test_where_subset_and_dfa_differ():
    # φ = GF p0 ∨ FG ¬p0 is valid: every prefix is good. The DFA says safe at once;
    # the paper's subset encoding has no accepting state with a true self-loop: unknown forever.
    f = parse_ltl2ba("[] <> p0 || <> [] !p0")
    dfa, sub = build_monitor(_decl(f), "dfa"), build_monitor(_decl(f), "subset")
    trace = [frozenset({"p0"}), frozenset(), frozenset({"p0"})]
    shown = []
    for i in range(len(trace) + 1):
        shown.append((i, _run(dfa, trace[:i]), _run(sub, trace[:i])))
    print("step dfa subset:", shown)
    assert all(d == "safe" and s == "unknown" for _, d, s in shown)
    # X p0 || X !p0: good after the empty prefix; the subset needs two steps to reach accept_all
    g = parse_ltl2ba("X p0 || X !p0")
    assert _run(build_monitor(_decl(g), "dfa"), []) == "safe"
    assert [_run(build_monitor(_decl(g), "subset"), [frozenset()] * n) for n in range(3)] == \
           ["unknown", "unknown", "safe"]


def _loop_decl():
    f = parse_ltl2ba((FIX / "fmas_loop_monitor.ltl2ba-input.txt").read_text())
    move = EnumType("Move", ("left", "right", "up", "down", "stay"))
    mv = Var("move", move)

    def c(op, v):
        return Binary(op, mv, Lit(v, move), BOOL)
    atoms = {"p0": c("==", "left"), "p1": c("!=", "right"), "p2": c("==", "right"),
             "p3": c("!=", "left"), "p4": c("==", "up"), "p5": c("!=", "down"),
             "p6": c("==", "down"), "p7": c("!=", "up")}
    return f, MonitorDecl("loop", f, atoms)


def test_paper_loop_monitor_dfa_has_at_most_6_states():
    f, decl = _loop_decl()
    alphabet = feasible_letters(decl.atoms, tuple(f"p{i}" for i in range(8)))
    assert len(alphabet) == 5  # one letter per move
    t = time.perf_counter()
    dfa = build_monitor(decl, "dfa")
    assert time.perf_counter() - t < 2
    assert dfa.n_states <= 6
    unrestricted = build_monitor(decl, "dfa", feasible=False)
    assert unrestricted.n_states == 17
    ref = Reference(f, alphabet)
    rng = random.Random(2)
    for _ in range(150):
        trace = [rng.choice(alphabet) for _ in range(rng.randint(0, 6))]
        assert _run(dfa, trace) == ref.verdict(trace) == _run(unrestricted, trace), trace
    left, right = alphabet[0] if "p0" in alphabet[0] else None, None
    by_move = {m: l for m, l in zip(("left", "right", "up", "down", "stay"), [None] * 5)}
    for l in alphabet:
        for m, atom in (("left", "p0"), ("right", "p2"), ("up", "p4"), ("down", "p6")):
            if atom in l:
                by_move[m] = l
    by_move["stay"] = next(l for l in alphabet if not ({"p0", "p2", "p4", "p6"} & l))
    assert _run(dfa, [by_move["left"], by_move["right"]]) == "unsafe"
    assert _run(dfa, [by_move["left"], by_move["stay"], by_move["right"]]) == "unknown"


def test_never_file_monitor(tmp_path):
    # a hand-written claim for [] p0 with a dead end: subset says unknown, dfa unsafe
    p = tmp_path / "g.never"
    p.write_text("never {\naccept_init:\n\tif\n\t:: (p0) -> goto accept_init\n"
                 "\t:: (!p0) -> goto T0_dead\n\tfi;\nT0_dead:\n\tif\n\t:: (1) -> goto T0_dead\n\tfi;\n}\n")
    decl = MonitorDecl("g", None, {"p0": None}, never_file=str(p))
    dfa, sub = build_monitor(decl, "dfa"), build_monitor(decl, "subset")
    bad = [frozenset({"p0"}), frozenset()]
    assert _run(dfa, bad) == "unsafe" and _run(sub, bad) == "unknown"
    assert _run(dfa, bad[:1]) == "unknown"
    # safe detection without ¬φ: universal core (accept_all, or a fixpoint of accepting states)
    q = tmp_path / "f.never"
    q.write_text((FIX / "ltl2ba_03.never").read_text())
    decl2 = MonitorDecl("f", None, {"p0": None}, never_file=str(q))
    assert [_run(build_monitor(decl2, "dfa"), t) for t in ([], [frozenset()], [frozenset({"p0"})])] == \
           ["unknown", "unknown", "safe"]
    r = tmp_path / "u.never"  # accepting states covering every letter, no accept_all
    r.write_text("never {\nT0_init:\n\tif\n\t:: (p0) -> goto accept_a\n\tfi;\naccept_a:\n\tif\n"
                 "\t:: (p0) -> goto accept_a\n\t:: (!p0) -> goto accept_b\n\tfi;\naccept_b:\n"
                 "\tif\n\t:: (1) -> goto accept_a\n\tfi;\n}\n")
    decl3 = MonitorDecl("u", None, {"p0": None}, never_file=str(r))
    m3 = build_monitor(decl3, "dfa")
    assert _run(m3, []) == "unknown" and _run(m3, [frozenset({"p0"})]) == "safe"
    assert _run(m3, [frozenset()]) == "unsafe"
    assert _run(build_monitor(decl3, "subset"), [frozenset({"p0"})]) == "unknown"


def test_external_translators_give_the_same_dfa():
    f = parse_ltl2ba("[] (p0 -> <> p1) && (p1 U p2)")
    a = build_monitor(_decl(f), "dfa")
    b = build_monitor(_decl(f), "dfa", translator="spin")
    rng = random.Random(3)
    for _ in range(200):
        trace = [frozenset(x for x in a.atoms if rng.random() < 0.5) for _ in range(rng.randint(0, 5))]
        assert _run(a, trace) == _run(b, trace)
    assert a.n_states == b.n_states
