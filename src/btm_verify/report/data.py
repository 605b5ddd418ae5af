"""The data an HTML report embeds: the `check --json` report plus what the
browser needs to draw it (the tree laid out, the views, source lines).

    data = report_data(check_json, model)      # model: the checked Model, or None

`check_json` is the dict `check --json` writes (model, file, engine,
without_monitors, results[] with spec/kind/verdict/method/seconds/message and
the tick trace). Added keys:

* ``tree``: the layout of the model's tree (report/layout.py), each node with
  its ``line``/``col`` in the model; without the model (replay of a JSON whose
  .bt is gone) the tree is rebuilt from the nodes that ran in the traces and
  ``tree.partial`` is true (nodes that never ran are missing).
* ``views``: the model's views the browser can draw (so far: ``grid``), with
  plain values (variable names, ints, obstacle cells as [x, y] pairs).
* ``source``: ``{"path", "url", "lines": {line: text}}``, the model lines
  around each node (shown next to a selected node; links use ``url#L<line>``);
* ``spec_lines``: spec name -> ``{"path", "line", "url"}``, where it is
  written (the model, or the spec file it came from).
"""
from __future__ import annotations

import datetime
import os
from pathlib import Path

from .layout import layout

FORMAT = "btm-verify/html-report/1"
CONTEXT = 2  # source lines shown around a node's line


def _detail(node) -> str:
    """The node's settings in words (memory, policy, repeat count, forced status)."""
    parts = []
    if getattr(node, "memory", False):
        parts.append("memory")
    if node.kind == "parallel":
        parts.append(node.policy)
    if node.kind in ("repeat", "retry"):
        parts.append(f"{node.n} times")
    if node.kind == "timeout":
        parts.append(f"{node.n} ticks")
    if node.kind == "eternal_guard":
        parts.append(f"guard {node.guard}")
    if node.kind in ("retry", "timeout"):
        parts.append(f"{node.n} {'failures' if node.kind == 'retry' else 'ticks'}")
    if node.kind == "one_shot" and getattr(node, "policy", "on_completion") != "on_completion":
        parts.append(node.policy)
    if getattr(node, "selected", ()):
        parts.append("selected: " + ", ".join(node.children[i].name for i in node.selected))
    if node.kind == "force":
        parts.append(f"{node.source} is {node.target}")
    if node.kind == "check" and getattr(node, "env", False):
        parts.append("environment check")
    return ", ".join(parts)


def model_tree(model) -> list[dict]:
    """The model's expanded tree in pre-order, one dict per node."""
    from ..dsl.model import children

    out: list[dict] = []

    def visit(node, parent):
        loc = getattr(node, "loc", None)
        out.append({"id": node.id, "name": node.name, "kind": node.kind, "parent": parent,
                    "detail": _detail(node), "line": loc.line if loc else None,
                    "col": loc.col if loc else None})
        for c in children(node):
            visit(c, node.id)

    visit(model.root, None)
    return out


def trace_tree(traces: list[dict]) -> list[dict]:
    """A tree rebuilt from the nodes that ran (pre-order with depths) in `traces`."""
    nodes: dict[str, dict] = {}
    order: dict = {None: []}  # parent id -> child ids in order
    for trace in traces:
        for tick in trace["ticks"]:
            stack: list[str] = []
            last_child: dict = {}
            for run in tick["nodes"]:
                del stack[run["depth"]:]
                parent = stack[-1] if stack else None
                if run["id"] not in nodes:
                    nodes[run["id"]] = {"id": run["id"], "name": run["name"], "kind": run["kind"],
                                        "parent": parent, "detail": "", "line": None, "col": None}
                    siblings = order.setdefault(parent, [])
                    after = last_child.get(parent)
                    # right after the sibling that ran before it in this tick (first if none did)
                    siblings.insert(siblings.index(after) + 1 if after in siblings else 0, run["id"])
                    order.setdefault(run["id"], [])
                last_child[parent] = run["id"]
                stack.append(run["id"])
    out: list[dict] = []

    def visit(node_id):
        out.append(nodes[node_id])
        for c in order.get(node_id, []):
            visit(c)

    for root in order[None]:
        visit(root)
    return out


def grid_view(config: dict) -> dict:
    """A `view grid` block as plain values for the browser."""
    from ..views.grid import GridView

    g = GridView(config)
    return {"kind": "grid", "width": g.width, "height": g.height, "x": g.x, "y": g.y,
            "goal_x": g.goal_x, "goal_y": g.goal_y, "obstacles": sorted([x, y] for x, y in g.obstacles)}


VIEW_DATA = {"grid": grid_view}


def model_views(model) -> list[dict]:
    """The views of `model` the browser can draw; views of other kinds are left out."""
    out = []
    for name, config in (getattr(model, "views", None) or {}).items():
        make = VIEW_DATA.get(name)
        if make is not None:
            try:
                out.append(make(config))
            except ValueError:  # a view the terminal renderer would reject too
                continue
    return out


def source(path: str, wanted: set[int]) -> dict:
    """The lines `wanted` (± CONTEXT) of the model file, with its file URL."""
    info = {"path": path, "url": None, "lines": {}}
    if not path or not os.path.isfile(path):
        return info
    info["url"] = Path(path).resolve().as_uri()
    keep = {n for line in wanted for n in range(line - CONTEXT, line + CONTEXT + 1)}
    with open(path, encoding="utf-8", errors="replace") as fh:
        for number, text in enumerate(fh, 1):
            if number in keep:
                info["lines"][str(number)] = text.rstrip("\n")
    return info


def spec_place(spec) -> dict:
    """Where a spec is written: its file (the model or a spec file), line and file URL."""
    path = spec.loc.file
    url = Path(path).resolve().as_uri() if path and os.path.isfile(path) else None
    return {"path": path, "line": spec.loc.line, "url": url}


def report_data(check_json: dict, model=None, title: str | None = None) -> dict:
    """Everything the HTML page shows (see module doc)."""
    results = check_json.get("results", [])
    traces = [r["trace"] for r in results if r.get("trace")]
    tree = model_tree(model) if model is not None else []
    ran = {n["id"] for t in traces for tick in t["ticks"] for n in tick["nodes"]}
    if model is not None and ran <= {n["id"] for n in tree}:
        partial = False
        spec_lines = {name: spec_place(s) for name, s in model.specs.items() if getattr(s, "loc", None)}
    else:
        tree, partial, spec_lines = trace_tree(traces), True, {}  # no model, or not the traces' one
    drawn = layout(tree)
    drawn["partial"] = partial
    wanted = {n["line"] for n in tree if n["line"]}
    return {
        "format": FORMAT,
        "title": title or f"btm-verify report: {check_json.get('model', '')}",
        "generated": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
        **check_json,
        "spec_lines": spec_lines,
        "tree": drawn,
        "views": model_views(model) if model is not None else [],
        "source": source(check_json.get("file", ""), wanted),
    }
