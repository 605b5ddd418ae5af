"""Interval arithmetic for the operators of `operators` (one sound analysis).

An interval is a pair ``(lo, hi)`` of ints with lo <= hi. Every function
returns an interval that contains every value the operator can take on
operands drawn from its argument intervals (sound), and is exact (tight) for
all operators except `mod` on operands of mixed sign (still sound).

Division: for a divisor interval that excludes 0, C division is monotone in
each operand on each sign of the other, so the extremes are at the corners.
A divisor interval containing 0 is split at 0 (dividing by 0 yields no value:
it raises), and a divisor interval that is just {0} gives the dividend's
interval (no value exists; any interval is sound, this one is harmless).
"""
from __future__ import annotations

from .operators import c_div

Interval = tuple  # (lo, hi)

BOOL = (0, 1)


def add(a: Interval, b: Interval) -> Interval:
    return a[0] + b[0], a[1] + b[1]


def sub(a: Interval, b: Interval) -> Interval:
    return a[0] - b[1], a[1] - b[0]


def mul(a: Interval, b: Interval) -> Interval:
    ps = (a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1])
    return min(ps), max(ps)


def _div_parts(b: Interval) -> list:
    parts = []
    if b[0] < 0:
        parts.append((b[0], min(b[1], -1)))
    if b[1] > 0:
        parts.append((max(b[0], 1), b[1]))
    return parts


def div(a: Interval, b: Interval) -> Interval:
    parts = _div_parts(b)
    if not parts:
        return a
    cs = [c_div(x, y) for p in parts for x in a for y in p]
    return min(cs), max(cs)


def mod(a: Interval, b: Interval) -> Interval:
    """|a mod b| < |b| and <= |a|, with the sign of a."""
    m = max(abs(b[0]), abs(b[1])) - 1
    if m < 0:  # divisor is {0}: no value
        return a
    if a[0] >= 0:
        return 0, min(a[1], m)
    if a[1] <= 0:
        return max(a[0], -m), 0
    return max(a[0], -m), min(a[1], m)


def neg(a: Interval) -> Interval:
    return -a[1], -a[0]


def abs_(a: Interval) -> Interval:
    if a[0] >= 0:
        return a
    if a[1] <= 0:
        return -a[1], -a[0]
    return 0, max(-a[0], a[1])


def min_(a: Interval, b: Interval) -> Interval:
    return min(a[0], b[0]), min(a[1], b[1])


def max_(a: Interval, b: Interval) -> Interval:
    return max(a[0], b[0]), max(a[1], b[1])


def join(a: Interval, b: Interval) -> Interval:
    return min(a[0], b[0]), max(a[1], b[1])


ARITH = {"+": add, "-": sub, "*": mul, "div": div, "mod": mod, "min": min_, "max": max_,
         "add": add, "sub": sub, "mul": mul}
"""Binary arithmetic operator (model spelling or IR name) → interval function."""

UNARY = {"neg": neg, "abs": abs_}


def binary(op: str, a: Interval, b: Interval) -> Interval:
    """The interval of ``a op b``; comparisons and logic give `BOOL`."""
    f = ARITH.get(op)
    return f(a, b) if f is not None else BOOL


def contains_zero(a: Interval) -> bool:
    return a[0] <= 0 <= a[1]
