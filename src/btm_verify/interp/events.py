"""What happens during one tick, in order, and the tick's result.

Events are small frozen dataclasses. ``node`` is the id of the action (or
check) that caused the event, or None for the model's `environment`
statements; ``stmt`` is the statement id (`Stmt.id`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Union


@dataclass(frozen=True)
class NodeEnter:
    """The node is ticked. ``depth`` is its depth in the tree (root = 0)."""

    node: str
    depth: int = 0


@dataclass(frozen=True)
class NodeExit:
    """The node returns ``status`` ('success' | 'failure' | 'running')."""

    node: str
    status: str
    depth: int = 0


@dataclass(frozen=True)
class Write:
    """A statement writes a new stage of ``var`` (also when ``old == new``)."""

    var: str
    old: Any
    new: Any
    node: str | None
    stmt: str


@dataclass(frozen=True)
class Choice:
    """A `Choose` statement took the value ``value`` for its choice ``name``."""

    name: str
    value: Any
    node: str | None = None
    stmt: str | None = None


ChoiceMade = Choice  # an alias


@dataclass(frozen=True)
class MonitorStep:
    """A monitor statement ran.

    ``before``: the monitor's state when the statement ran; ``after``: the
    state reached by one step on ``valuation`` (whose verdict is ``verdict``);
    ``kept``: the monitor's state after the statement (``before`` for `test`,
    ``after`` or the initial state after the reset policy for `commit`).
    """

    monitor: str
    mode: str
    before: Any
    after: Any
    verdict: str
    node: str | None
    stmt: str
    kept: Any = None
    valuation: tuple = ()  # ((atom, bool), ...)


@dataclass(frozen=True)
class Returned:
    """The first `Return` that ran in an action decided its status."""

    node: str
    stmt: str
    status: str


@dataclass(frozen=True)
class Skipped:
    """The model's prerequisite was false: the tree was not ticked."""


Event = Union[NodeEnter, NodeExit, Write, Choice, MonitorStep, Returned, Skipped]


@dataclass(frozen=True)
class TickResult:
    """The result of one tick from a state.

    * ``statuses``: node id -> 'success' | 'failure' | 'running' | None (not ticked);
    * ``events``: ordered events (see this module);
    * ``next_state``: the `State` after the tick;
    * ``stages``: variable -> tuple of its stages in this tick, the pre-tick
      value first, then one entry per write (SSA x₀, x₁, …);
    * ``choices``: the choices that were read (name -> value);
    * ``ticked``: False iff the prerequisite was false;
    * ``runs``: (node id, run) -> status, one entry per time the node was
      ticked (run "" the first; a BT.CPP Repeat/Retry/RecoveryNode that ticks
      its child again in the same tick names that run "@<node>.<k>",
      interp/btcpp.py); ``statuses`` holds each node's last status.
    """

    statuses: dict
    events: tuple
    next_state: Any
    stages: dict = field(default_factory=dict)
    choices: dict = field(default_factory=dict)
    ticked: bool = True
    runs: dict = field(default_factory=dict)

    def returned(self) -> dict:
        """node id -> frozenset of the statuses it returned in this tick (all runs)."""
        out: dict = {}
        for (nid, _), s in self.runs.items():
            out.setdefault(nid, set()).add(s)
        return {k: frozenset(v) for k, v in out.items()}

    def writes(self) -> list[Write]:
        return [e for e in self.events if isinstance(e, Write)]

    def monitor_steps(self) -> list[MonitorStep]:
        return [e for e in self.events if isinstance(e, MonitorStep)]

    def active(self) -> list[str]:
        """Ids of the ticked nodes, in the order they were entered."""
        return [e.node for e in self.events if isinstance(e, NodeEnter)]
