"""BehaviorTree.CPP XML (`XNode`s) -> the nodes of the .bt tree (`INode`s).

Every element becomes one node: a BT.CPP/Nav2 kind of dsl/btcpp_kinds.py (its
ports converted), a leaf (an Action or Condition of the node library), or a
SubTree reference (one `subtree` declaration per BehaviorTree ID and port
remapping). Names: the XML `name=` (made a .bt name, unique) or the ID with a
counter. Errors are located in the XML and say what to do.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field

from ..dsl.btcpp_kinds import BOOL, CASE, IGNORED, INT, KINDS, VAR, switch_cases
from ..errors import BtmError, Location
from .library import Library
from .names import Names, sanitize
from .xml_reader import XNode

# BT.CPP 3 spellings of the same kinds, and the 3.x port names
V3_KINDS = {"SequenceStar": "SequenceWithMemory", "RetryUntilSuccesful": "RetryUntilSuccessful"}
V3_PORTS = {"Parallel": {"success_threshold": "success_count", "failure_threshold": "failure_count"}}
EXPLICIT_TAGS = ("Action", "Condition", "Decorator", "Control")  # <Action ID="X"/> = <X/>
SUBTREE_TAGS = ("SubTree", "SubTreePlus")
# attributes that are not ports; BT.CPP 4 scripting pre/post conditions are refused
NOT_PORTS = {"ID", "name", "_uid", "_fullpath"}
# Nav2 decorators that only write the blackboard and return the child's status
PASS_THROUGH = ("GoalUpdater",)
SCRIPT_ATTRS = {"_skipIf", "_successIf", "_failureIf", "_while", "_onSuccess", "_onFailure",
                "_onHalted", "_post"}


@dataclass
class INode:
    """One node of the imported tree. kind: 'bt' (a KINDS entry), 'leaf', 'subtree'."""

    kind: str
    name: str
    xml_id: str
    loc: Location
    ports: list = field(default_factory=list)     # [(port, .bt value text)] for 'bt'
    comment: list = field(default_factory=list)   # ['hz="1.0"', ...] XML attributes kept as text
    children: list = field(default_factory=list)
    category: str = ""                             # leaves: 'Action' | 'Condition'
    subtree: str = ""                              # 'subtree': the declaration's name


@dataclass
class SubtreeDecl:
    name: str
    tree_id: str
    root: INode
    loc: Location


class Scope:
    """Blackboard key remapping of one (Sub)Tree instance (BT.CPP 4 semantics):
    a remapped port is the parent's key or a literal; with `_autoremap` other keys
    are the parent's; else they are private to the instance (`PREFIX.key`)."""

    def __init__(self, parent=None, mapping=None, autoremap=False, prefix=""):
        self.parent, self.mapping, self.autoremap, self.prefix = parent, mapping or {}, autoremap, prefix

    def resolve(self, key: str) -> str:
        if key in self.mapping:
            kind, val = self.mapping[key]
            return val if kind == "key" else repr(val)
        if self.parent is None:
            return key
        return self.parent.resolve(key) if self.autoremap else f"{self.prefix}.{key}"

    def value(self, text: str, port: str) -> str:
        """A port's text with `{key}` (and `{=}`) resolved to the key it reads."""
        if text.startswith("{") and text.endswith("}"):
            key = port if text == "{=}" else text[1:-1]
            return "{" + self.resolve(key) + "}"
        return text

    def signature(self) -> tuple:
        own = tuple(sorted(self.mapping.items()))
        return (own, self.autoremap, self.parent.signature() if self.parent and self.autoremap else ())


def _truthy(text: str | None) -> bool:
    return (text or "").strip().lower() in ("true", "1")


