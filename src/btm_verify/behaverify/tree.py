"""The tree, sub-trees, tick prerequisite and specifications of a BehaVerify model to .bt."""
from __future__ import annotations

from collections import Counter

from .exprs import dicts_in
from .leaves import DUMMY

SPEC_KIND = {"INVARSPEC": "invariant", "LTLSPEC": "ltl", "CTLSPEC": "ctl"}
X_IS_Y = {"success", "failure", "running"}


class Trees:
    """Mixin of Translator: `subtree`, `tree`, `prerequisite`, `spec`."""

    def leaf_uses(self) -> None:
        """Which leaves become templates: leaves with arguments, used twice, or renamed."""
        uses, real = Counter(), Counter()
        plain = set()  # leaves with a use that keeps the leaf's own name (then the template is renamed)

        def walk(n):
            kind = n["_"]
            if kind == "leaf_node":
                uses[n["leaf"]["_ref"]] += 1
                real[n["leaf"]["_ref"]] += 1
                if not n.get("name") or n["name"] == n["leaf"]["_ref"]:
                    plain.add(n["leaf"]["_ref"])
                if n.get("name") and n["name"] != n["leaf"]["_ref"]:
                    uses[n["leaf"]["_ref"]] += 1
            for c in n.get("children") or []:
                walk(c)
            if n.get("child"):
                walk(n["child"])
            if kind == "sub_tree_reference":
                pass

        walk(self.data["root"])
        for st in self.data["sub_trees"]:
            walk(st["sub_root"])
        self.templates = {name for name, k in uses.items() if k > 1}
        taken = self.all_names()
        for name in sorted(self.templates & plain):
            alias = f"{name}_leaf"
            while alias in taken:
                alias += "_"
            self.template_alias[name] = alias
        for a in self.data["action_nodes"]:
            if a["local_variables"] and real[a["name"]] > 1:
                self.fail(a, f"local variables of action '{a['name']}', which the tree uses more than once "
                          "(BehaVerify keeps one copy per use)", "use one action per use")

    def node_text(self, n, depth: int) -> list:
        pad = "  " * depth
        kind = n["_"]
        if kind == "leaf_node":
            return [pad + self.leaf_text(n)]
        if kind == "sub_tree_reference":
            return [pad + self.name_of(n["sub_root"]["_ref"])]
        name = self.name_of(n["name"])
        if kind == "composite_node":
            return self.composite_text(n, name, pad, depth)
        head = self.decorator_head(n, name)
        return [pad + head + " {", *self.node_text(n["child"], depth + 1), pad + "}"]

    def composite_text(self, n, name, pad, depth) -> list:
        mods = []
        if n["node_type"] == "parallel":
            mods.append(n["parallel_policy"])
        if n.get("memory") == "with_true_memory":
            self.fail(n, "with_true_memory", "use with_partial_memory (= .bt `memory`)")
        if n.get("memory") == "with_partial_memory":
            mods.append("memory")
        head = " ".join([n["node_type"], name, *mods])
        lines = [pad + head + " {"]
        for c in n["children"]:
            lines += self.node_text(c, depth + 1)
        return lines + [pad + "}"]

    def decorator_head(self, n, name) -> str:
        t = n["node_type"]
        if t == "inverter":
            return f"inverter {name}"
        if t == "repeat":
            return f"repeat {name} {n['repeat']}"
        if t == "one_shot":
            return f"one_shot {name} {n['one_shot']}"
        x, y = n["x"], n["y"]
        if x == y:
            self.fail(n, f"the decorator {x}_is_{y} (it changes nothing)", "remove it")
        return f"{x}_is_{y} {name}"

    def leaf_text(self, n) -> str:
        leaf = n["leaf"]["_ref"]
        node = n.get("name") or leaf
        self.tree_writes(leaf, node)
        if leaf not in self.templates:
            return self.name_of(leaf)
        self.instance_count[leaf] += 1
        if not n.get("name"):
            node = leaf if self.instance_count[leaf] == 1 else f"{leaf}_{self.instance_count[leaf]}"
        args = [self.text(a) for a in n["arguments"]] or ["0"]
        return f"{self.name_of(node)} = {self.template_name(leaf)}({', '.join(args)})"

    def tree_writes(self, leaf, node) -> None:
        for var in self.action_writes.get(leaf, []):
            self.writes.append((var, node))

    def tree_decls(self) -> None:
        for st in self.data["sub_trees"]:
            body = self.node_text(st["sub_root"], 1)
            body[0] = body[0].lstrip()
            self.emit(f"subtree {self.name_of(st['name'])} = " + body[0])
            for line in body[1:]:
                self.emit(line)
        body = self.node_text(self.data["root"], 0)
        self.emit("tree " + body[0])
        for line in body[1:]:
            self.emit(line)

    def prerequisite(self) -> None:
        cond = self.data["tick_condition"]
        try:
            if self.value(cond) is True:
                return
        except Exception:  # not constant
            pass
        text = self.text(cond)
        if self.data["update"]:
            # BehaVerify freezes the environment when the prerequisite was false *before* the tick. If the
            # tree writes none of its variables, it reads the same after the tree; else a marker records
            # that the tree was ticked (tick_marker).
            if self.reads_of(cond) & set(self.written_by_tree()):
                self.tick_marker = self.fresh_names("bv_ticked", "bv_mark_tick", "bv_tick")
                self.freeze_update = self.tick_marker[0]
            else:
                self.freeze_update = text
        self.emit(f"prerequisite {text}")

    def fresh_names(self, *names) -> tuple:
        """`names`, each with `_` added until no BehaVerify name has it."""
        taken = self.all_names() | self.reserved
        out = []
        for n in names:
            while n in taken:
                n += "_"
            out.append(n)
        return tuple(out)

    def mark_ticks(self, env: list, leaves: list, tree: list) -> None:
        """The tick marker: an environment flag set by a first leaf of a sequence around the root and
        cleared by the update (leaves.update_block), so the update can run only in ticked ticks."""
        flag, mark, seq = self.tick_marker
        env.append(f"{flag}: bool = false  # true only during a tick in which the tree ran")
        leaves += [f"action {mark} {{", f"  {flag} := true", "  return success", "}"]
        tree[:] = [f"tree sequence {seq} {{", f"  {mark}", "  " + tree[0][len("tree "):],
                   *("  " + line for line in tree[1:]), "}"]

    def written_by_tree(self) -> list:
        return [v for v, _node in self.writes]

    def reads_of(self, cs) -> set:
        atoms = (d.get("atom") for d in dicts_in(cs))
        return {a["reference"] for a in atoms if isinstance(a, dict) and a.get("reference") in self.vars}

    def specs(self) -> None:
        self.in_spec = True
        for k, s in enumerate(self.data["specifications"], 1):
            at = s.get("_at") or [0, 0]
            text = self.text(s["code_statement"])
            self.emit(f"spec spec_{k} = {SPEC_KIND[s['spec_type']]} {text}   # {self.file_name}:{at[0]}")
        self.in_spec = False


__all__ = ["Trees", "DUMMY"]
