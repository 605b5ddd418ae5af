"""How big a model may be: the limits the checker enforces before building anything.

Domains and sets stay symbolic in the checker (intervals and boxes, see
valueset.py), so a big bound costs nothing there. What is limited is what an
engine must encode value by value, and the integers NuSMV can read:

* `INT_MAX`: every integer the model writes or computes as a constant
  (literals, range bounds, constants, repeat counts) lies in
  -INT_MAX..INT_MAX. NuSMV 2.5.4 reads integers as a C `int`: 2147483647
  is accepted, 2147483648 and -2147483648 are parser errors.
* `MAX_DOMAIN`: a variable's domain, a node counter (`repeat N`), the values
  a `:= any` may pick, a set after clipping it to what its left side can
  take, and the rows of a table have at most this many values. NuSMV 2.5.4
  encodes an integer range value by value: 2^20 values take 21 s and 0.9 GB
  to encode on a 2-core machine (2^18: 4.7 s, 0.24 GB), 2^22 crash it (SIGSEGV).
  The interpreter and the generated monitors enumerate such domains too.

A model over a limit is a located error naming the size and the limit.
"""
from __future__ import annotations

from ..errors import BtmError, Location

INT_MAX = 2**31 - 1
MAX_DOMAIN = 2**20


def check_int(value: int, loc: Location | None, what: str) -> int:
    """`value`, or a located error if it is outside -INT_MAX..INT_MAX."""
    if isinstance(value, int) and not isinstance(value, bool) and not -INT_MAX <= value <= INT_MAX:
        digits = len(str(abs(value)))
        shown = str(value) if digits <= 20 else f"a {digits}-digit number"
        raise BtmError(f"{what} is {shown}, outside the integers an engine can encode "
                       f"(-{INT_MAX}..{INT_MAX})", loc,
                       "NuSMV 2.5.4 reads 32-bit integers; scale the quantity down")
    return value


def check_size(size: int, loc: Location | None, what: str) -> int:
    """`size`, or a located error if it exceeds MAX_DOMAIN."""
    if size > MAX_DOMAIN:
        raise BtmError(f"{what} has {size} values, more than the limit of {MAX_DOMAIN} (2^20) "
                       "an engine can encode", loc,
                       "make the range smaller (the engine encodes every value one by one)")
    return size
