"""The tree: node names, subtree expansion, unique node ids, leaves."""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from .common import Ctx, _err
from .statements import _rename_stmts


class Tree:
    """Part of `Checker`: the `tree` declaration → the expanded `model.Node` tree."""

    def _tree(self, tree: P.TreeDecl, subtrees: dict) -> m.Node:
        # names for unnamed composites/decorators, in source order
        taken = set(self.decls)
        counters: dict = {}
        refs: dict = {}

        def fresh(base):
            while True:
                counters[base] = counters.get(base, 0) + 1
                n = f"{base}{counters[base]}"
                if n not in taken:
                    taken.add(n)
                    return n

        def name_nodes(t, given=None):
            if isinstance(t, P.TComposite):
                if given:
                    t.name = given
                elif t.name is None:
                    t.name = fresh(t.kind)
                else:
                    if t.name in taken:
                        raise _err(f"node name '{t.name}' is already used", t.loc, "rename the node")
                    taken.add(t.name)
                for c in t.children:
                    name_nodes(c)
            elif isinstance(t, P.TDecorator):
                if given:
                    t.name = given
                elif t.kind == "not" and isinstance(t.child, P.TRef):
                    base = f"not_{t.child.name}"
                    t.name = base if base not in taken else fresh(base + "_")
                    taken.add(t.name)
                else:
                    t.name = fresh(t.arg if t.kind == "force" else "inverter" if t.kind == "not" else t.kind)
                name_nodes(t.child)
            elif isinstance(t, P.TRef):
                d = self.decls.get(t.name)
                if d is None:
                    raise self._undefined(t.name, t.loc, "node",
                                          pool=[k for k, v in self.decls.items()
                                                if v[0] in ("check", "env_check", "action", "subtree")])
                if d[0] not in ("check", "env_check", "action", "subtree"):
                    raise _err(f"'{t.name}' is a {d[0]}, not a node", t.loc,
                               "tree leaves are checks, env_checks, actions or subtrees")
                if d[0] != "subtree":
                    if t.name in refs:
                        raise _err(f"node '{t.name}' is used twice (first at {refs[t.name]})", t.loc,
                                   f"declare `subtree NAME = …` to reuse a part of the tree")
                    refs[t.name] = t.loc

        for d in self.ast.decls:
            if isinstance(d, P.TreeDecl):
                name_nodes(d.root)
            elif isinstance(d, P.SubtreeDecl):
                name_nodes(d.root, given=d.name if not isinstance(d.root, P.TRef) else None)

        counts: dict = {}

        def new_id(name):
            counts[name] = counts.get(name, 0) + 1
            nid = name if counts[name] == 1 else f"{name}@{counts[name]}"
            self.node_ids.setdefault(name, []).append(nid)
            self.all_ids.add(nid)
            return nid

        stack = []

        def expand(t, alias=None) -> m.Node:
            if isinstance(t, P.TRef):
                kind, d, _ = self.decls[t.name]
                if kind == "subtree":
                    if t.name in stack:
                        raise _err(f"subtree '{t.name}' contains itself", t.loc,
                                   " -> ".join(stack + [t.name]))
                    stack.append(t.name)
                    node = expand(d.root, alias=t.name)
                    stack.pop()
                    if isinstance(d.root, P.TRef):  # a subtree that is just a leaf: alias its name
                        self.node_ids.setdefault(t.name, []).append(node.id)
                    return node
                nid = new_id(t.name)
                if kind in ("check", "env_check"):
                    cond = self._leaf_check(d)
                    return m.Check(nid, t.name, cond, kind == "env_check", d.loc)
                body = self._leaf_action(d)
                if nid != t.name:
                    body = _rename_stmts(body, t.name, nid)
                return m.Action(nid, t.name, body, d.loc)
            if isinstance(t, P.TComposite):
                memory, policy = False, None
                for word, loc in t.mods:
                    if word == "memory":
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
                nid = new_id(t.name)
                kids = tuple(expand(c) for c in t.children)
                if not kids:
                    raise _err(f"{t.kind} '{t.name}' has no children", t.loc, "add at least one child")
                if t.kind == "sequence":
                    return m.Sequence(nid, t.name, kids, memory, t.loc)
                if t.kind == "selector":
                    return m.Selector(nid, t.name, kids, memory, t.loc)
                return m.Parallel(nid, t.name, kids, policy or "success_on_all", memory, t.loc)
            if isinstance(t, P.TDecorator):
                nid = new_id(t.name)
                child = expand(t.child)
                if t.kind in ("inverter", "not"):
                    return m.Inverter(nid, t.name, child, t.loc)
                if t.kind == "force":
                    src, dst = t.arg.split("_is_")
                    return m.Force(nid, t.name, child, src, dst, t.loc)
                if t.kind == "repeat":
                    n = self._const_int(t.arg, "the repeat count")
                    if n < 1:
                        raise _err(f"repeat count {n} must be at least 1", t.arg.loc,
                                   "write `repeat N child` with N >= 1")
                    return m.Repeat(nid, t.name, child, n, t.loc)
                return m.OneShot(nid, t.name, child, t.loc)
            raise _err("expected a tree node", t.loc)

        return expand(tree.root)

    def _leaf_check(self, d: P.CheckDecl) -> m.Expr:
        if d.name not in self.leaf_cache:
            what = f"env_check '{d.name}'" if d.env else f"check '{d.name}'"
            self.leaf_cache[d.name] = self._bool(d.expr, Ctx(what, env=d.env))
        return self.leaf_cache[d.name]

    def _leaf_action(self, d: P.ActionDecl) -> tuple:
        if d.name not in self.leaf_cache:
            self.leaf_cache[d.name] = self._stmts(d.body, d.name, Ctx(f"action '{d.name}'"), [0])
        return self.leaf_cache[d.name]
