"""The coordinate order of tuple-set formulas (ir/lower/sets.py): small sets
try every order and keep the smallest formula; big ones build only the order
`pick_order` estimates best, and that formula is still exactly the set."""
from __future__ import annotations

import itertools
import random

from btm_verify.ir import ts as T
from btm_verify.ir.lower import sets as S

ORDERS = [[0, 1, 2, 3], [3, 2, 1, 0], [2, 3, 0, 1]]  # what the lowering tries for 4-tuples
DOM = S.Domain(0, 15)


def _holds(f, env: dict, seen: dict) -> bool:
    """Truth of a set formula (and/or/not, comparisons, Member) under env;
    `seen` memoises shared sub-formulas (by identity) for this env."""
    if isinstance(f, T.Const):
        return f.value
    if isinstance(f, T.Ref):
        return env[f.name]
    hit = seen.get(id(f))
    if hit is None:
        hit = seen[id(f)] = _op(f, env, seen)
    return hit


def _op(f, env: dict, seen: dict):
    if isinstance(f, T.Member):
        return _holds(f.arg, env, seen) in f.values
    if f.op in ("and", "or"):  # short-circuit: only the arms the env reaches
        args = (_holds(x, env, seen) for x in f.args)
        return all(args) if f.op == "and" else any(args)
    a = [_holds(x, env, seen) for x in f.args]
    return {"not": lambda: not a[0], "eq": lambda: a[0] == a[1], "ne": lambda: a[0] != a[1],
            "le": lambda: a[0] <= a[1], "lt": lambda: a[0] < a[1], "ge": lambda: a[0] >= a[1],
            "gt": lambda: a[0] > a[1]}[f.op]()


def _random_boxes(rnd: random.Random, n: int) -> list:
    out = set()
    while len(out) < n:
        out.add(tuple((lo, min(15, lo + rnd.randrange(2))) for lo in (rnd.randrange(16) for _ in range(4))))
    return sorted(out)


def _members(boxes) -> set:
    return {t for b in boxes for t in itertools.product(*(range(lo, hi + 1) for lo, hi in b))}


def test_a_big_set_builds_one_order_and_stays_exact():
    rnd = random.Random(7)
    boxes = _random_boxes(rnd, S.TRY_ALL_BELOW)
    elems = [T.Ref(f"v{i}") for i in range(4)]
    f = S.set_formula(elems, [], boxes, [DOM] * 4, ORDERS)
    picked = S.pick_order([], boxes, ORDERS)
    assert f == S.set_formula(elems, [], boxes, [DOM] * 4, [picked])  # seed 7: another order is smaller
    corners = [tuple(c[i % 2] for c in b) for i, b in enumerate(boxes)]  # members
    anywhere = [tuple(rnd.randrange(16) for _ in range(4)) for _ in range(1500)]
    members = _members(boxes)
    inside = [t in members for t in anywhere]
    assert 0.05 < sum(inside) / len(inside) < 0.95
    for t, want in zip(corners + anywhere, [True] * len(corners) + inside):
        assert _holds(f, {f"v{i}": v for i, v in enumerate(t)}, {}) == want, t


def test_a_small_set_keeps_the_smallest_formula_of_all_orders():
    rnd = random.Random(3)
    boxes = _random_boxes(rnd, 200)
    elems = [T.Ref(f"v{i}") for i in range(4)]
    sizes = [T.size(S.set_formula(elems, [], boxes, [DOM] * 4, [o])) for o in ORDERS]
    assert len(set(sizes)) > 1  # the orders really differ here
    assert T.size(S.set_formula(elems, [], boxes, [DOM] * 4, ORDERS)) == min(sizes)


def test_pick_order_branches_first_on_the_coordinates_with_fewest_combinations():
    few_first = [((0, 0), (1, 1), (v, v), (w, w)) for v in range(8) for w in range(8)]
    assert S.pick_order([], few_first, ORDERS) == [0, 1, 2, 3]
    few_last = [((v, v), (w, w), (2, 2), (3, 3)) for v in range(8) for w in range(8)]
    assert S.pick_order([], few_last, ORDERS) == [3, 2, 1, 0]  # ties: the first order listed
    assert S.pick_order([(5, 6, 2, 3)], few_last, [[0, 1, 2, 3], [2, 3, 0, 1]]) == [2, 3, 0, 1]
