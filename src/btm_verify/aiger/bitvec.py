"""Signed (two's complement) bit-vectors over an :class:`Aig`, sized from value intervals.

A `BV` is a tuple of literals, least significant bit first, plus the interval
``lo..hi`` its value is known to lie in. Every operation computes the exact
interval of its result (the same rules as ir.ts.infer) and keeps just enough
bits for it, so widths never grow beyond what the IR's ranges need. `div` and
`mod` have C semantics (truncate toward zero; the remainder takes the
dividend's sign), as in the IR.
"""
from __future__ import annotations

from dataclasses import dataclass

from .builder import FALSE, TRUE, Aig


def width_for(lo: int, hi: int) -> int:
    """Bits of the smallest two's complement vector holding every value in lo..hi."""
    w = 1
    while not (-(1 << (w - 1)) <= lo and hi <= (1 << (w - 1)) - 1):
        w += 1
    return w


@dataclass(frozen=True)
class BV:
    bits: tuple
    lo: int
    hi: int

    def __len__(self):
        return len(self.bits)


def const(v: int) -> BV:
    w = width_for(v, v)
    return BV(tuple(TRUE if (v >> i) & 1 else FALSE for i in range(w)), v, v)


def sext(a: BV, w: int) -> tuple:
    bits = a.bits
    if len(bits) >= w:
        return bits[:w]
    return bits + (bits[-1],) * (w - len(bits))


def fit(bits, lo: int, hi: int) -> BV:
    """The vector of a value known to be in lo..hi (keeps the low bits: exact in two's complement)."""
    w = width_for(lo, hi)
    bits = tuple(bits)
    if len(bits) < w:
        bits = bits + (bits[-1],) * (w - len(bits))
    return BV(bits[:w], lo, hi)


def add(g: Aig, a: BV, b: BV, carry: int = FALSE, lo=None, hi=None) -> BV:
    w = max(len(a), len(b)) + 1
    xa, xb = sext(a, w), sext(b, w)
    out, c = [], carry
    for x, y in zip(xa, xb):
        t = g.xor(x, y)
        out.append(g.xor(t, c))
        c = g.or_(g.and_(x, y), g.and_(t, c))
    lo = a.lo + b.lo if lo is None else lo
    hi = a.hi + b.hi if hi is None else hi
    return fit(out, lo, hi)


def negate(g: Aig, a: BV) -> BV:
    w = len(a) + 1
    inv = BV(tuple(x ^ 1 for x in sext(a, w)), -a.hi - 1, -a.lo - 1)
    return add(g, inv, const(0), TRUE, -a.hi, -a.lo)


def sub(g: Aig, a: BV, b: BV) -> BV:
    w = max(len(a), len(b)) + 1
    nb = BV(tuple(x ^ 1 for x in sext(b, w)), -b.hi - 1, -b.lo - 1)
    return add(g, a, nb, TRUE, a.lo - b.hi, a.hi - b.lo)


def mul(g: Aig, a: BV, b: BV) -> BV:
    ps = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi]
    lo, hi = min(ps), max(ps)
    w = width_for(lo, hi)
    xa, xb = sext(a, w), sext(b, w)
    acc = [FALSE] * w
    for i, bit in enumerate(xb):  # shift-and-add modulo 2^w (exact: the result fits in w bits)
        if bit == FALSE:
            continue
        c = FALSE
        for j in range(i, w):
            x, y = acc[j], g.and_(xa[j - i], bit)
            t = g.xor(x, y)
            acc[j] = g.xor(t, c)
            c = g.or_(g.and_(x, y), g.and_(t, c))
    return fit(acc, lo, hi)


def eq(g: Aig, a: BV, b: BV) -> int:
    if a.hi < b.lo or b.hi < a.lo:
        return FALSE
    w = max(len(a), len(b))
    return g.all_(g.xor(x, y) ^ 1 for x, y in zip(sext(a, w), sext(b, w)))


def lt(g: Aig, a: BV, b: BV) -> int:
    """a < b (signed)."""
    if a.hi < b.lo:
        return TRUE
    if a.lo >= b.hi:
        return FALSE
    d = sub(g, a, b)
    return d.bits[-1]


def is_neg(a: BV) -> int:
    if a.lo >= 0:
        return FALSE
    if a.hi < 0:
        return TRUE
    return a.bits[-1]


def mux(g: Aig, c: int, a: BV, b: BV) -> BV:
    if c == TRUE:
        return a
    if c == FALSE:
        return b
    lo, hi = min(a.lo, b.lo), max(a.hi, b.hi)
    w = width_for(lo, hi)
    return BV(tuple(g.mux(c, x, y) for x, y in zip(sext(a, w), sext(b, w))), lo, hi)


def absolute(g: Aig, a: BV) -> BV:
    if a.lo >= 0:
        return a
    n = negate(g, a)
    lo = 0 if a.lo <= 0 <= a.hi else min(abs(a.lo), abs(a.hi))
    m = mux(g, is_neg(a), n, a)
    return fit(m.bits, lo, max(abs(a.lo), abs(a.hi)))


def _udivmod(g: Aig, n: BV, d: BV) -> tuple[list, list]:
    """Restoring division of non-negative vectors: (quotient bits, remainder bits)."""
    w = max(len(n), len(d)) + 1
    nb, db = sext(n, w), sext(d, w)
    rem = [FALSE] * w
    q = [FALSE] * w
    for i in reversed(range(w)):
        rem = [nb[i]] + rem[:-1]
        r = BV(tuple(rem) + (FALSE,), 0, (1 << w) - 1)
        dd = BV(tuple(db) + (FALSE,), 0, (1 << w) - 1)
        diff = sub(g, r, dd)
        ge = lt(g, r, dd) ^ 1
        q[i] = ge
        rem = [g.mux(ge, x, y) for x, y in zip(sext(diff, w), rem)]
    return q, rem


def divmod_c(g: Aig, a: BV, b: BV, op: str) -> BV:
    """C division or remainder of a by b (b = 0 gives an unspecified value)."""
    na, nb = is_neg(a), is_neg(b)
    ua, ub = absolute(g, a), absolute(g, b)
    q, r = _udivmod(g, ua, ub)
    m = max(abs(a.lo), abs(a.hi))
    if op == "div":
        qv = BV(tuple(q) + (FALSE,), 0, m)
        lo = -m if a.lo < 0 or b.lo < 0 else 0
        res = mux(g, g.xor(na, nb), negate(g, qv), qv)
        return fit(res.bits, lo, m)
    mb = max(abs(b.lo), abs(b.hi)) - 1
    rv = BV(tuple(r) + (FALSE,), 0, max(mb, 0))
    res = mux(g, na, negate(g, rv), rv)
    return fit(res.bits, -mb if a.lo < 0 else 0, mb if a.hi > 0 else 0)


def member_of(g: Aig, a: BV, values) -> int:
    """a ∈ values (integers), as an OR of equalities."""
    return g.any_(eq(g, a, const(v)) for v in values if a.lo <= v <= a.hi)


def in_range(g: Aig, a: BV, lo: int, hi: int) -> int:
    """lo <= a <= hi."""
    ok = TRUE
    if a.lo < lo:
        ok = g.and_(ok, lt(g, a, const(lo)) ^ 1)
    if a.hi > hi:
        ok = g.and_(ok, lt(g, const(hi), a) ^ 1)
    return ok


def to_int(bits_values: list[bool]) -> int:
    v = sum(1 << i for i, b in enumerate(bits_values) if b)
    if bits_values and bits_values[-1]:
        v -= 1 << len(bits_values)
    return v
