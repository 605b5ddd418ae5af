"""The interpreter's state: what persists from one tick to the next.

A `State` holds the value of every model variable (blackboard and
environment), the memory of every node that has some (see
`dsl.model.NodeMemory`) and the state of every monitor that a monitor
statement uses. It is hashable and compares by value, so it can key the
explored state graph.

Node memory values (per `NodeMemory`):

* Sequence/Selector with memory: ``int`` — index of the child to start from;
* Parallel with memory: ``tuple[bool, ...]`` — per child, already succeeded;
* Repeat: ``int`` — successes so far (0..n-1);
* Retry: ``int`` — failures so far (0..n-1);
* Timeout: ``int`` — ticks of the run so far (0..n);
* OneShot: ``'pending' | 'success' | 'failure'``.

Monitor states are whatever the monitor object uses (an ``int`` for a
`DfaMonitor`, a ``frozenset`` of Büchi state names for a `SubsetMonitor`).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Iterator


@dataclass(frozen=True)
class State(Mapping):
    """A frozen mapping ``variable name -> value`` plus node memory and monitor states.

    ``state['x']`` reads a variable; ``state.mem('seq1')`` a node's memory;
    ``state.mon('collision')`` a monitor's state.
    """

    vars: tuple[tuple[str, Any], ...]
    memory: tuple[tuple[str, Any], ...] = ()
    monitors: tuple[tuple[str, Any], ...] = ()
    _d: dict = field(default=None, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self):
        object.__setattr__(self, "_d", dict(self.vars))

    # Mapping over the variables
    def __getitem__(self, name: str):
        return self._d[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._d)

    def __len__(self) -> int:
        return len(self._d)

    def __contains__(self, name) -> bool:
        return name in self._d

    # dataclass(frozen, eq) generates __eq__/__hash__ over the three tuples.

    def values_dict(self) -> dict:
        """The variable values as a plain dict (a copy)."""
        return dict(self._d)

    def memory_dict(self) -> dict:
        return dict(self.memory)

    def monitors_dict(self) -> dict:
        return dict(self.monitors)

    def mem(self, node_id: str):
        for k, v in self.memory:
            if k == node_id:
                return v
        raise KeyError(node_id)

    def mon(self, name: str):
        for k, v in self.monitors:
            if k == name:
                return v
        raise KeyError(name)

    def replace(self, vars: dict | None = None, memory: dict | None = None,
                monitors: dict | None = None) -> "State":
        """A copy with some variables / memories / monitor states changed."""
        def upd(pairs, new):
            if not new:
                return pairs
            out = tuple((k, new.get(k, v)) for k, v in pairs)
            unknown = set(new) - {k for k, _ in pairs}
            if unknown:
                raise KeyError(", ".join(sorted(unknown)))
            return out
        return State(upd(self.vars, vars), upd(self.memory, memory), upd(self.monitors, monitors))

    def __repr__(self) -> str:
        parts = [", ".join(f"{k}={v!r}" for k, v in self.vars)]
        if self.memory:
            parts.append("mem: " + ", ".join(f"{k}={_short(v)}" for k, v in self.memory))
        if self.monitors:
            parts.append("mon: " + ", ".join(f"{k}={_short(v)}" for k, v in self.monitors))
        return "State(" + " | ".join(parts) + ")"


def _short(v) -> str:
    if isinstance(v, frozenset):
        return "{" + ",".join(sorted(map(str, v))) + "}"
    return repr(v)
