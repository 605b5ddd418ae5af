"""Predicate abstraction: number the distinct atom payloads p0, p1, ...

The DSL checker already makes every maximal subformula without temporal
operators one `Atom(expr)`; here equal payloads (the same condition) become
the same name, in order of first occurrence (left to right).
"""
from __future__ import annotations

from .formula import Atom, Formula, atoms, map_atoms


def abstract(formula: Formula, prefix: str = "p") -> tuple[Formula, dict]:
    """Return (formula over Atom('p0'), Atom('p1'), ..., {'p0': payload0, ...})."""
    names: dict = {}
    for a in atoms(formula):
        if a.payload not in names:
            names[a.payload] = f"{prefix}{len(names)}"
    abstracted = map_atoms(formula, lambda payload: Atom(names[payload]))
    return abstracted, {name: payload for payload, name in names.items()}
