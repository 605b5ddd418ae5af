"""Finite sets of k-tuples kept symbolic: explicit points plus disjoint boxes.

`{0..1000000000}` or `{(0..99999, 0..99999)}` cost a few objects, not a
billion tuples. A `ValueSet` is a `collections.abc.Set` of tuples (k = 1:
1-tuples), so `t in s`, `len(s)` and `s == frozenset(...)` work as for a
frozenset; iterating a set enumerates it (callers do that only for sets the
checker has bounded, see limits.py).

Representation: `points` is a frozenset of tuples; `boxes` is a tuple of
boxes, pairwise disjoint and disjoint from `points`, each bigger than
`SMALL` values. A box is a tuple of columns, one per component: a `Span`
(integers lo..hi) or a frozenset of values (booleans, enum members).
Boxes of at most `SMALL` values are stored as points.
"""
from __future__ import annotations

import itertools
from collections.abc import Set
from dataclasses import dataclass
from typing import Iterable, Iterator

from ..errors import InternalError
from ..semantics import is_int

SMALL = 1024
"""Boxes with at most this many values are enumerated into `points`."""

ENUMERATE = 2**20
"""A set whose written boxes hold at most this many values (overlaps counted
twice) is normalised by enumerating it: cheaper than subtracting boxes."""

_HASH_ENUM = 100_000
"""Sets up to this size hash (and compare) like the frozenset of their values."""


@dataclass(frozen=True)
class Span:
    """The integers lo..hi (lo <= hi), never enumerated unless iterated."""

    lo: int
    hi: int

    def __len__(self) -> int:
        return self.hi - self.lo + 1

    def __contains__(self, v) -> bool:
        return is_int(v) and self.lo <= v <= self.hi

    def __iter__(self) -> Iterator[int]:
        return iter(range(self.lo, self.hi + 1))


def box_size(box: tuple) -> int:
    n = 1
    for c in box:
        n *= (c.hi - c.lo + 1) if c.__class__ is Span else len(c)
    return n


def _col_meet(a, b):
    """The intersection of two columns, or None when empty."""
    if isinstance(a, Span) and isinstance(b, Span):
        lo, hi = max(a.lo, b.lo), min(a.hi, b.hi)
        return Span(lo, hi) if lo <= hi else None
    if isinstance(a, Span):
        a, b = b, a
    common = frozenset(v for v in a if v in b)
    return common or None


def _col_minus(a, b) -> list:
    """a minus b as a list of columns (at most two)."""
    if isinstance(a, Span) and isinstance(b, Span):
        out = []
        if a.lo < b.lo:
            out.append(Span(a.lo, min(a.hi, b.lo - 1)))
        if a.hi > b.hi:
            out.append(Span(max(a.lo, b.hi + 1), a.hi))
        return out
    if isinstance(a, Span):  # b is a small explicit column: keep the points of a outside b
        cuts = sorted(v for v in b if v in a)
        out, lo = [], a.lo
        for v in cuts:
            if lo <= v - 1:
                out.append(Span(lo, v - 1))
            lo = v + 1
        if lo <= a.hi:
            out.append(Span(lo, a.hi))
        return out
    rest = frozenset(v for v in a if v not in b)
    return [rest] if rest else []


def box_meet(a: tuple, b: tuple):
    cols = []
    for x, y in zip(a, b):
        c = _col_meet(x, y)
        if c is None:
            return None
        cols.append(c)
    return tuple(cols)


def box_minus(a: tuple, b: tuple) -> list:
    """a minus b as disjoint boxes."""
    if box_meet(a, b) is None:
        return [a]
    out, rest = [], list(a)
    for i, ec in enumerate(b):
        for piece in _col_minus(rest[i], ec):
            out.append(tuple(rest[:i] + [piece] + rest[i + 1:]))
        rest[i] = _col_meet(rest[i], ec)
    return out


def box_contains(box: tuple, t: tuple) -> bool:
    return len(t) == len(box) and all(v in c for v, c in zip(t, box))


def box_values(box: tuple) -> Iterator[tuple]:
    """The tuples of a box, lazily (itertools.product would first copy every
    column, a billion-value span included)."""
    if not box:
        yield ()
        return
    for v in box[0]:
        for rest in box_values(box[1:]):
            yield (v,) + rest


