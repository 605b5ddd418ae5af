"""Set membership as compact formulas, computed on boxes (never per member).

A constant set of k-tuples arrives as boxes: each box is one column per
component, an integer column an inclusive interval ``(lo, hi)``, any other
column a frozenset of values (a plain tuple is a box of one-value columns).
Boxes may overlap.

The formula for ``(e1, ..., ek) in S`` splits S on its first component:
the component's line is cut into pieces (intervals between box ends, or
single values) on which the rest of the set, the *residual*, is constant;
pieces with the same residual are grouped and the formula is
``OR over groups (e1 in group) & (e2, ..., ek) in residual``. Residuals are
hash-consed into a canonical interval decision diagram (`_Diagram`): two
residuals get one node exactly when they are the same set, so the grouping
is that of the plain per-member algorithm while the work is proportional to
the boxes, not to the members. ``e in values`` itself becomes range tests for
runs of at least 3 integers, equalities or a `Member` for the rest, or the
complement within e's domain when that is smaller.

`Domain` describes what an element can take (from the IR's interval
inference); members outside it are dropped first.
"""
from __future__ import annotations

from dataclasses import dataclass
from operator import itemgetter
from ..ts import FALSE, TRUE, Const, Member, Op, and_, eq, not_, or_, size

LEAF = 0  # the diagram node of the set holding the empty tuple
_DENSE_DOMAIN = 100_000  # an integer domain wider than this is not used to simplify


@dataclass(frozen=True)
class Domain:
    """The values an element can take: integers lo..hi (`sparse`: exactly
    those), or the explicit `values` (booleans, enum members)."""

    lo: int | None = None
    hi: int | None = None
    sparse: tuple | None = None
    values: tuple | None = None

    @property
    def is_int(self) -> bool:
        return self.lo is not None

    def size(self) -> int:
        if self.values is not None:
            return len(self.values)
        return len(self.sparse) if self.sparse is not None else self.hi - self.lo + 1


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def point_box(t: tuple) -> tuple:
    """A tuple as a box of one-value columns."""
    return tuple((v, v) if _is_int(v) else frozenset((v,)) for v in t)


def clip_box(box: tuple, doms: list) -> list:
    """The part of `box` inside the element domains, as boxes whose integer
    columns are intervals (an explicit column of integers becomes one box per
    run; a column clipped to a sparse domain one per value). [] when empty."""
    fast = []
    for col, d in zip(box, doms):  # the common case: interval columns, dense or no domains
        if not isinstance(col, tuple) or (d is not None and (d.lo is None or d.sparse is not None)):
            break
        if d is not None:
            lo, hi = (col[0] if col[0] > d.lo else d.lo), (col[1] if col[1] < d.hi else d.hi)
            if lo > hi:
                return []
            col = (lo, hi)
        fast.append(col)
    else:
        return [tuple(fast)]
    options = []
    for col, d in zip(box, doms):
        if isinstance(col, tuple):
            ivs = [col]
        elif col and all(_is_int(v) for v in col):
            ivs = _normalise(list(col))[0]
        else:
            vs = col if d is None else frozenset(v for v in col if d.values is not None and v in d.values)
            if not vs:
                return []
            options.append([vs])
            continue
        if d is not None:
            ivs = _clip_intervals(ivs, d)
        if not ivs:
            return []
        options.append(ivs)
    out = [()]
    for opts in options:  # one option per column except for split integer columns
        out = [b + (o,) for b in out for o in opts]
    return out


def clip_boxes(boxes: list, doms: list) -> list:
    """`clip_box` of every box, concatenated; the boxes as they are when each
    distinct column is an interval inside its (dense integer) domain."""
    if all(_inside((b[i] for b in boxes), d) for i, d in enumerate(doms)):
        return list(boxes)
    return [c for b in boxes for c in clip_box(b, doms)]


def _inside(cols, d: Domain | None) -> bool:
    """Every distinct column of `cols` is an interval (lo, hi) within d.lo..d.hi
    (d dense integer, or None: any interval)."""
    if d is not None and (d.lo is None or d.sparse is not None):
        return False
    for col in set(cols):
        if col.__class__ is not tuple or (d is not None and (col[0] < d.lo or col[1] > d.hi)):
            return False
    return True


