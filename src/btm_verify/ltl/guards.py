"""Propositional guards in disjunctive normal form over atom names (p0, p1, ...).

A `Cube` is a conjunction of literals, a frozenset of (atom, polarity) pairs;
the empty cube is true. A `Guard` is a disjunction of cubes, a tuple; the
empty guard is false. Never claims, Büchi automata and monitors all use these.
"""
from __future__ import annotations

from typing import Mapping

Literal = tuple[str, bool]
Cube = frozenset  # frozenset[Literal]
Guard = tuple  # tuple[Cube, ...]

TRUE_GUARD: Guard = (frozenset(),)
FALSE_GUARD: Guard = ()


def cube_holds(cube: Cube, valuation: Mapping[str, bool]) -> bool:
    return all(bool(valuation[a]) == pol for a, pol in cube)


def guard_holds(guard: Guard, valuation: Mapping[str, bool]) -> bool:
    return any(cube_holds(c, valuation) for c in guard)
