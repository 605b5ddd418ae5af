"""aiger/bitvec.py against Python integers: every operation, every operand pair of small ranges.

The vectors are built over free inputs, the AIG is simulated for every input
assignment, and the decoded result must equal the IR's semantics (C div/mod
from ir.ts) and lie in the interval the vector claims.
"""
from __future__ import annotations

import itertools
import operator

import pytest

from btm_verify.aiger import bitvec as B
from btm_verify.aiger.builder import Aig, value
from btm_verify.ir.ts import c_div, c_mod

RANGES = [(-3, 2), (0, 5), (-4, -1), (2, 3)]

OPS = {
    "add": (B.add, operator.add),
    "sub": (B.sub, operator.sub),
    "mul": (B.mul, operator.mul),
    "div": (lambda g, a, b: B.divmod_c(g, a, b, "div"), c_div),
    "mod": (lambda g, a, b: B.divmod_c(g, a, b, "mod"), c_mod),
}
PREDS = {"eq": (B.eq, operator.eq), "lt": (B.lt, operator.lt)}


def operand(g: Aig, name: str, lo: int, hi: int) -> B.BV:
    w = B.width_for(lo, hi)
    return B.BV(tuple(g.input(f"{name}{i}") for i in range(w)), lo, hi)


def assign(a: B.BV, v: int) -> dict:
    return {lit >> 1: bool((v >> i) & 1) for i, lit in enumerate(a.bits)}


@pytest.mark.parametrize("op", sorted(OPS) + sorted(PREDS))
@pytest.mark.parametrize("ra,rb", list(itertools.product(RANGES, RANGES)))
def test_operation_matches_python(op, ra, rb):
    g = Aig()
    a, b = operand(g, "a", *ra), operand(g, "b", *rb)
    build, ref = OPS.get(op) or PREDS[op]
    out = build(g, a, b)
    for x in range(ra[0], ra[1] + 1):
        for y in range(rb[0], rb[1] + 1):
            if op in ("div", "mod") and y == 0:
                continue
            (frame,) = g.simulate([{**assign(a, x), **assign(b, y)}])
            if op in PREDS:
                assert value(frame, out) == ref(x, y), (op, x, y)
            else:
                got = B.to_int([value(frame, lit) for lit in out.bits])
                assert got == ref(x, y) and out.lo <= got <= out.hi, (op, x, y, got)


@pytest.mark.parametrize("r", RANGES)
def test_negate_and_member(r):
    g = Aig()
    a = operand(g, "a", *r)
    n = B.negate(g, a)
    m = B.member_of(g, a, [r[0], 1])
    for x in range(r[0], r[1] + 1):
        (frame,) = g.simulate([assign(a, x)])
        assert B.to_int([value(frame, lit) for lit in n.bits]) == -x
        assert value(frame, m) == (x in (r[0], 1))


def test_hash_consing_and_folding():
    g = Aig()
    x, y = g.input("x"), g.input("y")
    assert g.and_(x, y) == g.and_(y, x) and g.n_ands == 1
    assert g.and_(x, x ^ 1) == 0 and g.and_(x, 1) == x and g.or_(x, 0) == x
