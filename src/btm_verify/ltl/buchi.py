"""Büchi automata as read from (or written to) Spin never claims.

States are named by their full never-claim label (``T1_S1`` and ``accept_S1``
are different states). An edge fires when its guard holds on the current
letter (a valuation of the atoms). A word is accepted iff some run visits an
accepting state infinitely often. ``accept_all`` (LTL2BA's ``skip`` state) is
an accepting state with a true self-loop. An automaton with no states
accepts nothing (LTL2BA prints ``false;``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .guards import Guard


@dataclass
class Buchi:
    atoms: tuple[str, ...]
    states: list[str] = field(default_factory=list)
    initial: str | None = None
    accepting: frozenset[str] = frozenset()
    edges: list[tuple[str, Guard, str]] = field(default_factory=list)

    def successors(self, state: str):
        return [(g, d) for s, g, d in self.edges if s == state]
