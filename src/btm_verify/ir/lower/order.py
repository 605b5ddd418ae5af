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
from ..ts import TransitionSystem


def has_btcpp(root) -> bool:
    return any(isinstance(x, M.BtNode) for x in M.walk(root))


def subtree_blocks(ts: TransitionSystem, root, owner: dict) -> list[tuple[str, list[str]]]:
    """[(block comment, [var names])], one block per node in pre-order.
    `owner` maps variables without a node provenance (status aliases) to their
    node id. Variables of no node are in no block (the .smv declares them
    first, in the three groups)."""
    nodes = list(M.walk(root))
    rank = {n.id for n in nodes}
    per_node: dict = {}
    for group in (ts.state_vars, ts.choices, ts.aux_vars):
        for v in group:
            p = ts.provenance.get(v.name)
            node = owner.get(v.name) or (p.node if p is not None else None)
            if node in rank:
                per_node.setdefault(node, []).append(v.name)
    return [(f"{_kind(n)} {n.name}: memory, choices, pinned statuses (by subtree: the BDD variable order)",
             per_node[n.id]) for n in nodes if n.id in per_node]


def _kind(n) -> str:
    return n.bt if isinstance(n, M.BtNode) else type(n).__name__.lower()
