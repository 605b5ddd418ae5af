"""Declarations: BehaVerify constants, enumerations, variables and DEFINEs to .bt."""
from __future__ import annotations

from .exprs import NotConstant, dicts_in


class Declarations:
    """Mixin of Translator: the `const`, `enum`, `blackboard`, `environment`, `define` parts."""

    def constants(self) -> None:
        for c in self.data["constants"]:
            val = c["val"]
            if isinstance(val, float):
                self.fail(c, f"the real constant '{c['name']}'")
            self.consts[c["name"]] = val
            if isinstance(val, bool):
                self.emit(f"const {self.name_of(c['name'])} = {'true' if val else 'false'}")
            elif isinstance(val, int):
                self.emit(f"const {self.name_of(c['name'])} = {val}")
            # string constants (enum members) are inlined where used

    def domain(self, v) -> str:
        """The .bt type of variable `v` (creating its enum when the domain is enumerated)."""
        d = v["domain"]
        if d is None or d.get("true_int") or d.get("true_real") or d == "INT" or d == "REAL":
            self.fail(v, f"the unbounded domain of '{v['name']}'", "give it a range [lo, hi]")
        if d.get("boolean"):
            return "bool"
        if d.get("min_val") is not None:
            return f"{self.text(d['min_val'])}..{self.text(d['max_val'])}"
        vals = self.domain_values(v)
        if all(isinstance(x, str) for x in vals):
            return self.enum_for(v["name"], self.merged_members(vals))
        if all(isinstance(x, int) and not isinstance(x, bool) for x in vals):
            return "{" + ", ".join(str(x) for x in sorted(set(vals))) + "}"
        self.fail(v, f"the mixed domain of '{v['name']}'")

    def domain_values(self, v) -> list:
        vals = []
        for c in v["domain"]["domain_codes"]:
            vals.extend(self.value_or_fail(x) for x in self.expand(c))
        return vals

    def merged_members(self, members: list) -> list:
        """All members of the enumerated domains that share a member with `members`, transitively.

        BehaVerify has one global enumeration: a variable over {'a', 'b'} may be assigned one over
        {'b', 'c'}. .bt enums are disjoint types, so overlapping domains become one enum (the union;
        the values a variable never takes stay unreachable, as BehaVerify's domain check guarantees).
        """
        if getattr(self, "_member_groups", None) is None:
            sets = []
            for v in self.data["variables"]:
                d = v.get("domain") or {}
                if v.get("model_as") != "DEFINE" and d.get("domain_codes"):
                    vals = self.domain_values(v)
                    if vals and all(isinstance(x, str) for x in vals):
                        sets.append(set(vals))
            groups: list = []
            for st in sets:
                joined = [g for g in groups if g & st]
                for g in joined:
                    groups.remove(g)
                    st |= g
                groups.append(st)
            order = {m: i for i, m in enumerate(self.data.get("enumerations") or [])}
            self._member_groups = [sorted(g, key=lambda m: (order.get(m, len(order)), m)) for g in groups]
        for g in self._member_groups:
            if set(members) <= set(g):
                return g
        return list(dict.fromkeys(members))

    def all_names(self) -> set:
        """Every name the model declares (variables, nodes, sub-trees, members): an enum's name avoids them."""
        if getattr(self, "_names", None) is None:
            found = {d["name"] for d in dicts_in(self.data) if isinstance(d.get("name"), str)}
            self._names = found | {m for m in self.data.get("enumerations") or [] if isinstance(m, str)}
        return self._names

    def enum_for(self, var: str, members: list) -> str:
        from .translate import camel

        key = frozenset(members)
        if key not in self.enums:
            name = camel(var)
            taken = self.all_names()
            while name in self.enums.values() or name in taken or name in self.consts:
                name += "T"
            self.enums[key] = name
            self.enum_order.append((name, list(dict.fromkeys(members))))
        self.var_enum[var] = self.enums[key]
        return self.enums[key]

    def initial(self, assign) -> str:
        """` = VALUE` for an initial assign (constant, several values -> any {…}, else an expression)."""
        if assign["case_results"]:
            return " = " + self.assign_expr(assign)
        vals = [x for c in assign["default_result"]["values"] for x in self.expand(c)]
        texts = [self.text(x) for x in vals]
        if len(texts) == 1:
            return " = " + texts[0]
        try:
            [self.value(x) for x in vals]
        except NotConstant:
            self.fail(assign, "an initial value chosen among non-constant expressions")
        return " = any {" + ", ".join(texts) + "}"

    def assign_expr(self, assign) -> str:
        """A deterministic assign{case… result…} as one .bt expression."""
        arms = []
        for cr in assign["case_results"]:
            vals = [self.text(x) for c in cr["values"] for x in self.expand(c)]
            if len(vals) != 1:
                self.fail(cr, "a case with several results (a nondeterministic choice) inside an expression")
            arms.append(f"{self.text(cr['condition'])}: {vals[0]}")
        d = [self.text(x) for c in assign["default_result"]["values"] for x in self.expand(c)]
        if len(d) != 1:
            self.fail(assign, "several results (a nondeterministic choice) inside an expression")
        if not arms:
            return d[0]
        return "case { " + ", ".join(arms + [f"else: {d[0]}"]) + " }"

    def variables(self) -> tuple[list, list, list]:
        """(blackboard lines, environment lines, define lines)."""
        init_of = {}  # (action, local variable) -> that action's initial assign
        owners: dict = {}  # local variable -> the actions that declare it (each has its own copy)
        for a in self.data["action_nodes"]:
            for lv in a["local_variables"]:
                owners.setdefault(lv["_ref"], []).append(a["name"])
            for st in a["init_statements"]:
                init_of[a["name"], st["variable"]["_ref"]] = st
        # outside its actions (a spec) a local names its owner only when there is one (else `x node a`)
        self.locals_of.update({ref: (names[0] if len(names) == 1 else None) for ref, names in owners.items()})
        bb, env, defs = [], [], []
        for v in self.data["variables"]:
            if v.get("model_as") == "NEURAL":
                self.fail(v, f"the neural-network variable '{v['name']}'")
            if v["model_as"] == "DEFINE":
                self.define(v, defs)
                continue
            if v["var_type"] == "local":  # one copy per action that declares it (none: nothing uses it)
                for owner in owners.get(v["name"], []):
                    self.node = owner
                    self.var_decl(v, init_of.get((owner, v["name"]), v), bb)
                self.node = None
                continue
            into = env if v["var_type"] == "env" else bb
            self.var_decl(v, init_of.get(v["name"], v), into)
        return bb, env, defs

    def var_decl(self, v, init_src, into: list) -> None:
        typ = self.domain(v)
        name = self.variable_text_plain(v["name"], v)
        if v.get("array_size") is None:
            into.append(f"{name}: {typ}{self.initial(init_src['assign'])}")
            return
        size = self.int_value(v["array_size"])
        self.arrays[v["name"]] = size
        inits = self.array_initials(v, init_src, size)
        for i in range(size):
            into.append(f"{name}_{i}: {typ}{inits[i]}")

    def array_initials(self, v, src, size: int) -> list:
        if src.get("iterative_assign") or src.get("index_var_name"):
            out = []
            for i in range(size):
                with self.bound(src["index_var_name"], i):
                    out.append(self.initial(self.iterative_choice(src)))
            return out
        if src.get("default_value") is None:
            self.fail(src, f"the initial value of array '{v['name']}'")
        out = [self.initial(src["default_value"])] * size
        for i, assign, loops in self.index_assigns(src["assigns"], v["name"]):
            with self.loops_as(loops):
                out[i] = self.initial(assign)
        return out

    def iterative_choice(self, src):
        for cond in src["iterative_assign_conditionals"]:
            if self.value_or_fail(cond["condition"]):
                return cond["assign"]
        return src["assign"]

    def index_assigns(self, assigns, name) -> list:
        """[(constant index, assign, loop bindings)] of loop_array_index entries, loops expanded."""
        out = []
        for la in assigns:
            if la.get("array_index"):
                ai = la["array_index"]
                idx = ai["index_expr"]
                if len(idx) != 1:
                    self.fail(la, "a multi-dimensional array index")
                out.append((self.int_value(idx[0]), ai["assign"], dict(self.loops)))
                continue
            for val in self.loop_domain(la):
                with self.bound(la["loop_variable"], val):
                    out.extend(self.index_assigns([la["loop_array_index"]], name))
        return out

    def define(self, v, defs: list) -> None:
        name = self.name_of(v["name"])
        if v.get("array_size") is not None:
            if v.get("static") != "static":
                self.fail(v, f"the non-static DEFINE array '{v['name']}'")
            size = self.int_value(v["array_size"])
            texts, values = [], []
            for i in range(size):
                with self.bound(v["index_var_name"], i):
                    assign = self.iterative_choice(v)
                    texts.append(self.assign_expr(assign))
                    try:
                        values.append(self.value(assign["default_result"]["values"][0])
                                      if not assign["case_results"] else None)
                    except NotConstant:
                        values.append(None)
            self.static[v["name"]] = texts
            if all(x is not None for x in values):
                self.static_values[v["name"]] = values
            return
        defs.append(f"define {name} = {self.assign_expr(v['assign'])}")