def _clip_intervals(ivs: list, d: Domain) -> list:
    if not d.is_int:
        return [(v, v) for v in d.values if _is_int(v) and any(lo <= v <= hi for lo, hi in ivs)]
    out = []
    for lo, hi in ivs:
        lo, hi = max(lo, d.lo), min(hi, d.hi)
        if lo > hi:
            continue
        if d.sparse is not None:
            out.extend((v, v) for v in d.sparse if lo <= v <= hi)
        else:
            out.append((lo, hi))
    return out


class _Diagram:
    """Canonical nodes: node id -> ((piece, child id), ...) with pieces sorted;
    an integer piece is a maximal interval (lo, hi) with one child, any other
    piece one value. Built from plain tuples (`points`) and boxes."""

    def __init__(self):
        self.nodes: list = [()]  # LEAF
        self.ids: dict = {(): LEAF}
        self.memo: dict = {}
        self.unions: dict = {}  # frozenset of intervals -> node (`_union_node`)

    def intern(self, arms: list) -> int:
        node = tuple(arms)
        nid = self.ids.get(node)
        if nid is None:
            nid = self.ids[node] = len(self.nodes)
            self.nodes.append(node)
        return nid

    def build(self, points: list, boxes: list) -> int | None:
        """The node of the union of `points` and `boxes` (one arity); None: empty."""
        if not points and not boxes:
            return None
        if not (points[0] if points else boxes[0]):
            return LEAF
        if not boxes:  # plain tuples: each lies in exactly one group, no memo needed
            return self.intern(self._point_arms(points))
        boxes = boxes + [point_box(t) for t in points]
        key = frozenset(boxes)
        hit = self.memo.get(key)
        if hit is None:
            hit = self.memo[key] = self.intern(self._box_arms(boxes))
        return hit

    def _point_arms(self, points: list) -> list:
        groups: dict = {}
        for t in points:
            groups.setdefault(t[0], []).append(t[1:])
        keys = list(groups)
        if not _is_int(keys[0]):
            return [(v, self.build(groups[v], [])) for v in sorted(keys, key=sortkey)]
        arms: list = []
        for v in sorted(keys):
            child = self.build(groups[v], [])
            if arms and arms[-1][1] == child and arms[-1][0][1] + 1 == v:
                arms[-1] = ((arms[-1][0][0], v), child)
            else:
                arms.append(((v, v), child))
        return arms

    def _box_arms(self, boxes: list) -> list:
        ints, others = [], []
        for b in boxes:
            (ints if b[0].__class__ is tuple else others).append(b)
        arms = self._int_arms(ints) if ints else []
        by_value: dict = {}
        for b in others:
            for v in b[0]:
                by_value.setdefault(v, []).append(b[1:])
        for v in sorted(by_value, key=sortkey):
            arms.append((v, self.build([], by_value[v])))
        return arms

    def _int_arms(self, boxes: list) -> list:
        """Arms of boxes whose first column is an interval: one per maximal run
        of integers with one residual."""
        firsts = [b[0] for b in boxes]
        if len(boxes[0]) == 2:
            seconds = [b[1] for b in boxes]
            if all(c.__class__ is tuple for c in seconds):  # residuals: plain intervals
                return self._runs(firsts, seconds, self._union_node)
        if len(boxes) == 1:
            b = boxes[0]
            return [(b[0], self.build([], [b[1:]]))]
        return self._runs(firsts, [b[1:] for b in boxes], lambda tails: self.build([], tails))

    @staticmethod
    def _runs(firsts: list, tails: list, child_of) -> list:
        """Cut the first columns (`firsts`, intervals) at every end; the tails
        of the boxes covering a piece give `child_of([tail, ...])`; adjacent
        pieces with one child merge."""
        cuts = sorted({lo for lo, _ in firsts} | {hi + 1 for _, hi in firsts})
        index = {c: i for i, c in enumerate(cuts)}
        cover: list = [[] for _ in cuts]
        for (lo, hi), tail in zip(firsts, tails):
            a, z = index[lo], index[hi + 1]
            if z == a + 1:
                cover[a].append(tail)
            else:
                for i in range(a, z):
                    cover[i].append(tail)
        arms: list = []
        for i in range(len(cuts) - 1):
            if not cover[i]:
                continue
            lo, hi = cuts[i], cuts[i + 1] - 1
            child = child_of(cover[i])
            if arms and arms[-1][1] == child and arms[-1][0][1] + 1 == lo:
                arms[-1] = ((arms[-1][0][0], hi), child)
            else:
                arms.append(((lo, hi), child))
        return arms

    def _union_node(self, intervals: list) -> int:
        """The node of a set of integers given as intervals (lo, hi): its
        maximal runs, each with the LEAF (what `build` gives for 1-tuples)."""
        key = frozenset(intervals)
        hit = self.unions.get(key)
        if hit is None:
            merged: list = []
            for lo, hi in sorted(key):
                if merged and lo <= merged[-1][1] + 1:
                    merged[-1] = (merged[-1][0], max(merged[-1][1], hi))
                else:
                    merged.append((lo, hi))
            hit = self.unions[key] = self.intern([(iv, LEAF) for iv in merged])
        return hit


