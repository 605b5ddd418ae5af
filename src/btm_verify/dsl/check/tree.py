"""The tree: node names, subtree expansion, unique node ids, leaves."""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..limits import check_size
from .btcpp import BtNodes
from .common import Ctx, _err
from .statements import _rename_stmts
from .templates import Templates


class Tree(BtNodes, Templates):
    """Part of `Checker`: the `tree` declaration → the expanded `model.Node` tree."""

    def _tree(self, tree: P.TreeDecl, subtrees: dict) -> m.Node:
        """Name the unnamed nodes (in source order), then expand the root."""
        namer = _Namer(self, set(self.decls))
        for d in self.ast.decls:
            if isinstance(d, P.TreeDecl):
                namer.name(d.root)
            elif isinstance(d, P.SubtreeDecl):
                namer.name(d.root, given=d.name if not isinstance(d.root, P.TRef) else None)
        self._id_counts: dict = {}
        self._subtree_stack: list = []
        return self._expand(tree.root)

    def _new_id(self, name) -> str:
        """'name' for its first use, then 'name@2', 'name@3', …"""
        counts = self._id_counts
        counts[name] = counts.get(name, 0) + 1
        nid = name if counts[name] == 1 else f"{name}@{counts[name]}"
        self.node_ids.setdefault(name, []).append(nid)
        self.all_ids.add(nid)
        return nid

    def _expand(self, t) -> m.Node:
        if isinstance(t, P.TRef):
            return self._expand_ref(t)
        if isinstance(t, P.TComposite):
            return self._expand_composite(t)
        if isinstance(t, P.TDecorator):
            return self._expand_decorator(t)
        if isinstance(t, P.TBt):
            return self._expand_bt(t, self._new_id(t.name))
        if isinstance(t, P.TInstance):
            return self._expand_instance(t)  # check/templates.py
        raise _err("expected a tree node", t.loc)

    def _expand_ref(self, t: P.TRef) -> m.Node:
        kind, d, _ = self.decls[t.name]
        if kind == "subtree":
            stack = self._subtree_stack
            if t.name in stack:
                raise _err(f"subtree '{t.name}' contains itself", t.loc,
                           " -> ".join(stack + [t.name]))
            stack.append(t.name)
            node = self._expand(d.root)
            stack.pop()
            if node.name != t.name:  # a leaf, or a root with its own name: alias the subtree's name
                self.node_ids.setdefault(t.name, []).append(node.id)
            return node
        nid = self._new_id(t.name)
        if kind in ("check", "env_check"):
            cond = self._leaf_check(d)
            return m.Check(nid, t.name, cond, kind == "env_check", d.loc)
        body = self._leaf_action(d)
        if nid != t.name:
            body = _rename_stmts(body, t.name, nid)
        return m.Action(nid, t.name, body, d.loc)

    def _expand_composite(self, t: P.TComposite) -> m.Node:
        memory, policy = False, None
        for word, loc in t.mods:
            if word == "with_true_memory":
                raise _err("`with_true_memory` (BehaVerify's true memory) is not supported", loc,
                           "use `memory` (py_trees memory=True, BehaVerify's with_partial_memory)")
            if word in ("memory", "with_partial_memory"):
                if memory:
                    raise _err("`memory` is given twice", loc)
                memory = True
            else:
                if t.kind != "parallel":
                    raise _err(f"`{word}` is a parallel policy; {t.kind} has none", loc,
                               "remove it or use `parallel`")
                if policy:
                    raise _err("a second parallel policy", loc, "keep one of them")
                policy = word
        nid = self._new_id(t.name)
        kids = tuple(self._expand(c) for c in t.children)
        if not kids:
            raise _err(f"{t.kind} '{t.name}' has no children", t.loc, "add at least one child")
        if t.kind == "sequence":
            return m.Sequence(nid, t.name, kids, memory, t.loc)
        if t.kind == "selector":
            return m.Selector(nid, t.name, kids, memory, t.loc)
        selected = self._selected(t) if policy == "success_on_selected" else ()
        return m.Parallel(nid, t.name, kids, policy or "success_on_all", memory, t.loc, selected)

    def _selected(self, t: P.TComposite) -> tuple:
        """success_on_selected(a, b): the indices of the named children."""
        names = [c.name for c in t.children]
        out = []
        for name, loc in t.selected:
            if name not in names:
                raise _err(f"'{name}' is not a child of parallel '{t.name}'", loc,
                           f"name one of its children: {', '.join(names)}")
            i = names.index(name)
            if i in out:
                raise _err(f"'{name}' is selected twice", loc, "name each child once")
            out.append(i)
        return tuple(out)

    def _expand_decorator(self, t: P.TDecorator) -> m.Node:
        nid = self._new_id(t.name)
        child = self._expand(t.child)
        if t.kind in ("inverter", "not"):
            return m.Inverter(nid, t.name, child, t.loc)
        if t.kind == "force":
            src, dst = t.arg.split("_is_")
            return m.Force(nid, t.name, child, src, dst, t.loc)
        if t.kind in ("repeat", "retry", "timeout"):
            what = {"repeat": "repeat count", "retry": "retry count", "timeout": "timeout (ticks)"}[t.kind]
            n = self._const_int(t.arg, f"the {what}")
            if n < 1:
                raise _err(f"{what} {n} must be at least 1", t.arg.loc,
                           f"write `{t.kind} N child` with N >= 1")
            check_size(n + 1, t.arg.loc, f"the counter of {t.kind} {n} (0..{n})")
            cls = {"repeat": m.Repeat, "retry": m.Retry, "timeout": m.Timeout}[t.kind]
            return cls(nid, t.name, child, n, t.loc)
        if t.kind == "eternal_guard":
            return m.EternalGuard(nid, t.name, child, self._guard(t.arg), t.arg.name, t.loc)
        policy = _ONE_SHOT_POLICY[t.arg]
        return m.OneShot(nid, t.name, child, t.loc, policy)

    def _guard(self, ref) -> m.Expr:
        """The condition of `eternal_guard NAME`: NAME must be a check or env_check."""
        d = self.decls.get(ref.name)
        if d is None:
            raise self._undefined(ref.name, ref.loc, "check",
                                  pool=[k for k, v in self.decls.items() if v[0] in ("check", "env_check")])
        if d[0] not in ("check", "env_check"):
            article = "an" if d[0][0] in "aeiou" else "a"
            raise _err(f"'{ref.name}' is {article} {d[0]}, not a check", ref.loc,
                       "eternal_guard takes a check or env_check: `eternal_guard CHECK child`")
        return self._leaf_check(d[1])

    def _leaf_check(self, d: P.CheckDecl) -> m.Expr:
        if d.name not in self.leaf_cache:
            what = f"env_check '{d.name}'" if d.env else f"check '{d.name}'"
            self.leaf_cache[d.name] = self._bool(d.expr, Ctx(what, env=d.env))
        return self.leaf_cache[d.name]

    def _leaf_action(self, d: P.ActionDecl) -> tuple:
        if d.name not in self.leaf_cache:
            self.leaf_cache[d.name] = self._body(d.body, d.name, Ctx(f"action '{d.name}'"))
        return self.leaf_cache[d.name]


