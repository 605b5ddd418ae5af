"""The value types of the checked model: IntType, BoolType, EnumType, TupleType."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Union

from ...semantics import TICK_STATUSES, VERDICTS


@dataclass(frozen=True)
class IntType:
    """Integers lo..hi; `sparse`, when set, is the exact sorted value set of an
    integer set domain `x: {10, 100}` (lo/hi are then its least and greatest)."""

    lo: int
    hi: int
    sparse: tuple | None = None

    def values(self):
        """lo..hi as a lazy `range` (never materialised here; the checker keeps
        every variable domain within `limits.MAX_DOMAIN` values), or `sparse`."""
        return self.sparse if self.sparse is not None else range(self.lo, self.hi + 1)

    @property
    def size(self) -> int:
        return len(self.sparse) if self.sparse is not None else self.hi - self.lo + 1

    def __str__(self):
        return f"{self.lo}..{self.hi}" if self.sparse is None else "{" + ", ".join(map(str, self.sparse)) + "}"


@dataclass(frozen=True)
class BoolType:
    def values(self) -> list:
        return [False, True]

    def __str__(self):
        return "bool"


@dataclass(frozen=True)
class EnumType:
    """A named enumeration. Member names are globally unique across enums."""

    name: str
    members: tuple[str, ...]

    def values(self) -> list:
        return list(self.members)

    def __str__(self):
        return self.name


@dataclass(frozen=True)
class TupleType:
    """Only for tuples on the left of `in` and for table keys."""

    elems: tuple["Type", ...]


Type = Union[IntType, BoolType, EnumType, TupleType]

STATUS = EnumType("Status", tuple(s.value for s in TICK_STATUSES))  # success, failure, running
VERDICT = EnumType("Verdict", tuple(v.value for v in VERDICTS))  # safe, unsafe, unknown
BOOL = BoolType()
