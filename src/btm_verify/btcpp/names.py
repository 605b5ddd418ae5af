"""Node names for the .bt text: an XML `name=` made a valid, unique .bt name,
or the node's ID with a counter (`Sequence1`, `ComputePathToPose2`)."""
from __future__ import annotations

import re
from functools import lru_cache


@lru_cache(maxsize=1)
def _reserved() -> frozenset:
    from ..dsl.grammar import reserved_words

    builtins = {"min", "max", "abs", "clamp", "success", "failure", "running", "active", "skipped",
                "Status", "Verdict", "safe", "unsafe", "unknown"}
    return reserved_words() | builtins


def sanitize(text: str) -> str:
    """`ClearGlobalCostmap-Context` -> `ClearGlobalCostmap_Context`; keywords get a `_`."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", text.strip()) or "node"
    if s[0].isdigit():
        s = "n" + s
    if s in _reserved() or re.fullmatch(r"[AEGFXURWV]|A[GFX]|E[GFX]", s):
        s += "_"
    return s


class Names:
    """Hands out unique names in one namespace (the .bt file's)."""

    def __init__(self, taken=()):
        self.taken = set(taken)
        self.counters: dict[str, int] = {}

    def named(self, wanted: str) -> str:
        base = sanitize(wanted)
        name, k = base, 1
        while name in self.taken:
            k += 1
            name = f"{base}_{k}"
        self.taken.add(name)
        return name

    def numbered(self, node_id: str) -> str:
        base = sanitize(node_id).rstrip("_")
        while True:
            k = self.counters.get(base, 0) + 1
            self.counters[base] = k
            name = f"{base}{k}"
            if name not in self.taken:
                self.taken.add(name)
                return name

    def for_node(self, xml_name: str | None, node_id: str) -> str:
        return self.named(xml_name) if xml_name else self.numbered(node_id)
