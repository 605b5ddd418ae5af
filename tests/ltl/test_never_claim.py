"""Never-claim reader (LTL2BA and Spin dialects) and writer."""
from __future__ import annotations

import os
import random
import sys
from pathlib import Path

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from test_ltl_oracles import Explicit, holds_on_lasso, letters_of, product_nonempty, random_lasso  # noqa: E402

from btm_verify.errors import BtmError  # noqa: E402
from btm_verify.ltl.formula import Not  # noqa: E402
from btm_verify.ltl.never_claim import parse_never_claim, to_never_claim  # noqa: E402
from btm_verify.ltl.syntax import parse_ltl2ba  # noqa: E402
from btm_verify.ltl.translate import translate  # noqa: E402

FIX = Path(__file__).parents[1] / "fixtures" / "never"
INDEX = dict(line.split("\t") for line in (FIX / "INDEX.tsv").read_text().splitlines())
CLAIMS = sorted(p.name for p in FIX.glob("*.never"))


def _formula(name):
    if name.startswith("fmas_"):
        return parse_ltl2ba((FIX / name.replace(".ltl2ba.never", ".ltl2ba-input.txt")).read_text())
    return parse_ltl2ba(INDEX[name.split("_")[1].split(".")[0]])


@pytest.mark.parametrize("name", CLAIMS)
def test_every_fixture_means_its_formula(name):
    f = _formula(name)
    b = parse_never_claim((FIX / name).read_text())
    atoms = b.atoms or ("p0",)
    A = Explicit.from_buchi(b)
    rng = random.Random(name)
    for _ in range(60):
        u, v = random_lasso(rng, atoms)
        assert A.accepts_lasso(u, v) == holds_on_lasso(f, u, v), (name, u, v)
    # L(claim) ⊆ L(ours): the claim × our automaton for ¬φ is empty; the other
    # inclusion is test_ltl_translate's (ours × lbt(¬φ) empty, lassos agree)
    ours_neg = Explicit.from_buchi(translate(Not(f), atoms=atoms))
    assert not product_nonempty(A, ours_neg, letters_of(atoms))
    ours = Explicit.from_buchi(translate(f, atoms=atoms))
    for _ in range(30):
        u, v = random_lasso(rng, atoms)
        assert A.accepts_lasso(u, v) == ours.accepts_lasso(u, v)


@pytest.mark.parametrize("name", [n for n in CLAIMS if n.startswith(("ltl2ba_", "fmas_"))])
def test_writer_reproduces_ltl2ba_text(name):
    text = (FIX / name).read_text()
    comment = text.split("/*")[1].split("*/")[0].strip()
    out = to_never_claim(parse_never_claim(text), comment)
    if name == "ltl2ba_13.never":  # LTL2BA prints this cube's literals in its own symbol order
        text = text.replace("(p1 && p0)", "(p0 && p1)")
    assert out == text


def test_false_skip_and_dialect_details():
    empty = parse_never_claim("never {    /* false */\nT0_init:\n\tfalse;\n}\n")
    assert empty.states == ["T0_init"] and empty.edges == [] and not empty.accepting
    spin_true = parse_never_claim((FIX / "spin_10.never").read_text())
    # accept_init: T0_init: ... atomic { (1) -> assert(!(1)) } -> accept_all, universal
    assert ("accept_init", (frozenset(),), "accept_all") in spin_true.edges
    assert ("accept_all", (frozenset(),), "accept_all") in spin_true.edges
    assert "accept_all" in spin_true.accepting
    # goto to the second label of a two-label state
    b = parse_never_claim("never {\naccept_init:\nT0_init:\n\tdo\n\t:: ((p0)) -> goto T0_init\n\tod;\n}\n")
    assert b.edges == [("accept_init", (frozenset({("p0", True)}),), "accept_init")]
    # nested guards become DNF
    g = parse_never_claim("never { S: if :: (!(p0 || !p1) && (1)) -> goto S fi; }").edges[0][1]
    assert g == (frozenset({("p0", False), ("p1", True)}),)
    # states without incoming edges are kept
    c = parse_never_claim("never {\nT0_init:\n if :: (p0) -> goto T0_init fi;\nT0_orphan:\n"
                          " if :: (1) -> goto T0_init fi;\naccept_all:\n skip\n}")
    assert c.states == ["T0_init", "T0_orphan", "accept_all"]
    # X-rooted formula (BehaVerify's generator crashes on these)
    x = parse_never_claim((FIX / "ltl2ba_07.never").read_text())
    assert x.initial == "accept_init" and len(x.states) == 3


@pytest.mark.parametrize("text,line", [
    ("never {\nT0: if\n:: (p0) -> goto T1\nfi;\n}", 3),
    ("never {\nT0: if\n:: (p0 &&) -> goto T0\nfi;\n}", 3),
    ("never {\nT0: if :: (p0) -> goto T0 fi;\nT0: skip\n}", 3),
    ("never {\nT0:\n if :: (p0) -> goto T0\n}", 4),
    ("never {\n}", 1),
    ("hello", 1),
])
def test_malformed_input_reports_line(text, line):
    with pytest.raises(BtmError) as exc:
        parse_never_claim(text)
    assert exc.value.loc.line == line, exc.value.one_line()


def test_round_trip_of_builtin_automata():
    rng = random.Random(4)
    from test_ltl_oracles import random_formula
    for _ in range(100):
        f = random_formula(rng, ["p0", "p1", "p2"], 3)
        b = translate(f, atoms=("p0", "p1", "p2"))
        back = parse_never_claim(to_never_claim(b, "x"), atoms=b.atoms)
        if b.states:
            assert (back.states, back.initial, back.accepting, back.edges) == \
                   (b.states, b.initial, b.accepting, b.edges)
        else:
            assert back.edges == []
