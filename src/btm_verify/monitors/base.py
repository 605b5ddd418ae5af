"""The runtime-monitor interface shared by lowering, interpreter and code generators.

A monitor reads one letter per step: a valuation of its atoms (p0, p1, ...,
each the truth of one DSL condition). Its verdict after a prefix is

- ``unsafe``: the prefix is bad (no infinite continuation satisfies φ),
- ``safe``: the prefix is good (every continuation satisfies φ),
- ``unknown``: neither (or the encoding cannot tell, see SubsetMonitor).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Hashable, Mapping

from ..ltl.buchi import Buchi
from ..ltl.guards import Guard, guard_holds
from ..semantics import Verdict

VERDICTS = tuple(v.value for v in Verdict)  # plain words: monitors are data printed into generated code
SAFE, UNSAFE, UNKNOWN = Verdict.SAFE.value, Verdict.UNSAFE.value, Verdict.UNKNOWN.value


@dataclass(frozen=True)
class DfaMonitor:
    """Exact LTL3 monitor: a complete deterministic automaton, states 0..n-1.

    ``delta`` lists (src, guard, dst); for each src the guards partition the
    valuations. ``verdicts[s]`` is the verdict after any prefix ending in s.
    """

    name: str
    atoms: tuple[str, ...]
    n_states: int
    initial: int
    delta: tuple[tuple[int, Guard, int], ...]
    verdicts: tuple[str, ...]
    encoding: str = "dfa"

    def step(self, state: int, valuation: Mapping[str, bool]) -> int:
        for src, guard, dst in self.delta:
            if src == state and guard_holds(guard, valuation):
                return dst
        raise ValueError(f"monitor {self.name}: incomplete transition from {state}")

    def verdict(self, state: int) -> str:
        return self.verdicts[state]


@dataclass(frozen=True)
class SubsetMonitor:
    """The paper's encoding: the set of Büchi states the automaton may be in.

    Empty set → unsafe; the set holds an accepting state with a true self-loop
    → safe; otherwise unknown.
    """

    name: str
    atoms: tuple[str, ...]
    buchi: Buchi
    encoding: str = "subset"

    @property
    def initial(self) -> frozenset:
        return frozenset([self.buchi.initial]) if self.buchi.initial is not None else frozenset()

    def step(self, state: frozenset, valuation: Mapping[str, bool]) -> frozenset:
        return frozenset(d for s, g, d in self.buchi.edges if s in state and guard_holds(g, valuation))

    def safe_states(self) -> frozenset:
        """Accepting states with a self-loop whose guard is true."""
        return frozenset(
            s for s, g, d in self.buchi.edges
            if s == d and s in self.buchi.accepting and frozenset() in g
        )

    def verdict(self, state: frozenset) -> str:
        if not state:
            return UNSAFE
        if state & self.safe_states():
            return SAFE
        return UNKNOWN


Monitor = DfaMonitor | SubsetMonitor
MonitorState = Hashable
