"""LTL2BA syntax: parser, printers, predicate abstraction."""
from __future__ import annotations

import os
import random
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from test_ltl_oracles import holds_on_lasso, random_formula, random_lasso  # noqa: E402

from btm_verify.errors import BtmError  # noqa: E402
from btm_verify.ltl.abstraction import abstract  # noqa: E402
from btm_verify.ltl.formula import Atom, BinOp, Not, UnOp  # noqa: E402
from btm_verify.ltl.syntax import parse_ltl2ba as P, to_lbt, to_ltl2ba, to_spin  # noqa: E402


def test_operators_and_aliases():
    assert P("[] (p0 -> X !p1)") == UnOp("G", BinOp("implies", Atom("p0"), UnOp("X", Not(Atom("p1")))))
    assert P("G (p0 -> X !p1)") == P("[] (p0 -> X !p1)")
    assert P("F p0") == P("<> p0")
    assert P("p0 R p1") == P("p0 V p1") == BinOp("R", Atom("p0"), Atom("p1"))
    assert P("p0 W p1") == BinOp("W", Atom("p0"), Atom("p1"))
    assert P("a U b U c") == BinOp("U", Atom("a"), BinOp("U", Atom("b"), Atom("c")))
    assert P("!a && b || c") == BinOp("or", BinOp("and", Not(Atom("a")), Atom("b")), Atom("c"))
    assert P("a -> b <-> c") == BinOp("iff", BinOp("implies", Atom("a"), Atom("b")), Atom("c"))
    assert P("[] p U q") == BinOp("U", UnOp("G", Atom("p")), Atom("q"))
    assert P("truex") == Atom("truex")
    assert to_ltl2ba(P("[](((p0)->(X(p1)))&&((p2)->(X(p3))))")) == "[] ((p0 -> X p1) && (p2 -> X p3))"


@pytest.mark.parametrize("text,col", [("[] (p0 -> ", 11), ("p0 && && p1", 7), ("P0", 1),
                                      ("p0 # p1", 4), ("(p0", 4)])
def test_errors_have_columns(text, col):
    with pytest.raises(BtmError) as exc:
        P(text)
    assert exc.value.loc.col == col, exc.value.one_line()


def test_print_parse_round_trip_keeps_meaning():
    rng = random.Random(11)
    for _ in range(300):
        f = random_formula(rng, ["p0", "p1", "p2"], rng.randint(1, 4))
        g = P(to_ltl2ba(f))
        for _ in range(5):
            u, v = random_lasso(rng, ["p0", "p1", "p2"])
            assert holds_on_lasso(f, u, v) == holds_on_lasso(g, u, v), to_ltl2ba(f)


def test_spin_refuses_x_and_lbt_prefix():
    with pytest.raises(BtmError):
        to_spin(P("X p0"))
    assert to_lbt(P("[] (p0 -> X !p1)")) == "G i p0 X ! p1"
    assert to_lbt(P("p0 W p1")) == "V p1 | p0 p1"
    # lbt reads what we print
    out = subprocess.run(["lbt"], input=to_lbt(P("(p0 U p1) <-> <> false")) + "\n",
                         capture_output=True, text=True, check=True).stdout
    assert out.split()[0].isdigit()


def test_abstraction_numbers_distinct_payloads_in_order():
    f = BinOp("and", UnOp("G", Atom(("x", "==", 1))),
              UnOp("X", BinOp("or", Atom(("y", "<", 2)), Atom(("x", "==", 1)))))
    g, names = abstract(f)
    assert names == {"p0": ("x", "==", 1), "p1": ("y", "<", 2)}
    assert to_ltl2ba(g) == "[] p0 && X (p1 || p0)"
