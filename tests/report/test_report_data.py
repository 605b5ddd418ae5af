"""The report's data side without a browser: tree layout, safe embedding, tree rebuilt from a trace."""
from __future__ import annotations

import json
import random

from btm_verify.report.data import trace_tree
from btm_verify.report.html import embed_json
from btm_verify.report.layout import BOX_H, LEVEL, layout


def random_tree(rng, n: int) -> list[dict]:
    nodes = [{"id": "n0", "name": "root", "kind": "sequence", "parent": None}]
    for i in range(1, n):
        parent = rng.choice(nodes[max(0, i - 8):])  # mostly deep-ish, sometimes wide
        nodes.append({"id": f"n{i}", "name": "x" * rng.randint(1, 24), "kind": rng.choice(["action", "check", "selector"]),
                      "parent": parent["id"]})
    # pre-order, as the report gives it
    kids = {n["id"]: [c for c in nodes if c["parent"] == n["id"]] for n in nodes}
    out = []

    def visit(node):
        out.append(node)
        for c in kids[node["id"]]:
            visit(c)

    visit(nodes[0])
    return out


def test_layout_has_no_overlaps_and_parents_above_their_children():
    rng = random.Random(7)
    for size in (1, 2, 10, 80, 300):
        drawn = layout(random_tree(rng, size))
        nodes = drawn["nodes"]
        by_id = {n["id"]: n for n in nodes}
        for n in nodes:
            assert n["w"] / 2 <= n["x"] <= drawn["width"] - n["w"] / 2 + 1e-6
            assert n["y"] == 12 + BOX_H / 2 + n["depth"] * LEVEL <= drawn["height"]
            if n["parent"] is not None:
                assert by_id[n["parent"]]["depth"] == n["depth"] - 1
        levels: dict = {}
        for n in nodes:
            levels.setdefault(n["depth"], []).append(n)
        for row in levels.values():
            row.sort(key=lambda n: n["x"])
            for a, b in zip(row, row[1:]):
                assert a["x"] + a["w"] / 2 < b["x"] - b["w"] / 2, (a, b)  # boxes of one level never overlap
        for n in nodes:  # siblings keep their order left to right
            kids = [c for c in nodes if c["parent"] == n["id"]]
            assert [c["x"] for c in kids] == sorted(c["x"] for c in kids)


def test_embedded_json_cannot_end_the_script_element():
    data = {"s": "</script><!-- <script> & \u2028\u2029 \"'", "k</script>": [1, "<b>"]}
    text = embed_json(data)
    assert json.loads(text) == data
    for bad in ("<", ">", "&", "\u2028", "\u2029"):
        assert bad not in text
    assert text.isascii()


def test_tree_rebuilt_from_ticks_keeps_sibling_order():
    def run(i, depth):
        return {"id": i, "name": i, "kind": "action", "depth": depth, "status": "success"}

    trace = {"ticks": [
        {"nodes": [run("r", 0), run("b", 1), run("b1", 2)]},          # a did not run in tick 0
        {"nodes": [run("r", 0), run("a", 1), run("b", 1), run("c", 1)]},
    ]}
    nodes = trace_tree([trace])
    assert [n["id"] for n in nodes] == ["r", "a", "b", "b1", "c"]
    assert {n["id"]: n["parent"] for n in nodes} == {"r": None, "a": "r", "b": "r", "b1": "b", "c": "r"}
