"""The node library: which XML tags are leaves (Action/Condition) and which
ports they have, read from files in Nav2's nav2_tree_nodes.xml format
(`<root><TreeNodesModel><Action ID=…><input_port name=… default=…/>…`).

The built-in default is Nav2's own nav2_tree_nodes.xml (copied unchanged into
btcpp/data/, Apache-2.0, see data/NOTICE); `--nodes FILE` adds the user's, and
a tree file's own <TreeNodesModel> (Groot writes one) is read too.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from ..errors import BtmError, Location
from .xml_reader import XNode, parse_xml_text, read_xml

CATEGORIES = ("Action", "Condition", "Decorator", "Control", "SubTree")
PORT_TAGS = {"input_port": "input", "output_port": "output", "inout_port": "inout",
             "bidirectional_port": "inout"}
# BT.CPP's own leaves (registered by the factory, not listed in nav2_tree_nodes.xml);
# AlwaysSuccess/AlwaysFailure get their fixed status, the others are nondeterministic.
BUILTIN_LEAVES = {
    "AlwaysSuccess": "Action", "AlwaysFailure": "Action", "Sleep": "Action",
    "SetBlackboard": "Action", "UnsetBlackboard": "Action", "Script": "Action",
    "ScriptCondition": "Condition", "WasEntryUpdated": "Condition",
}


@dataclass(frozen=True)
class Port:
    name: str
    direction: str
    default: str | None = None


@dataclass
class NodeModel:
    """One library entry: its ID, category (Action, Condition, …) and ports."""

    id: str
    category: str
    ports: dict = field(default_factory=dict)  # name -> Port
    loc: Location | None = None


class Library:
    """ID -> NodeModel; later files override earlier ones."""

    def __init__(self):
        self.nodes: dict[str, NodeModel] = {}
        self.files: list[str] = []

    def get(self, node_id: str) -> NodeModel | None:
        return self.nodes.get(node_id)

    def add_root(self, root: XNode) -> None:
        for models in (c for c in root.children if c.tag == "TreeNodesModel"):
            for entry in models.children:
                self._add_entry(entry)

    def _add_entry(self, e: XNode) -> None:
        if e.tag not in CATEGORIES:
            raise BtmError(f"<{e.tag}> is not a node model", e.loc,
                           "TreeNodesModel holds <Action>, <Condition>, <Decorator>, <Control>, <SubTree>")
        node_id = e.attr("ID")
        if not node_id:
            raise BtmError(f"<{e.tag}> without ID", e.loc, 'write <Action ID="Name">')
        ports = {}
        for p in e.children:
            if p.tag in PORT_TAGS and p.attr("name"):
                ports[p.attr("name")] = Port(p.attr("name"), PORT_TAGS[p.tag], p.attr("default"))
        self.nodes[node_id] = NodeModel(node_id, e.tag, ports, e.loc)

    def add_file(self, path: str | Path) -> None:
        root = read_xml(path)
        if not any(c.tag == "TreeNodesModel" for c in root.children):
            raise BtmError("the node library has no <TreeNodesModel>", root.loc,
                           "use nav2_tree_nodes.xml's format: <root><TreeNodesModel>…")
        self.add_root(root)
        self.files.append(str(path))


def default_library() -> Library:
    """BT.CPP's built-in leaves plus Nav2's nav2_tree_nodes.xml (the packaged copy)."""
    lib = Library()
    for node_id, cat in BUILTIN_LEAVES.items():
        lib.nodes[node_id] = NodeModel(node_id, cat)
    text = resources.files(__package__).joinpath("data/nav2_tree_nodes.xml").read_text(encoding="utf-8")
    lib.add_root(parse_xml_text(text, "nav2_tree_nodes.xml"))
    return lib


def load_library(extra_files=()) -> Library:
    lib = default_library()
    for f in extra_files:
        lib.add_file(f)
    return lib
