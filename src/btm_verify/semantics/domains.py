"""Domain checks: is a value one of a type's values, and how many values a type has.

Works on the checked model's types (dsl/model/types.py: IntType, BoolType,
EnumType, TupleType) and on the IR's (ir/ts.py: IntT, BoolT, EnumT) by their
shape, without importing either: an integer type has `lo` and `hi` (and
optionally `sparse`, its exact sorted value set), an enumeration has
`members`, a tuple type has `elems`, anything else is the booleans.
Nothing here enumerates an integer range: sizes are computed, never counted.
"""
from __future__ import annotations


def is_int(v) -> bool:
    """v is an integer value (bools are not: True is not 1 in the model)."""
    return isinstance(v, int) and not isinstance(v, bool)


def is_int_type(t) -> bool:
    return hasattr(t, "lo") and hasattr(t, "hi")


def is_enum_type(t) -> bool:
    return hasattr(t, "members")


def is_tuple_type(t) -> bool:
    return hasattr(t, "elems")


def in_domain(t, v) -> bool:
    """v is a value of type t."""
    if is_tuple_type(t):
        return isinstance(v, tuple) and len(v) == len(t.elems) and all(map(in_domain, t.elems, v))
    if is_int_type(t):
        if not (is_int(v) and t.lo <= v <= t.hi):
            return False
        sparse = getattr(t, "sparse", None)
        return sparse is None or v in sparse
    if is_enum_type(t):
        return isinstance(v, str) and v in t.members
    return isinstance(v, bool)


def domain_size(t) -> int:
    """How many values type t has (computed, not enumerated)."""
    if is_tuple_type(t):
        n = 1
        for x in t.elems:
            n *= domain_size(x)
        return n
    if is_int_type(t):
        sparse = getattr(t, "sparse", None)
        return len(sparse) if sparse is not None else t.hi - t.lo + 1
    if is_enum_type(t):
        return len(t.members)
    return 2


def int_range_size(lo: int, hi: int) -> int:
    """The number of integers in lo..hi (0 when empty)."""
    return max(0, hi - lo + 1)
