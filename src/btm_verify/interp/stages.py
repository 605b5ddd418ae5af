"""Values of spec stages (`model.Stage`: after(x), after(x, n)) from one tick.

The interpreter's own reading of the tick, from its event list (it shares
nothing with the lowering's stage definitions):

* after(x): the value x has at the end of the tick (the next state's);
* after(x, n) when n was ticked: x right after n's last `NodeExit` event (a
  node that a BT.CPP loop ticks several times in the tick: its last run),
  replaying the tick's `Write` events in order from the pre-tick value;
* after(x, n) when n was not ticked: x at n's place in the tree, i.e. after
  the last write made by a node that comes, in pre-order, no later than the
  last node of n's subtree (the environment update comes after every node).
"""
from __future__ import annotations

from ..dsl import model as m
from .events import NodeExit, Write
from .expr import stage_key


class _StagesRead(m.VariablesRead):
    def __init__(self):
        super().__init__()
        self.stages: dict = {}

    def visit_Stage(self, e):
        self.stages.setdefault(stage_key(e), e)


def stages_read(expr) -> tuple:
    """The `Stage`s an expression reads: ((key, Stage), …)."""
    v = _StagesRead()
    v.visit(expr)
    return tuple(v.stages.items())


def _spans(interp) -> dict:
    """node id -> (pre-order index, index of the last node of its subtree)."""
    spans = getattr(interp, "_stage_spans", None)
    if spans is None:
        order = {n.id: i for i, n in enumerate(interp.nodes)}
        spans = {}
        for n in interp.nodes:
            spans[n.id] = (order[n.id], max(order[d.id] for d in m.walk(n)))
        interp._stage_spans = spans
    return spans


def stage_values(interp, wanted, state, tick) -> dict:
    """{key: value} for every (key, Stage) in `wanted`, for `tick` taken from `state`."""
    out = {}
    for key, st in wanted:
        if st.at is None:
            out[key] = tick.next_state[st.name]
        elif tick.statuses.get(st.at) is not None:
            out[key] = _after_exit(state[st.name], st.name, st.at, tick.events)
        else:
            out[key] = _at_place(interp, state[st.name], st.name, st.at, tick.events)
    return out


def _after_exit(value, var, node, events):
    out = value
    for ev in events:
        if isinstance(ev, Write) and ev.var == var:
            value = ev.new
        elif isinstance(ev, NodeExit) and ev.node == node:
            out = value
    return out


def _at_place(interp, value, var, node, events):
    spans = _spans(interp)
    last = spans[node][1]
    for ev in events:
        if isinstance(ev, Write) and ev.var == var and ev.node is not None and spans[ev.node][0] <= last:
            value = ev.new
    return value
