"""Declaration order of the VARs for trees with BT.CPP/Nav2 nodes: by subtree.

NuSMV's BDD variable order is the order of the VAR declarations. By default
they come in three groups (state, then choices, then pinned sub-expressions),
so a node's memory is far from its leaves' choices and from the statuses
computed from both: every next-memory function and every status then spans
the whole order. For a tree with BT.CPP nodes `subtree_blocks` gives one VAR
block per node in pre-order (the tree as written, a re-ticked child once per
run): the node's memory, its choice (time/goal), its leaves' choices, its
pinned status/activity variables and the blackboard variables only it
writes, so a subtree's variables are neighbours. Other variables (written by
several nodes or the environment) keep the three groups, in front
(smv/emit.py). Placing the written variables by their writer, and a
re-ticked child's runs one after the other (not all runs of a node
together), measured on NuSMV: a RecoveryNode test tree with three runs 76 s
-> 0.1 s CPU; Nav2's routing tree 3.7 s (runs together) -> 1.4 s (before
re-runs were modelled: 2.0 s).

Measured (docs/btcpp-import.md): Nav2's navigate_to_pose_w_replanning_and_recovery
on specs/nav2.spec, NuSMV BDD: no verdict in 600 s with the three groups;
0.4 s CPU by subtree. Only the declaration order changes (the transition
relation is the same), so verdicts and traces are unchanged.
"""
from __future__ import annotations

from ...dsl import model as M
from ...interp import btcpp_runs as runs
from ..ts import TransitionSystem


def has_btcpp(root) -> bool:
    return any(isinstance(x, M.BtNode) for x in M.walk(root))


def subtree_blocks(ts: TransitionSystem, model, owner: dict) -> list[tuple[str, list[str]]]:
    """[(block comment, [var names])], one block per node and run in pre-order
    of the tree as BT.CPP ticks it (a child that a Repeat, Retry or
    RecoveryNode ticks again in the same tick is lowered once per run: its
    runs come one after the other, in tick order), each node's first block
    followed by the model variables that only it writes (an action's
    blackboard writes next to its choices). `owner` maps variables without a
    node provenance (status aliases) to their (node id, run). Other
    variables are in no block (the .smv declares them first, in the three
    groups)."""
    per: dict = {}
    for group in (ts.state_vars, ts.choices, ts.aux_vars):
        for v in group:
            p = ts.provenance.get(v.name)
            key = owner.get(v.name) or ((p.node, p.run) if p is not None else None)
            if key is not None and key[0] is not None:
                per.setdefault(key, []).append(v.name)
    own = _own_variables(ts, model)
    out = []

    def visit(n, run):
        names = per.get((n.id, run), []) + (own.get(n.id, []) if run == "" else [])
        if names:
            out.append((f"{_kind(n)} {n.name}{' run ' + run if run else ''}: memory, choices, pinned statuses "
                        "(by subtree: the BDD variable order)", names))
        kids = M.children(n)
        for k, i in runs.tick_runs(n, len(kids)):
            visit(kids[i], run + (runs.run_name(n, k) if k > 1 else ""))
    visit(model.root, "")
    return out


def _own_variables(ts: TransitionSystem, model) -> dict:
    """action id -> the state VARs of the model variables only it writes."""
    writers: dict = {}
    for x in M.walk(model.root):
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
    return own


def _kind(n) -> str:
    return n.bt if isinstance(n, M.BtNode) else type(n).__name__.lower()
