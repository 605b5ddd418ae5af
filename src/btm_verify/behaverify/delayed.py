"""BehaVerify's delayed (not `instant`) write_environment statements, written in place when exact.

BehaVerify applies a delayed environment write at the end of the tick, before
the environment update: one stage per write, in tree order, each taken only
if its node ran (`x_stage_1 := go_right.active ? min(7, x_stage_0 + 1) : x_stage_0`).
Written in place instead (at the node, as an instant write), the result is the
same exactly when nothing ticked after the writer observes the difference: no
leaf later in tree order reads or writes the target (other than with its own
delayed writes, which chain in the same order), and none writes a variable the
delayed expression reads. `check_delayed` verifies that on the translated tree
and otherwise stops with a located error.
"""
from __future__ import annotations


def refs(obj, out: set | None = None) -> set:
    """Every variable name that BehaVerify's JSON `obj` refers to."""
    out = set() if out is None else out
    if isinstance(obj, dict):
        if obj.get("_") == "variable" and obj.get("_ref"):  # a statement's target
            out.add(obj["_ref"])
        if obj.get("_") == "constant_or_reference" and isinstance(obj.get("reference"), str):
            out.add(obj["reference"])  # a name read in an expression (variable, constant or loop variable)
        for k, v in obj.items():
            if k not in ("_", "_at", "_ref"):
                refs(v, out)
    elif isinstance(obj, list):
        for v in obj:
            refs(v, out)
    return out


class Delayed:
    """Mixin of Translator: records delayed writes and the leaves' footprints, then checks them."""

    def delayed_init(self) -> None:
        self.delayed: dict = {}     # action -> [(target, refs of the expression, statement)]

    def note_delayed(self, action: str, vs) -> None:
        target = vs["variable"]["_ref"]
        used = refs(vs.get("assign")) | refs(vs.get("assigns"))
        self.delayed.setdefault(action, []).append((target, self._closure(used), vs))

    def _closure(self, names: set) -> set:
        """`names` with the variables of the DEFINEs among them, transitively."""
        out, todo = set(), list(names)
        while todo:
            n = todo.pop()
            if n in out:
                continue
            out.add(n)
            v = self.vars.get(n)
            if v is not None and v.get("model_as") == "DEFINE":
                todo += refs(v.get("assign")) | refs(v.get("assigns"))
        return out

    def _footprint(self, leaf: str) -> tuple[set, set]:
        """(variables the leaf touches outside its delayed writes, variables it writes at all)."""
        node = self.leaf_json.get(leaf)
        if node is None:
            return set(), set()
        own = {id(vs) for _t, _u, vs in self.delayed.get(leaf, [])}

        def walk(obj, acc):
            if isinstance(obj, dict):
                if id(obj) in own:
                    return
                if obj.get("_") == "variable" and obj.get("_ref"):
                    acc.add(obj["_ref"])
                if obj.get("_") == "constant_or_reference" and isinstance(obj.get("reference"), str):
                    acc.add(obj["reference"])
                for k, v in obj.items():
                    if k not in ("_", "_at", "_ref"):
                        walk(v, acc)
            elif isinstance(obj, list):
                for v in obj:
                    walk(v, acc)

        touched: set = set()
        for key in ("condition", "pre_update_statements", "return_statement", "post_update_statements"):
            walk(node.get(key), touched)
        writes = set(self.action_writes.get(leaf, [])) | {t for t, _u, _vs in self.delayed.get(leaf, [])}
        return self._closure(touched), writes

    def tick_order(self, n) -> list:
        """The leaf names under BehaVerify node `n` in tick (tree) order, sub-trees inserted."""
        if n.get("leaf"):
            return [n["leaf"]["_ref"]]
        if n.get("sub_root") is not None and n["_"] == "sub_tree_reference":
            sub = next(t for t in self.data["sub_trees"] if t["name"] == n["sub_root"]["_ref"])
            return self.tick_order(sub["sub_root"])
        if n.get("child") is not None:
            return self.tick_order(n["child"])
        return [x for c in n.get("children") or [] for x in self.tick_order(c)]

    def check_delayed(self) -> None:
        if not self.delayed:
            return
        self.leaf_order = self.tick_order(self.data["root"])
        self.leaf_json = {x["name"]: x for key in ("check_nodes", "environment_checks", "action_nodes")
                          for x in self.data[key]}
        for i, leaf in enumerate(self.leaf_order):
            for target, used, vs in self.delayed.get(leaf, []):
                for later in self.leaf_order[i + 1:]:
                    touched, writes = self._footprint(later)
                    clash = ({target} & touched) or (writes & (used - {target}))
                    if clash:
                        self.fail(vs, f"a delayed write_environment of '{target}' that '{later}', ticked "
                                      f"later in the tick, would see too early (it uses '{sorted(clash)[0]}')",
                                  "mark the statement instant if the write should take effect at once")