_LEAF_KINDS = ("check", "env_check", "action", "subtree")
# one_shot policy words (py_trees' and BehaVerify's) -> OneShot.policy
_ONE_SHOT_POLICY = {None: "on_completion", "on_completion": "on_completion", "success_failure": "on_completion",
                    "on_successful_completion": "on_successful_completion",
                    "success_only": "on_successful_completion", "failure_only": "failure_only"}


class _Namer:
    """Gives every unnamed composite/decorator a fresh name ('sequence3',
    'not_ready', …) not clashing with a declaration, and checks leaf uses
    (a check or action may appear once; subtrees are for reuse)."""

    def __init__(self, checker, taken: set):
        self.checker = checker
        self.taken = taken
        self.counters: dict = {}
        self.refs: dict = {}

    def fresh(self, base) -> str:
        while True:
            self.counters[base] = self.counters.get(base, 0) + 1
            n = f"{base}{self.counters[base]}"
            if n not in self.taken:
                self.taken.add(n)
                return n

    def own(self, t, given) -> None:
        """Keep a name the user wrote (also on a subtree's root, whose subtree
        name then becomes an alias of it); else the subtree's name."""
        if t.name is None:
            t.name = given
        elif t.name != given:
            if t.name in self.taken:
                raise _err(f"node name '{t.name}' is already used", t.loc, "rename the node")
            self.taken.add(t.name)

    def name(self, t, given=None) -> None:
        if isinstance(t, (P.TComposite, P.TBt)):
            if given or t.name is not None:
                self.own(t, given)
            else:
                t.name = self.fresh(t.kind)
            for c in t.children:
                self.name(c)
        elif isinstance(t, P.TInstance):
            self.own(t, given)
            self.checker._template_decl(t.template, t.template_loc)
        elif isinstance(t, P.TDecorator):
            if given or t.name is not None:
                self.own(t, given)
            elif t.kind == "not" and isinstance(t.child, P.TRef):
                base = f"not_{t.child.name}"
                t.name = base if base not in self.taken else self.fresh(base + "_")
                self.taken.add(t.name)
            else:
                t.name = self.fresh(t.arg if t.kind == "force" else "inverter" if t.kind == "not" else t.kind)
            self.name(t.child)
        elif isinstance(t, P.TRef):
            self.leaf(t)

    def leaf(self, t: P.TRef) -> None:
        decls = self.checker.decls
        d = decls.get(t.name)
        if d is None:
            raise self.checker._undefined(t.name, t.loc, "node",
                                          pool=[k for k, v in decls.items() if v[0] in _LEAF_KINDS])
        if d[0] not in _LEAF_KINDS:
            raise _err(f"'{t.name}' is a {d[0]}, not a node", t.loc,
                       "tree leaves are checks, env_checks, actions or subtrees")
        if getattr(d[1], "params", None):
            raise _err(f"{d[0]} '{t.name}' has parameters: use an instance of it", t.loc,
                       f"write `NAME = {t.name}({', '.join(p for p, _ in d[1].params)})` in the tree")
        if d[0] != "subtree":
            if t.name in self.refs:
                raise _err(f"node '{t.name}' is used twice (first at {self.refs[t.name]})", t.loc,
                           "declare `subtree NAME = …` to reuse a part of the tree")
            self.refs[t.name] = t.loc