class ValueSet(Set):
    """A finite set of `arity`-tuples (arity None: the empty set `{}`).

    Built lazily: `cover` (boxes as written, overlaps allowed) and
    `cover_points` (explicit tuples) are kept as given, and the set is their
    union. The normal form (`points`, `boxes`) is computed only when needed
    (len, iteration, equality, hashing, membership), so clipping a set of
    50 000 written boxes to a variable's range costs one pass over the boxes."""

    __slots__ = ("arity", "cover", "cover_points", "_norm", "_len", "_hash", "_hull", "_bound")

    def __init__(self, arity, cover: tuple = (), cover_points: frozenset = frozenset()):
        self.arity = arity
        self.cover = tuple(cover)
        self.cover_points = frozenset(cover_points)
        self._norm = None
        self._len = None
        self._hash = None
        self._hull = None
        self._bound = None

    # ----- building

    @classmethod
    def build(cls, arity, boxes: Iterable[tuple] = (), points: Iterable[tuple] = ()) -> "ValueSet":
        """The union of `boxes` and `points` (any overlaps)."""
        return cls(arity, tuple(boxes), frozenset(points))

    @classmethod
    def of(cls, values: Iterable[tuple], arity=None) -> "ValueSet":
        """The set of the given tuples."""
        pts = frozenset(values)
        if arity is None and pts:
            arity = len(next(iter(pts)))
        return cls(arity, (), pts)

    def _normal(self):
        """(points, boxes): boxes pairwise disjoint, each of more than SMALL
        values, and disjoint from the points; smaller boxes are enumerated
        (all of them when the set is at most ENUMERATE values)."""
        if self._norm is None and self.size_bound() <= ENUMERATE:
            pts = set(self.cover_points)
            for b in self.cover:  # bounded columns: itertools.product's copies are small
                pts.update(itertools.product(*b))
            self._norm = (frozenset(pts), ())
        if self._norm is None:
            pts = set(self.cover_points)
            bigs: list = []
            for b in self.cover:
                if box_size(b) <= SMALL:
                    pts.update(box_values(b))
                    continue
                pieces = [b]
                for e in bigs:
                    pieces = [q for p in pieces for q in box_minus(p, e)]
                for p in pieces:
                    if box_size(p) <= SMALL:
                        pts.update(box_values(p))
                    else:
                        bigs.append(p)
            if bigs:
                pts = {t for t in pts if not any(box_contains(b, t) for b in bigs)}
            self._norm = (frozenset(pts), tuple(bigs))
        return self._norm

    @property
    def points(self) -> frozenset:
        return self._normal()[0]

    @property
    def boxes(self) -> tuple:
        return self._normal()[1]

    def hull(self):
        """One box containing every member (per column: the span of the ints,
        or the frozenset of the other values), or None for the empty set."""
        if self._hull is None and (self.cover or self.cover_points):
            cols = []
            for i in range(self.arity):
                col = [b[i] for b in self.cover]
                vals = [t[i] for t in self.cover_points]
                kinds = set(map(type, col))  # one pass in C over 100 000s of boxes
                if kinds <= {Span} and all(is_int(v) for v in vals):
                    cols.append(Span(min([c.lo for c in col] + vals), max([c.hi for c in col] + vals)))
                elif Span not in kinds:
                    cols.append(frozenset(vals).union(*col))
                else:  # the checker rejects such sets before
                    raise InternalError("a set column mixes integers and other values")
            self._hull = tuple(cols)
        return self._hull

    def meet_box(self, box: tuple) -> "ValueSet":
        """The members inside `box` (one column per component)."""
        hull = self.hull()
        if hull is None or _col_within(hull, box):
            return self
        pts = [t for t in self.cover_points if box_contains(box, t)]
        parts = [m for b in self.cover if (m := box_meet(b, box)) is not None]
        return ValueSet(self.arity, tuple(parts), frozenset(pts))

    def union(self, other: "ValueSet") -> "ValueSet":
        return ValueSet(self.arity if self.arity is not None else other.arity,
                        self.cover + other.cover, self.cover_points | other.cover_points)

    def size_bound(self) -> int:
        """At least len(self), computed without normalising (overlaps count twice)."""
        if self._bound is None:
            self._bound = len(self.cover_points) + sum(map(box_size, self.cover))
        return self._bound

    # ----- queries

    def __len__(self) -> int:
        if self._len is None:
            points, boxes = self._normal()
            self._len = len(points) + sum(box_size(b) for b in boxes)
        return self._len

    def __contains__(self, t) -> bool:
        points, boxes = self._normal()
        if t in points:
            return True
        return isinstance(t, tuple) and any(box_contains(b, t) for b in boxes)

    def __iter__(self) -> Iterator[tuple]:
        points, boxes = self._normal()
        yield from points
        for b in boxes:
            yield from box_values(b)

    def as_span(self):
        """(lo, hi) if this is a set of single integers forming one interval, else None."""
        hull = self.hull()
        if self.arity != 1 or hull is None or not isinstance(hull[0], Span):
            return None
        return (hull[0].lo, hull[0].hi) if len(self) == len(hull[0]) else None

    @classmethod
    def _from_iterable(cls, it):
        return frozenset(it)

    def __eq__(self, other) -> bool:
        if not isinstance(other, Set):
            return NotImplemented
        if len(self) != len(other):
            return False
        if isinstance(other, ValueSet) and self.points == other.points and set(self.boxes) == set(other.boxes):
            return True
        if isinstance(other, ValueSet) and len(self) > _HASH_ENUM:
            return all(box_size(b) == len(other.meet_box(b)) for b in self.boxes) and \
                all(t in other for t in self.points)
        return all(t in self for t in other)

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(frozenset(self)) if len(self) <= _HASH_ENUM else \
                hash((self.points, frozenset(self.boxes)))
        return self._hash

    def __repr__(self) -> str:
        return f"ValueSet(arity={self.arity}, cover={list(self.cover)}, cover_points={set(self.cover_points) or '{}'})"


def value_col(v):
    """One value as a column."""
    return Span(v, v) if is_int(v) else frozenset({v})


def _col_within(box: tuple, outer: tuple) -> bool:
    """Every tuple of `box` lies in `outer`."""
    for c, o in zip(box, outer):
        if isinstance(c, Span):
            if not (isinstance(o, Span) and o.lo <= c.lo and c.hi <= o.hi):
                return False
        elif not all(v in o for v in c):
            return False
    return True
