"""The operators of the expression language, defined once.

Values are Python ints, bools and strs (enum members). Every component that
evaluates, folds or prints an operator takes its meaning from here: the
checker (constant folding), the interpreter, the lowering, the monitors'
feasible-letter search and the runtime code generators.

Integer division truncates toward zero and `mod` takes the dividend's sign
(C99, NuSMV 2.5.4): ``-7 div 2 = -3``, ``-7 mod 2 = -1``, ``7 mod -2 = 1``.
Dividing by zero raises `EvalError` (the checker rejects a divisor whose
range contains 0, so a checked model never does).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from ..errors import BtmError


class EvalError(BtmError):
    """A run-time fault of the model: division by zero, a value out of its
    variable's domain, a table key without a row."""


def c_div(a: int, b: int) -> int:
    """a / b truncated toward zero (C99); raises EvalError when b is 0."""
    if b == 0:
        raise EvalError("division by zero")
    q = abs(a) // abs(b)
    return q if (a < 0) == (b < 0) else -q


def c_mod(a: int, b: int) -> int:
    """The remainder of `c_div`: a - b * (a div b), with the dividend's sign."""
    return a - b * c_div(a, b)


PY_HELPERS = {
    "_div": "def _div(a, b):\n    q = abs(a) // abs(b)\n    return q if (a < 0) == (b < 0) else -q\n",
    "_mod": "def _mod(a, b):\n    return a - b * _div(a, b)\n",
}
"""`c_div` / `c_mod` as stand-alone Python source for generated code (which
must not import btm_verify); a zero divisor raises ZeroDivisionError there.
`_mod` needs `_div`."""

PY_DIV_MOD_SOURCE = PY_HELPERS["_div"] + "\n\n" + PY_HELPERS["_mod"]


@dataclass(frozen=True)
class BinaryOp:
    """One binary operator.

    `symbol` is the model's spelling, `ir` the transition-system IR's name
    (None: lowered to other operators, as min/max become ite), `kind` one of
    'arith' (int, int → int), 'compare' (int, int → bool; '==' and '!=' take
    any two values of one type), 'logic' (bool, bool → bool)."""

    symbol: str
    ir: str | None
    kind: str
    fn: Callable


def _implies(a, b):
    return (not a) or bool(b)


BINARY_OPS: tuple[BinaryOp, ...] = (
    BinaryOp("+", "add", "arith", lambda a, b: a + b),
    BinaryOp("-", "sub", "arith", lambda a, b: a - b),
    BinaryOp("*", "mul", "arith", lambda a, b: a * b),
    BinaryOp("div", "div", "arith", c_div),
    BinaryOp("mod", "mod", "arith", c_mod),
    BinaryOp("min", None, "arith", min),
    BinaryOp("max", None, "arith", max),
    BinaryOp("==", "eq", "compare", lambda a, b: a == b),
    BinaryOp("!=", "ne", "compare", lambda a, b: a != b),
    BinaryOp("<", "lt", "compare", lambda a, b: a < b),
    BinaryOp("<=", "le", "compare", lambda a, b: a <= b),
    BinaryOp(">", "gt", "compare", lambda a, b: a > b),
    BinaryOp(">=", "ge", "compare", lambda a, b: a >= b),
    BinaryOp("and", "and", "logic", lambda a, b: bool(a) and bool(b)),
    BinaryOp("or", "or", "logic", lambda a, b: bool(a) or bool(b)),
    BinaryOp("implies", "implies", "logic", _implies),
    BinaryOp("iff", "iff", "logic", lambda a, b: bool(a) == bool(b)),
)

BINARY: dict[str, BinaryOp] = {o.symbol: o for o in BINARY_OPS}
"""Model spelling → operator."""

BINARY_IR: dict[str, BinaryOp] = {o.ir: o for o in BINARY_OPS if o.ir is not None}
"""IR name → operator."""

TO_IR: dict[str, str] = {o.symbol: o.ir for o in BINARY_OPS if o.ir is not None}
"""Model spelling → IR name, for the operators the IR has."""

BOOL_RESULT = frozenset(o.symbol for o in BINARY_OPS if o.kind in ("compare", "logic"))
"""Model operators whose value is a boolean."""

UNARY: dict[str, Callable] = {
    "not": lambda a: not a,
    "neg": lambda a: -a,
    "abs": abs,
}
"""Unary operators (model and IR spell them alike)."""


def apply_binary(op: str, a, b):
    """The value of ``a op b`` (model spelling or IR name)."""
    o = BINARY.get(op) or BINARY_IR.get(op)
    if o is None:
        raise KeyError(f"unknown binary operator {op!r}")
    return o.fn(a, b)


def apply_unary(op: str, a):
    """The value of ``op a``."""
    return UNARY[op](a)


def is_member(value, members) -> bool:
    """Set membership: `value` (a tuple for a tuple set) is in `members`.

    `members` is anything with `in` (a frozenset of tuples, or a `BoxSet`)."""
    return value in members
