"""Small propositional toolkit on cubes and DNF guards (see guards.py).

A *letter* is a valuation of the atoms, represented as the frozenset of the
atoms that are true. Everything here is exact; the sizes we meet (monitor
guards over a handful of atoms) keep the simple algorithms fast.
"""
from __future__ import annotations

from itertools import product
from typing import Iterable, Sequence

from .guards import FALSE_GUARD, TRUE_GUARD, Cube, Guard


def cube_and(c1: Cube, c2: Cube) -> Cube | None:
    """Conjunction of two cubes, None if contradictory."""
    c = c1 | c2
    if len(c) != len({a for a, _ in c}):
        return None
    return c


def consistent(c: Cube) -> bool:
    return len(c) == len({a for a, _ in c})


def cube_letter(c: Cube, letter: frozenset) -> bool:
    """Does the cube hold on the letter (set of true atoms)?"""
    return all((a in letter) == pol for a, pol in c)


def guard_letter(g: Guard, letter: frozenset) -> bool:
    return any(cube_letter(c, letter) for c in g)


def covered(cube: Cube, cubes: Sequence[Cube]) -> bool:
    """Is every valuation satisfying `cube` satisfied by some cube in `cubes`?"""
    live = []
    for d in cubes:
        if d <= cube:
            return True
        if cube_and(cube, d) is not None:
            live.append(d)
    if not live:
        return False
    # Shannon split on an atom a remaining cube constrains and `cube` does not
    fixed = {a for a, _ in cube}
    for d in live:
        for a, _ in d:
            if a not in fixed:
                return (covered(cube | {(a, True)}, live)
                        and covered(cube | {(a, False)}, live))
    return False  # unreachable: a live cube not <= cube constrains a free atom


def guard_implies(g1: Guard, g2: Guard) -> bool:
    return all(covered(c, g2) for c in g1)


def guard_and(g1: Guard, g2: Guard) -> Guard:
    out = []
    for c1 in g1:
        for c2 in g2:
            c = cube_and(c1, c2)
            if c is not None:
                out.append(c)
    return simplify(out)


def guard_or(*gs: Guard) -> Guard:
    return simplify([c for g in gs for c in g])


def guard_not(g: Guard) -> Guard:
    out: Guard = TRUE_GUARD
    for c in g:
        out = guard_and(out, tuple(frozenset([(a, not p)]) for a, p in c))
    return out


def simplify(cubes: Iterable[Cube]) -> Guard:
    """An equivalent DNF: contradictory cubes dropped, absorbed cubes removed,
    pairs `x & c | !x & c` merged to `c`, until nothing changes."""
    cs = {c for c in cubes if consistent(c)}
    changed = True
    while changed:
        changed = False
        for c in list(cs):  # merge complementary pairs
            if c not in cs:
                continue
            for a, p in c:
                other = (c - {(a, p)}) | {(a, not p)}
                if other in cs:
                    cs.discard(c)
                    cs.discard(other)
                    cs.add(c - {(a, p)})
                    changed = True
                    break
        kept = set()
        for c in sorted(cs, key=len):  # absorption
            if not any(k <= c for k in kept):
                kept.add(c)
        if kept != cs:
            cs = kept
            changed = True
    if frozenset() in cs:
        return TRUE_GUARD
    return tuple(sorted(cs, key=lambda c: (len(c), sorted(c))))


def letters(atoms: Sequence[str]) -> list[frozenset]:
    """All 2^n letters over the atoms, in binary counting order."""
    return [frozenset(a for a, bit in zip(atoms, bits) if bit)
            for bits in product((False, True), repeat=len(atoms))]


def letter_cube(letter: frozenset, atoms: Sequence[str]) -> Cube:
    return frozenset((a, a in letter) for a in atoms)


def minimize(on: set, dc: set, atoms: Sequence[str]) -> Guard:
    """A small DNF that is true on every letter of `on`, false on every letter
    outside `on | dc` (letters in `dc` are don't-cares).

    Greedy expansion of minterms (drop a literal while the cube stays inside
    on | dc), then a greedy cover of `on`; exact, not always minimal.
    """
    if not on:
        return FALSE_GUARD
    allowed = set(on) | set(dc)
    order = list(atoms)

    def inside(cube: Cube) -> bool:
        free = [a for a in order if a not in {x for x, _ in cube}]
        base = frozenset(a for a, p in cube if p)
        for bits in product((False, True), repeat=len(free)):
            letter = base | frozenset(a for a, b in zip(free, bits) if b)
            if letter not in allowed:
                return False
        return True

    primes: list[Cube] = []
    for m in sorted(on, key=lambda l: sorted(l)):
        if any(cube_letter(p, m) for p in primes):
            continue
        cube = set(letter_cube(m, order))
        for a in order:
            for lit in [(a, True), (a, False)]:
                if lit in cube:
                    trial = frozenset(cube - {lit})
                    if inside(trial):
                        cube = set(trial)
        primes.append(frozenset(cube))
    # greedy cover
    uncovered = set(on)
    chosen: list[Cube] = []
    while uncovered:
        best = max(primes, key=lambda p: sum(1 for m in uncovered if cube_letter(p, m)))
        chosen.append(best)
        uncovered = {m for m in uncovered if not cube_letter(best, m)}
    return simplify(chosen)


def atom_key(name: str):
    """Sort key: p2 before p10; other names alphabetically after."""
    if name[:1] == "p" and name[1:].isdigit():
        return (0, int(name[1:]), "")
    return (1, 0, name)


def cube_text(c: Cube, order=atom_key) -> str:
    """`!p0 && p1` (LTL2BA's print order: by atom), `1` for the empty cube."""
    if not c:
        return "1"
    return " && ".join(("" if p else "!") + a for a, p in sorted(c, key=lambda l: order(l[0])))


def guard_text(g: Guard) -> str:
    """`(!p0) || (p1)` as in LTL2BA never claims; `(0)` for false."""
    if not g:
        return "(0)"
    return " || ".join(f"({cube_text(c)})" for c in g)
