"""Declaration order of the VARs for trees with BT.CPP/Nav2 nodes: by subtree.

NuSMV's BDD variable order is the order of the VAR declarations. By default
they come in three groups (state, then choices, then pinned sub-expressions),
so a node's memory is far from its leaves' choices and from the statuses
computed from both: every next-memory function and every status then spans
the whole order. For a tree with BT.CPP nodes `subtree_blocks` gives one VAR
block per node in pre-order (the tree as written): the node's memory, its
choice (time/goal), its leaves' choices, and its pinned status/activity
variables, so a subtree's variables are neighbours. Variables that belong to
no node (blackboard, environment) keep the three groups, in front
(smv/emit.py).

Measured (docs/btcpp-import.md): Nav2's navigate_to_pose_w_replanning_and_recovery
on specs/nav2.spec, NuSMV BDD: no verdict in 600 s with the three groups;
0.4 s CPU by subtree. Only the declaration order changes (the transition
relation is the same), so verdicts and traces are unchanged.
"""
from __future__ import annotations

from ...dsl import model as M
from ...interp import btcpp as B
from ..ts import TransitionSystem


def has_btcpp(root) -> bool:
    return any(isinstance(x, M.BtNode) for x in M.walk(root))


def subtree_blocks(ts: TransitionSystem, model, owner: dict) -> list[tuple[str, list[str]]]:
    """[(block comment, [var names])], one block per node in pre-order: all
    its runs in one tick (a child that a Repeat, Retry or RecoveryNode ticks
    again in the same tick is lowered once per run), each run's variables
    together; then the model variables that only this node writes (an
    action's blackboard writes next to its choices). `owner` maps variables
    without a node provenance (status aliases) to their (node id, run).
    Other variables are in no block (the .smv declares them first, in the
    three groups)."""
    root = model.root
    nodes = list(M.walk(root))
    rank = {n.id for n in nodes}
    per: dict = {}
    for group in (ts.state_vars, ts.choices, ts.aux_vars):
        for v in group:
            p = ts.provenance.get(v.name)
            key = owner.get(v.name) or ((p.node, p.run) if p is not None else None)
            if key is not None and key[0] in rank:
                per.setdefault(key[0], {}).setdefault(key[1], []).append(v.name)
    writers: dict = {}
    for x in nodes:
        if isinstance(x, M.Action):
            for st in M.statements(x.body):
                if getattr(st, "var", None):
                    writers.setdefault(st.var, set()).add(x.id)
    for st in M.statements(model.environment):
        if getattr(st, "var", None):
            writers.setdefault(st.var, set()).add(None)
    state = {v.name for v in ts.state_vars}
    own: dict = {}
    for var, ws in writers.items():
        info = ts.variables.get(var)
        if len(ws) == 1 and None not in ws and info is not None and info.kind == "state" and info.symbol in state:
            own.setdefault(next(iter(ws)), []).append(info.symbol)
    out = []
    for n in nodes:
        names = [x for run in sorted(per.get(n.id, {}), key=_run_order) for x in per[n.id][run]] + own.get(n.id, [])
        if names:
            out.append((f"{_kind(n)} {n.name}: memory, choices, pinned statuses (by subtree: the BDD variable order)",
                        names))
    return out


def _run_order(run: str):
    return (run.count("@"), run)


def _kind(n) -> str:
    return n.bt if isinstance(n, M.BtNode) else type(n).__name__.lower()
