"""BT tick traces: a counterexample in the tree's own terms, and its JSON form.

A `TickTrace` is a list of `Tick`s. Tick i starts in `state` (the blackboard and
environment values before the tick), uses `choices` (every `any` statement's
and the environment's choice), runs `nodes` in execution order (pre-order,
each with its depth and status; a node that a BT.CPP Repeat/Retry/RecoveryNode
ticks again in the same tick appears once per run, `run` naming it), performs `writes` and `monitors` steps, and
ends in the next tick's `state` (or in `final_state` after the last tick).
For a lasso, `loop_start` is the tick the trace returns to after its last
tick: the state after the last tick equals `ticks[loop_start].state`.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

FORMAT = "btm-verify/tick-trace/1"


@dataclass
class NodeRun:
    id: str
    name: str
    kind: str
    depth: int
    status: str  # success | failure | running
    run: str = ""  # "" the node's first run in the tick; "@<node>.<k>": ticked again by a BT.CPP loop


@dataclass
class Write:
    var: str
    old: object
    new: object
    node: str
    stmt: str
    order: int = 0  # position of `stmt` in the model: writes and monitor steps interleave by it
    run: str = ""  # the run of `node` that wrote (NodeRun.run)


@dataclass
class MonitorUse:
    monitor: str
    mode: str  # test | commit
    node: str
    stmt: str
    before: object
    after: object
    verdict: str
    order: int = 0


@dataclass
class Tick:
    index: int
    state: dict
    choices: dict
    ticked: bool = True
    nodes: list = field(default_factory=list)  # [NodeRun]
    writes: list = field(default_factory=list)  # [Write]
    monitors: list = field(default_factory=list)  # [MonitorUse]


@dataclass
class TickTrace:
    model: str
    file: str
    spec: str
    kind: str  # invariant | ltl | ctl
    verdict: str  # violated
    ticks: list  # [Tick]
    final_state: dict
    final_choices: dict = field(default_factory=dict)  # choices in final_state (specs may read them)
    loop_start: int | None = None
    without_monitors: list = field(default_factory=list)
    derived: list = field(default_factory=list)  # variables the model checker does not keep as state
    confirmed: bool | None = None  # True: the interpreter replayed it
    note: str = ""

    def states(self) -> list[dict]:
        """The states in order: before each tick, then the final one."""
        return [t.state for t in self.ticks] + [self.final_state]

    def to_dict(self) -> dict:
        return {"format": FORMAT, **asdict(self)}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)


def from_dict(data: dict) -> TickTrace:
    """Inverse of `TickTrace.to_dict` (raises KeyError/TypeError on malformed data)."""
    ticks = [
        Tick(
            index=t["index"],
            state=t["state"],
            choices=t["choices"],
            ticked=t.get("ticked", True),
            nodes=[NodeRun(**n) for n in t["nodes"]],
            writes=[Write(**w) for w in t["writes"]],
            monitors=[MonitorUse(**m) for m in t["monitors"]],
        )
        for t in data["ticks"]
    ]
    fields = {k: v for k, v in data.items() if k not in ("format", "ticks")}
    return TickTrace(ticks=ticks, **fields)
