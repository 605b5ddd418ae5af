"""Model-to-model transformations."""
from __future__ import annotations

from dataclasses import replace

from ..errors import BtmError
from . import model as m


def _strip(stmts, names) -> tuple:
    out = []
    for s in stmts:
        if isinstance(s, m.MonitorStmt) and s.monitor in names:
            continue
        if isinstance(s, m.If):
            s = replace(s, then=_strip(s.then, names), other=_strip(s.other, names))
        out.append(s)
    return tuple(out)


def _node(n: m.Node, names) -> m.Node:
    if isinstance(n, m.Action):
        return replace(n, body=_strip(n.body, names))
    if isinstance(n, m.COMPOSITES):
        return replace(n, children=tuple(_node(c, names) for c in n.children))
    if isinstance(n, m.DECORATORS):
        return replace(n, child=_node(n.child, names))
    return n


def remove_monitors(model: m.Model, names) -> m.Model:
    """The model with every `test`/`commit` statement of the named monitors
    removed and their declarations dropped. The verdict variables keep their
    previous stage (so they stay at their initial value unless something else
    writes them). Unknown names raise BtmError listing the model's monitors."""
    names = set(names)
    unknown = sorted(names - set(model.monitors))
    if unknown:
        have = ", ".join(sorted(model.monitors)) or "none"
        raise BtmError(f"no monitor named {', '.join(repr(u) for u in unknown)} in model "
                       f"'{model.name}'", None, f"its monitors: {have}")
    return replace(
        model,
        monitors={k: v for k, v in model.monitors.items() if k not in names},
        root=_node(model.root, names),
        environment=_strip(model.environment, names),
        variables=dict(model.variables),
        specs=dict(model.specs),
        views=dict(model.views),
        tables=dict(model.tables),
        enums=dict(model.enums),
    )
