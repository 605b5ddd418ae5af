"""The one home of expression semantics (issue 9).

* `operators`: what every operator means on values (C-style `div`/`mod`
  with `EvalError` on a zero divisor, comparisons, logic, set membership),
  with the model's and the IR's spellings in one table.
* `intervals`: one sound interval analysis of those operators.
* `domains`: is a value in a type, how big a type is (never by enumeration).
* `constants`: `Status` and `Verdict` (closed sets, StrEnums).
* `visitor`: `ExprVisitor`, one visitor base whose default raises.

Imports nothing from dsl/, ir/ or interp/: every layer may import it.
"""
from __future__ import annotations

from . import intervals
from .constants import ACTIVE, INVERTED, NODE_STATUSES, PENDING, TICK_STATUSES, VERDICTS, Status, Verdict
from .domains import domain_size, in_domain, int_range_size, is_int
from .operators import (
    BINARY, BINARY_IR, BINARY_OPS, BOOL_RESULT, PY_DIV_MOD_SOURCE, PY_HELPERS, TO_IR, UNARY, BinaryOp, EvalError,
    apply_binary, apply_unary, c_div, c_mod, is_member,
)
from .visitor import ExprVisitor

__all__ = [
    "intervals", "ACTIVE", "INVERTED", "PENDING", "TICK_STATUSES", "NODE_STATUSES", "VERDICTS", "Status", "Verdict",
    "domain_size", "in_domain", "int_range_size", "is_int", "BINARY", "BINARY_IR", "BINARY_OPS",
    "BOOL_RESULT", "PY_DIV_MOD_SOURCE", "PY_HELPERS", "TO_IR", "UNARY", "BinaryOp", "EvalError", "apply_binary",
    "apply_unary", "c_div", "c_mod", "is_member", "ExprVisitor",
]
