"""Where every SMV symbol of the lowered model comes from.

`TransitionSystem.provenance` maps each SMV symbol (as the engine prints it in
a trace, e.g. ``x``, ``x_s2``, ``st_fly``, ``mon_loop.q``, ``loop_at_guard_4.verdict``)
to a `Provenance`. A trace state i is the persistent values before tick i plus
the choices used by tick i, plus the DEFINEs of tick i (statuses, stages,
monitor steps).

kind          meaning                                              fields set
-----------   --------------------------------------------------   -----------------------
'var'         a model variable's pre-tick value (state var or      var
              constant define)
'choice'      a `Choose` choice used by this tick                  var, stmt, node, detail=choice name
'status'      a node's status in this tick, *if it was ticked*     node
              (read it together with 'active')
'active'      the node was ticked in this tick                     node
'stage'       the value of `var` right after statement `stmt`      var, stmt, node (None: environment),
              (equal to the previous stage if the statement did    stage (1, 2, ...); detail='final'
              not run); the last stage is the next value          on the last stage
'monitor_state'  monitor state: pre-tick (`stmt` None), the        monitor, stmt, node, detail
              successor computed at `stmt` (detail 'succ'), or     (dfa: 'q'; subset: the Büchi state
              the state after `stmt` (commit + reset, 'after')     name for that boolean)
'verdict'     verdict of the successor at monitor statement        monitor, stmt, node
              `stmt` (detail 'step'), or of the pre-tick state
              (stmt None, detail 'current')
'memory'      node memory (detail: 'index', 'count', 'done[i]',    node, detail
              'oneshot'); '..._next' symbols are definitions of
              the next value
'aux'         everything else (conditions, table lookups, atoms)   detail

`run`: "" for the tick's first run of the node (statement, choice); a
BT.CPP Repeat/Retry/RecoveryNode that ticks a child again in the same tick
lowers that child's subtree once more per run, each symbol with its run
("@<node>.<k>", interp/btcpp_runs.run_name; nested runs concatenated).
"""
from __future__ import annotations

from dataclasses import dataclass

KINDS = ("var", "choice", "status", "active", "stage", "monitor_state", "verdict", "memory", "aux")


@dataclass(frozen=True)
class Provenance:
    kind: str
    var: str | None = None
    node: str | None = None
    stmt: str | None = None
    monitor: str | None = None
    stage: int | None = None
    detail: str | None = None
    decode_map: tuple = ()  # ((smv_symbol, model_value), ...) where they differ
    run: str = ""  # the run of the node in the tick ("" the first; see above)

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown provenance kind {self.kind!r}")

    def decode(self, value):
        """The model value of an SMV value as the engine layer returns it
        (TRUE/FALSE → bool, integers → int, enum symbols → str)."""
        for smv, model in self.decode_map:
            if value == smv:
                return model
        return value

    def to_json(self) -> dict:
        d = {k: getattr(self, k) for k in ("kind", "var", "node", "stmt", "monitor", "stage", "detail", "run")}
        d = {k: v for k, v in d.items() if v is not None and v != ""}
        if self.decode_map:
            d["decode_map"] = [list(p) for p in self.decode_map]
        return d