class Translator:
    """Turns the trees of one XML file into INodes and subtree declarations."""

    def __init__(self, trees: dict, library: Library, file: str, names: Names):
        self.trees, self.library, self.file, self.names = trees, library, file, names
        self.subtrees: dict = {}          # (tree ID, scope signature) -> SubtreeDecl
        self.order: list[SubtreeDecl] = []
        self.leaves: list[INode] = []
        self.switch_vars: dict = {}       # .bt variable name -> (case values, loc)
        self._stack: list[str] = []

    # ------------------------------------------------------------------ trees
    def tree(self, tree_id: str, scope: Scope, at: XNode | None) -> INode:
        """The root INode of BehaviorTree `tree_id`."""
        if tree_id not in self.trees:
            known = ", ".join(sorted(self.trees)) or "none"
            raise BtmError(f"no BehaviorTree with ID '{tree_id}'", at.loc if at else None,
                           f"the file has: {known}")
        if tree_id in self._stack:
            chain = " -> ".join(self._stack[self._stack.index(tree_id):] + [tree_id])
            raise BtmError(f"SubTree '{tree_id}' includes itself ({chain})", at.loc if at else None,
                           "BT.CPP cannot instantiate recursive SubTrees; break the cycle")
        bt = self.trees[tree_id]
        kids = [c for c in bt.children]
        if len(kids) != 1:
            raise BtmError(f"BehaviorTree '{tree_id}' has {len(kids)} root nodes, needs exactly 1", bt.loc,
                           "wrap them in a <Sequence>")
        self._stack.append(tree_id)
        try:
            return self.node(kids[0], scope)
        finally:
            self._stack.pop()

    def node(self, x: XNode, scope: Scope) -> INode:
        tag = x.tag
        if tag in EXPLICIT_TAGS:
            if not x.attr("ID"):
                raise BtmError(f"<{tag}> without ID", x.loc, f'write <{tag} ID="NodeName">')
            tag = x.attr("ID")
        if tag in SUBTREE_TAGS:
            return self.subtree_ref(x, scope)
        scripts = sorted(SCRIPT_ATTRS & set(x.attrs))
        if scripts:
            raise BtmError(f"the scripting attribute {scripts[0]} of <{x.tag}> is not supported", x.loc,
                           "btm-verify does not evaluate BT.CPP scripts; remove it or model it in a leaf")
        kind = V3_KINDS.get(tag, tag)
        if kind in KINDS:
            return self.bt_node(x, kind, scope)
        if kind in PASS_THROUGH:
            return self.pass_through(x, kind, scope)
        entry = self.library.get(tag)
        if entry is None:
            near = difflib.get_close_matches(tag, list(KINDS) + list(self.library.nodes), n=1)
            hint = f"did you mean '{near[0]}'? " if near else ""
            raise BtmError(f"unknown node <{tag}>: no node library entry", x.loc,
                           hint + "add it to a node library file (nav2_tree_nodes.xml's format) "
                           "and pass --nodes FILE")
        if entry.category in ("Action", "Condition"):
            return self.leaf(x, tag, entry, scope)
        raise BtmError(f"<{tag}> is a {entry.category} of the node library, but btm-verify has no "
                       "tick semantics for it", x.loc,
                       "the supported controls and decorators are listed in docs/btcpp-import.md")

    # ------------------------------------------------------------------ kinds
    def bt_node(self, x: XNode, kind: str, scope: Scope) -> INode:
        spec = KINDS[kind]
        n = INode("bt", self.names.for_node(x.attr("name"), kind), kind, x.loc)
        renames = V3_PORTS.get(kind, {})
        for key, text in x.attrs.items():
            if key in NOT_PORTS:
                continue
            port = renames.get(key, key)
            if port not in spec.ports:
                if spec.gate:  # gates' ports do not change the semantics
                    n.comment.append(f'{key}="{scope.value(text, key)}"')
                    continue
                known = ", ".join(spec.ports) or "none"
                raise BtmError(f"<{x.tag}> has no port '{key}'", x.loc, f"{kind}'s ports: {known}")
            typ = spec.ports[port][0]
            if typ == IGNORED:
                n.comment.append(f'{key}="{scope.value(text, key)}"')
            else:
                n.ports.append((port, self.port_value(x, kind, port, typ, text, scope)))
        for port, (typ, default) in spec.ports.items():
            if default is None and typ != IGNORED and port not in dict(n.ports):
                raise BtmError(f"<{x.tag}> needs the port '{port}'", x.loc, f'write {port}="…"')
        n.children = [self.node(c, scope) for c in x.children]
        lo, hi = spec.children
        if len(n.children) < lo or (hi is not None and len(n.children) > hi):
            want = f"exactly {lo}" if lo == hi else f"{lo} to {hi}" if hi else f"at least {lo}"
            raise BtmError(f"<{x.tag}> has {len(n.children)} children, needs {want}", x.loc,
                           "BT.CPP refuses this tree too")
        if switch_cases(kind):
            self._note_switch(n, x)
        return n

    def pass_through(self, x: XNode, kind: str, scope: Scope) -> INode:
        """A decorator that returns its child's status (GoalUpdater): a one-child
        Sequence, which ticks, returns and halts exactly like it."""
        if len(x.children) != 1:
            raise BtmError(f"<{x.tag}> has {len(x.children)} children, needs exactly 1", x.loc,
                           "a decorator takes one child")
        n = INode("bt", self.names.for_node(x.attr("name"), kind), "Sequence", x.loc)
        n.comment = [f"<{kind}> (passes its child's status through)"]
        n.comment += [f'{k}="{scope.value(v, k)}"' for k, v in x.attrs.items() if k not in NOT_PORTS]
        n.children = [self.node(x.children[0], scope)]
        return n

    def port_value(self, x: XNode, kind: str, port: str, typ: str, text: str, scope: Scope) -> str:
        t = text.strip()
        if typ == VAR:
            if not (t.startswith("{") and t.endswith("}")):
                raise BtmError(f"port '{port}' of <{x.tag}> must be a blackboard entry {{key}}", x.loc,
                               'write variable="{mode}"')
            return sanitize(scope.value(t, port)[1:-1].replace(".", "_"))
        if t.startswith("{"):
            raise BtmError(f"port '{port}' of <{x.tag}> reads the blackboard ({t}); btm-verify needs "
                           "a constant here", x.loc, f'write {port}="3"')
        if typ == INT:
            try:
                return str(int(t))
            except ValueError:
                raise BtmError(f"port '{port}' of <{x.tag}> must be an integer, not '{t}'", x.loc,
                               f'write {port}="3"') from None
        if typ == BOOL:
            if t.lower() not in ("true", "false", "1", "0"):
                raise BtmError(f"port '{port}' of <{x.tag}> must be true or false, not '{t}'", x.loc,
                               f'write {port}="true" or "false"')
            return "true" if _truthy(t) else "false"
        if typ == CASE:
            if t.lstrip("-").isdigit():
                return str(int(t))
            return sanitize(t)
        return t

    def _note_switch(self, n: INode, x: XNode) -> None:
        ports = dict(n.ports)
        cases = [ports[k] for k in sorted(ports) if k.startswith("case_")]
        var = ports["variable"]
        seen, _ = self.switch_vars.get(var, ([], None))
        self.switch_vars[var] = (seen + [c for c in cases if c not in seen], x.loc)

    # ------------------------------------------------------------------ leaves, subtrees
    def leaf(self, x: XNode, node_id: str, entry, scope: Scope) -> INode:
        if x.children:
            raise BtmError(f"<{x.tag}> is an {entry.category} (a leaf) but has children", x.loc,
                           "only controls and decorators have children")
        n = INode("leaf", self.names.for_node(x.attr("name"), node_id), node_id, x.loc,
                  category=entry.category)
        for key, text in x.attrs.items():
            if key in NOT_PORTS:
                continue
            if entry.ports and key not in entry.ports:
                known = ", ".join(entry.ports)
                raise BtmError(f"<{x.tag}> has no port '{key}' in the node library", x.loc,
                               f"its ports: {known} (a newer node? give its model with --nodes FILE)")
            n.comment.append(f'{key}="{scope.value(text, key)}"')
        self.leaves.append(n)
        return n

    def subtree_ref(self, x: XNode, scope: Scope) -> INode:
        tree_id = x.attr("ID")
        if not tree_id:
            raise BtmError("<SubTree> without ID", x.loc, 'write <SubTree ID="TreeName"/>')
        mapping = {}
        for key, text in x.attrs.items():
            if key in NOT_PORTS or key in ("_autoremap", "__shared_blackboard"):
                continue
            t = text.strip()
            if t.startswith("{") and t.endswith("}"):
                mapping[key] = ("key", scope.resolve(key if t == "{=}" else t[1:-1]))
            else:
                mapping[key] = ("value", t)
        auto = _truthy(x.attr("_autoremap")) or _truthy(x.attr("__shared_blackboard"))
        inner = Scope(scope, mapping, auto, sanitize(tree_id))
        sig = (tree_id, inner.signature())
        if tree_id not in self.trees or tree_id in self._stack:
            self.tree(tree_id, inner, x)  # raises the located error
        if sig not in self.subtrees:
            name = self.names.named(tree_id)
            decl = SubtreeDecl(name, tree_id, None, self.trees[tree_id].loc)
            self.subtrees[sig] = decl
            decl.root = self.tree(tree_id, inner, x)
            self.order.append(decl)
        decl = self.subtrees[sig]
        ref = INode("subtree", decl.name, tree_id, x.loc, subtree=decl.name)
        ref.comment = [f'{k}="{v[1] if v[0] == "value" else "{" + v[1] + "}"}"' for k, v in mapping.items()]
        return ref
