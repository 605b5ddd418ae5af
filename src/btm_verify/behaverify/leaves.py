"""Leaves: BehaVerify checks, environment checks and actions (with their statements) to .bt."""
from __future__ import annotations

DUMMY = "bv_unused"  # the parameter of a template made only so that a leaf can be used twice


class Leaves:
    """Mixin of Translator: `check`, `env_check`, `action` and the `update` block."""

    def leaf_decls(self) -> None:
        for c in self.data["check_nodes"]:
            self.check_decl(c, "check")
        for c in self.data["environment_checks"]:
            self.check_decl(c, "env_check")
        for a in self.data["action_nodes"]:
            self.action_decl(a)

    def template_name(self, leaf: str) -> str:
        """The .bt name of leaf `leaf`'s declaration (a template whose instance takes the leaf's name is renamed)."""
        return self.name_of(self.template_alias.get(leaf, leaf))

    def params(self, leaf) -> str:
        if leaf["arguments"]:
            return "(" + ", ".join(self.name_of(a["argument_name"]) for a in leaf["arguments"]) + ")"
        return f"({DUMMY})" if leaf["name"] in self.templates else ""

    def check_decl(self, c, kind: str) -> None:
        self.node = c["name"]
        self.emit(f"{kind} {self.template_name(c['name'])}{self.params(c)} = {self.text(c['condition'])}")
        self.node = None

    def action_decl(self, a) -> None:
        self.node = a["name"]
        self.current_writes = []
        self.emit(f"action {self.template_name(a['name'])}{self.params(a)} {{")
        body = []
        for st in a["pre_update_statements"]:
            body += self.statement(st)
        body += self.return_lines(a["return_statement"])
        for st in a["post_update_statements"]:
            body += self.statement(st)
        for line in body:
            self.emit("  " + line)
        self.emit("}")
        self.action_writes[a["name"]] = self.current_writes
        self.node = None

    def return_lines(self, r) -> list:
        default = r["default_result"]["status"]
        if not r["case_results"]:
            return [f"return {default}"]
        arms = [f"{self.text(c['condition'])}: {c['status']}" for c in r["case_results"]]
        return ["return case { " + ", ".join(arms + [f"else: {default}"]) + " }"]

    def statement(self, st) -> list:
        if st.get("variable_statement"):
            return self.var_statement(st["variable_statement"])
        if st.get("read_statement"):
            return self.read_statement(st["read_statement"])
        if st.get("write_statement"):
            return self.write_statement(st["write_statement"])
        self.fail(st, "a BehaVerify monitor statement", "use a .bt `monitor` with `test`/`commit`")

    def read_statement(self, rs) -> list:
        """`read_environment`: its statements under its condition. With a `condition_variable` cv
        (BehaVerify: cv := cond, or any of true/false when cond holds with `non_determinism`, else false;
        then the statements run iff cv) the flag is written first and guards the statements."""
        body = []
        for vs in rs["variable_statements"]:
            body += self.var_statement(vs)
        cv = rs.get("condition_variable")
        if cv:
            return self.flagged_read(rs, cv["_ref"], body)
        try:
            if self.value(rs["condition"]) is True:
                return body
        except Exception:  # not a constant: a guarded read
            pass
        return [f"if {self.text(rs['condition'])} {{"] + ["  " + b for b in body] + ["}"]

    def flagged_read(self, rs, ref, body) -> list:
        if ref in self.arrays:
            self.fail(rs, f"read_environment's condition_variable '{ref}', an array",
                      "use a boolean variable that is not an array as the condition variable")
        flag = self.variable_text_plain(ref, rs)
        self.current_writes.append(ref)
        chosen = "any {true, false}" if rs.get("non_determinism") == "non_determinism" else "true"
        try:
            always = self.value(rs["condition"]) is True
        except Exception:  # not a constant
            always = False
        if always:
            lines = [f"{flag} := {chosen}"]
        elif chosen == "true":
            lines = [f"{flag} := {self.text(rs['condition'])}"]
        else:
            lines = [f"if {self.text(rs['condition'])} {{", f"  {flag} := {chosen}", "} else {",
                     f"  {flag} := false", "}"]
        return lines + [f"if {flag} {{"] + ["  " + b for b in body] + ["}"]

    def write_statement(self, ws) -> list:
        body = []
        for vs in ws["update"]:
            if not vs.get("instant"):  # written in place when that is exact (delayed.py checks it)
                self.note_delayed(self.node, vs)
            body += self.var_statement(vs)
        return body

    def var_statement(self, vs) -> list:
        ref = vs["variable"]["_ref"]
        if vs.get("iterative_assign"):
            self.fail(vs, "an iterative_assign statement")
        if ref in self.arrays:
            lines = []
            for i, assign, loops in self.index_assigns(vs["assigns"], ref):
                with self.loops_as(loops):
                    lines += self.assign_lines(f"{self.variable_text_plain(ref, vs)}_{i}", assign)
            self.current_writes.append(ref)
            return lines
        if not vs.get("assign"):
            self.fail(vs, f"an indexed write to '{ref}', which is not an array")
        self.current_writes.append(ref)
        return self.assign_lines(self.variable_text_plain(ref, vs), vs["assign"])

    def assign_lines(self, target: str, assign) -> list:
        """`x := e`, `x := any {…}` for several results, an if-chain when a case has several."""
        def rhs(values):
            vals = [self.text(x) for c in values for x in self.expand(c)]
            return vals[0] if len(vals) == 1 else "any {" + ", ".join(vals) + "}"

        multi = any(len(self.expand(c)) > 1 or len(cr["values"]) > 1
                    for cr in [*assign["case_results"], assign["default_result"]] for c in cr["values"])
        if not multi:
            return [f"{target} := {self.assign_expr(assign)}"]
        if not assign["case_results"]:
            return [f"{target} := {rhs(assign['default_result']['values'])}"]
        lines = []
        for k, cr in enumerate(assign["case_results"]):
            lines.append(f"{'if' if k == 0 else '} else if'} {self.text(cr['condition'])} {{")
            lines.append(f"  {target} := {rhs(cr['values'])}")
        lines += ["} else {", f"  {target} := {rhs(assign['default_result']['values'])}", "}"]
        return lines

    def update_block(self) -> None:
        self.node = None
        self.current_writes = []
        body = []
        for vs in self.data["update"]:
            if vs.get("instant"):
                self.fail(vs, "an `instant` environment update (BehaVerify runs it before the tick)")
            body += self.var_statement(vs)
        self.update_writes = self.current_writes
        if body and getattr(self, "freeze_update", None):
            body = [f"if {self.freeze_update} {{", *("  " + b for b in body), "}"]
            if getattr(self, "tick_marker", None):
                body.append(f"{self.tick_marker[0]} := false")
        if body:
            self.emit("update {")
            for line in body:
                self.emit("  " + line)
            self.emit("}")
