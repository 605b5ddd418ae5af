"""Top-down layout of a behavior tree for the HTML report's SVG diagram.

Input: a forest given as nodes in pre-order, each ``{"id", "name", "kind",
"parent"}`` (parent None for a root). Output: the same dicts with ``x``, ``y``
(the centre of the node's box), ``w`` (box width) and the drawing's
``width``/``height``. Rules (a simple tidy layout, no overlaps):

* a node's box is as wide as its longest label line (name or kind);
* a subtree takes the width of its widest level: max(own box, the children's
  subtrees side by side with GAP between them);
* children sit left to right in their order; a parent is centred over the
  span of its children; levels are LEVEL pixels apart.
"""
from __future__ import annotations

CHAR = 7.2  # px per character of the 12px monospace label font
PAD = 18
SYMBOL = 14  # room for the status mark left of the name
GAP = 14
LEVEL = 66
BOX_H = 36
MARGIN = 12


def box_width(node: dict) -> float:
    kind = node["kind"] + (f" · {node['detail']}" if node.get("detail") else "")
    return max(len(node["name"]), len(kind) * 10 / 12) * CHAR + PAD + SYMBOL  # kind: 10px font


def layout(nodes: list[dict]) -> dict:
    """{"nodes": [... with x, y, w], "width": W, "height": H} (see module doc)."""
    kids: dict = {n["id"]: [] for n in nodes}
    roots = []
    for n in nodes:
        (kids[n["parent"]] if n["parent"] is not None else roots).append(n)
    span: dict = {}

    def measure(n) -> float:  # recursion depth = tree depth
        inner = sum(measure(c) for c in kids[n["id"]]) + GAP * max(len(kids[n["id"]]) - 1, 0)
        span[n["id"]] = max(box_width(n), inner)
        return span[n["id"]]

    def place(n, left: float, depth: int):
        n["w"] = round(box_width(n), 1)
        n["y"] = MARGIN + BOX_H / 2 + depth * LEVEL
        children = kids[n["id"]]
        inner = sum(span[c["id"]] for c in children) + GAP * max(len(children) - 1, 0)
        x = left + (span[n["id"]] - inner) / 2
        for c in children:
            place(c, x, depth + 1)
            x += span[c["id"]] + GAP
        if children and inner > box_width(n):
            n["x"] = round((children[0]["x"] + children[-1]["x"]) / 2, 1)
        else:
            n["x"] = round(left + span[n["id"]] / 2, 1)
        n["depth"] = depth

    left = MARGIN
    for r in roots:
        measure(r)
        place(r, left, 0)
        left += span[r["id"]] + GAP
    depth = max((n["depth"] for n in nodes), default=0)
    return {"nodes": nodes, "width": round(left - GAP + MARGIN, 1),
            "height": MARGIN * 2 + BOX_H + depth * LEVEL}