def _allowed(d: Domain | None):
    """A container for `in` tests of a domain (None: anything)."""
    if d is None:
        return None
    if d.values is not None:
        return frozenset(d.values)
    return frozenset(d.sparse) if d.sparse is not None else range(d.lo, d.hi + 1)


def set_formula(elems: list, points: list, boxes: list, doms: list, orders: list) -> object:
    """``tuple(elems) in (points ∪ union(boxes))`` as an IR formula, split on
    the coordinates in one of the `orders` (lists of positions; every order
    gives an equivalent formula, they differ in size only): with fewer than
    `TRY_ALL_BELOW` boxes and points the smallest formula over all orders,
    else the order `pick_order` estimates best (one diagram instead of one per
    order). `doms[i]`: elems[i]'s Domain or None. `points` are plain value tuples."""
    for i, a in enumerate(map(_allowed, doms)):
        if a is not None:
            points = [t for t in points if t[i] in a]
    clipped = clip_boxes(boxes, doms)
    if not points and not clipped:
        return FALSE
    if len(orders) > 1 and len(points) + len(clipped) >= TRY_ALL_BELOW:
        orders = [pick_order(points, clipped, orders)]
    best = None
    for order in orders:
        es = [elems[i] for i in order]
        ds = [doms[i] for i in order]
        if order != sorted(order):
            get = itemgetter(*order)
            pts = [get(t) for t in points]
            bxs = [get(b) for b in clipped]
        else:
            pts, bxs = points, clipped
        dia = _Diagram()
        root = dia.build(pts, bxs)
        f = _formula(dia, root, 0, es, ds, {}, {})
        if best is None or size(f) < size(best):
            best = f
    return best


TRY_ALL_BELOW = 2000  # boxes + points from which only the estimated best order is built


def pick_order(points: list, boxes: list, orders: list) -> list:
    """The order whose first two coordinates (the first one for pairs) take
    the fewest distinct column combinations over the boxes and points (the
    first such order on ties). The diagram branches on those coordinates
    first, so fewer combinations mean fewer paths, each repeating the formula
    of the coordinates after them. An estimate: on the committed drone models
    (4-tuple sets of 2-55 k boxes) it names the order with the smallest
    formula every time; a wrong guess costs formula size, never meaning."""
    counts: dict = {}  # (a, b) and (b, a) take as many combinations: counted once

    def spread(order: list) -> int:
        lead = order[:min(2, len(order) - 1)]
        key = frozenset(lead)
        if key not in counts:
            get = itemgetter(*lead) if len(lead) > 1 else itemgetter(lead[0])
            counts[key] = len({get(b) for b in boxes} | {get(point_box(t)) for t in points})
        return counts[key]
    return min(orders, key=spread)


def _formula(dia: _Diagram, nid: int, level: int, es: list, ds: list, memo: dict, tests: dict):
    """``(es[level], ...) in node nid``: OR over the node's children of
    ``es[level] in (pieces leading to it) & (the child's formula)``, children in
    the order of their smallest piece. `memo`: (nid, level) -> formula;
    `tests`: (level, pieces) -> `member` (many nodes repeat one set of pieces)."""
    key = (nid, level)
    hit = memo.get(key)
    if hit is not None:
        return hit
    groups: dict = {}
    for piece, child in dia.nodes[nid]:
        groups.setdefault(child, []).append(piece)
    if level == len(es) - 1:
        out = member(es[level], [p for ps in groups.values() for p in ps], ds[level])
    else:
        parts = []
        for child, pieces in sorted(groups.items(), key=lambda kv: min(sortkey(_piece_min(p)) for p in kv[1])):
            sub = _formula(dia, child, level + 1, es, ds, memo, tests)
            parts.append(and_(_member_at(level, pieces, es, ds, tests), sub))
        out = or_(*parts)
    memo[key] = out
    return out


def _member_at(level: int, pieces: list, es: list, ds: list, tests: dict):
    """`member(es[level], pieces, ds[level])`, once per distinct pieces."""
    key = (level, tuple(pieces))
    hit = tests.get(key)
    if hit is None:
        hit = tests[key] = member(es[level], pieces, ds[level])
    return hit


def _piece_min(p):
    return p[0] if isinstance(p, tuple) else p


# --------------------------------------------------------------------------- e in values


def member(e, pieces: list, dom: Domain | None):
    """`e in pieces` (integer intervals (lo, hi) and single values), compactly:
    ranges for integer runs, and the complement within `dom` when smaller."""
    ivs, vals = _normalise(pieces)
    n = sum(hi - lo + 1 for lo, hi in ivs) + len(vals)
    if dom is not None:
        if dom.size() == n:
            return TRUE
    if n == 0:
        return FALSE
    if isinstance(e, Const):
        v = e.value
        return Const(v in vals or (_is_int(v) and any(lo <= v <= hi for lo, hi in ivs)))
    if dom is not None and dom.values is not None and all(isinstance(v, bool) for v in dom.values):
        return e if True in vals else not_(e)
    pos = _member_plain(e, ivs, sorted(vals, key=sortkey), dom)
    if dom is not None and dom.size() - n <= n:
        civs, cvals = _complement(ivs, vals, dom)
        neg = not_(_member_plain(e, _normalise(civs)[0], cvals, dom))
        if size(neg) < size(pos):
            return neg
    return pos


def _normalise(pieces):
    """(merged sorted integer intervals, set of other values); pieces are already
    clipped to the domain, so every value counts."""
    ivs = sorted(p for p in pieces if isinstance(p, tuple))
    vals = {p for p in pieces if not isinstance(p, tuple)}
    ints = [v for v in vals if _is_int(v)]
    if ints:
        vals -= set(ints)
        ivs = sorted(ivs + [(v, v) for v in ints])
    merged: list = []
    for lo, hi in ivs:
        if merged and lo <= merged[-1][1] + 1:
            merged[-1] = (merged[-1][0], max(merged[-1][1], hi))
        else:
            merged.append((lo, hi))
    return merged, vals


def _complement(ivs, vals, dom: Domain):
    """(intervals, values) of dom minus the set (integers: interval arithmetic)."""
    if dom.values is not None:
        return [], [v for v in dom.values if v not in vals and not (_is_int(v) and any(lo <= v <= hi for lo, hi in ivs))]
    if dom.sparse is not None:
        rest = [v for v in dom.sparse if not any(lo <= v <= hi for lo, hi in ivs)]
        return [(v, v) for v in rest], []
    out, lo = [], dom.lo
    for a, b in ivs:
        if lo <= a - 1:
            out.append((lo, a - 1))
        lo = b + 1
    if lo <= dom.hi:
        out.append((lo, dom.hi))
    return out, []


def _member_plain(e, ivs: list, vals: list, dom: Domain | None):
    """e in (ivs ∪ vals) without complements: ranges for runs >= 3, equalities, `Member`."""
    total = sum(hi - lo + 1 for lo, hi in ivs) + len(vals)
    if total == 1:
        return eq(e, Const(ivs[0][0] if ivs else vals[0]))
    if vals:  # not integers (a column holds one kind of value)
        return Member(e, tuple(vals))
    lo_d = dom.lo if dom is not None and dom.is_int else None
    hi_d = dom.hi if dom is not None and dom.is_int else None
    if dom is not None and dom.sparse is not None:
        lo_d, hi_d = min(dom.sparse), max(dom.sparse)
    parts, singles = [], []
    for lo, hi in ivs:
        if hi - lo + 1 >= 3:
            conds = []
            if lo_d is None or lo > lo_d:
                conds.append(Op("ge", (e, Const(lo))))
            if hi_d is None or hi < hi_d:
                conds.append(Op("le", (e, Const(hi))))
            parts.append(and_(*conds))
        else:
            singles.extend(range(lo, hi + 1))
    if singles:
        parts.append(eq(e, Const(singles[0])) if len(singles) == 1 else Member(e, tuple(singles)))
    return or_(*parts)


def sortkey(v):
    return (0, v, "") if isinstance(v, (int, bool)) else (1, 0, str(v))

