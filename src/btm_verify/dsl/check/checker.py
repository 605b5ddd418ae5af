"""The checker: declarations in order, then the checked `Model`."""
from __future__ import annotations

from pathlib import Path

from ...errors import Location
from .. import ast_nodes as P
from .. import model as m
from .common import Ctx, _err
from .conditionals import Conditionals
from .enums import Enums
from .exprs import Expressions
from .choose_exprs import ChooseExprs
from .formulas import Formulas
from .initial import Initial
from .narrowing import Narrowing
from .scopes import Scopes
from .sets import Sets
from .stages import Stages
from .statements import Statements
from .tables import Tables
from .tree import Tree


class Checker(Scopes, Narrowing, Sets, Expressions, Conditionals, Tables, Formulas, Statements, Tree,
              Stages, Enums, Initial, ChooseExprs):
    """One checker run over one `ModelAst`; the parts are mixins sharing the
    state that `Scopes.__init__` sets up."""

    def run(self) -> m.Model:
        """The checked Model; the steps are those listed in the package docstring."""
        parts = self._collect()
        self._declarations()
        root, environment, prerequisite = self._behaviour(parts)
        specs, views = self._specs_and_views(parts)
        ast = self.ast
        name = ast.header.name if ast.header else Path(self.file).stem
        user_enums = {k: v for k, v in self.enums.items() if k not in ("Status", "Verdict")}
        return m.Model(name=name, file=self.file, enums=user_enums, variables=self.variables,
                       tables=self.tables, monitors=self.monitors, root=root,
                       environment=environment, prerequisite=prerequisite, specs=specs, views=views)

    def _collect(self) -> dict:
        """Declare every name (duplicates are errors); sort the rest by kind."""
        parts: dict = {"tree": [], "spec": [], "view": [], "update": [], "prerequisite": [], "subtree": {}}
        for d in self.ast.decls:
            if isinstance(d, P.EnumDecl):
                self._declare(d.name, "enum", d, d.loc)
                self._declare_members(d)  # enums.py: members are scoped per enum
            elif isinstance(d, P.VarDecl):
                self._declare(d.name, "environment variable" if d.env else "blackboard variable", d, d.loc)
            elif isinstance(d, P.CheckDecl):
                self._declare(d.name, "env_check" if d.env else "check", d, d.loc)
            elif isinstance(d, P.SubtreeDecl):
                self._declare(d.name, "subtree", d, d.loc)
                parts["subtree"][d.name] = d
            elif type(d) in _DECL_KINDS:
                self._declare(d.name, _DECL_KINDS[type(d)], d, d.loc)
            elif type(d) in _PART_KINDS:
                parts[_PART_KINDS[type(d)]].append(d)
        return parts

    def _declarations(self) -> None:
        """Enums (members are global), constants, variables, tables, monitors."""
        decls = self.ast.decls
        for d in decls:
            if isinstance(d, P.EnumDecl):
                t = m.EnumType(d.name, tuple(mem for mem, _ in d.members))
                self.enums[d.name] = t
                self._enum_members(t)
        for d in decls:
            if isinstance(d, P.ConstDecl):
                self._const(d.name, d.loc)
        self._declare_variables(decls)  # initial.py: initial values may read variables
        for d in decls:
            if isinstance(d, P.TableDecl):
                self.tables[d.name] = self._table(d)
        for d in decls:
            if isinstance(d, (P.MonitorLtl, P.MonitorNever)):
                self.monitors[d.name] = self._monitor(d)

    def _behaviour(self, parts: dict):
        """(root node, environment statements, prerequisite) after checking that
        there is one tree, at most one update and prerequisite, no unused monitor."""
        updates, prereqs, trees = parts["update"], parts["prerequisite"], parts["tree"]
        if len(updates) > 1:
            raise _err("a second `update` block", updates[1].loc, "merge it into the first one")
        if len(prereqs) > 1:
            raise _err("a second `prerequisite`", prereqs[1].loc, "combine the conditions with `and`")
        if not trees:
            raise _err("the model has no `tree`", Location(self.file, 1, 1),
                       "add `tree sequence { … }` naming the root of the behavior tree")
        if len(trees) > 1:
            raise _err("a second `tree`", trees[1].loc, "a model has one root; use `subtree` for parts")
        root = self._tree(trees[0], parts["subtree"])
        environment = ()
        if updates:
            environment = self._body(updates[0].body, "environment", Ctx("the environment update"))
        prerequisite = None
        if prereqs:
            prerequisite = self._bool(prereqs[0].expr, Ctx("the prerequisite"))
        for name, decl in self.monitors.items():
            if name not in self.monitor_used:
                raise _err(f"monitor '{name}' is never used", decl.loc,
                           f"add `v := test {name}` or `v := commit {name}` to an action, or remove it")
        # defines once (errors in unused defines), permissive context
        for d in self.ast.decls:
            if isinstance(d, P.DefineDecl):
                self._expr(P.Name(d.name, d.loc), Ctx("a define", status=True, stages=True))
        return root, environment, prerequisite

    def _specs_and_views(self, parts: dict):
        specs: dict = {}
        for s in parts["spec"]:
            if s.name in specs:
                word = "lemma" if s.kind == "lemma" else "spec"  # one namespace for both
                raise _err(f"{word} '{s.name}' is already declared at {specs[s.name].loc}", s.loc,
                           "rename one of them")
            specs[s.name] = self._spec(s)
        views: dict = {}
        for v in parts["view"]:
            if v.name in views:
                raise _err(f"view '{v.name}' is declared twice", v.loc, "merge the two blocks")
            views[v.name] = self._view(v)
        return specs, views


# declarations whose name has one kind word, and the parts that declare no name
_DECL_KINDS = {P.ConstDecl: "constant", P.DefineDecl: "define", P.TableDecl: "table",
               P.MonitorLtl: "monitor", P.MonitorNever: "monitor", P.ActionDecl: "action"}
_PART_KINDS = {P.TreeDecl: "tree", P.SpecDecl: "spec", P.ViewDecl: "view", P.UpdateDecl: "update",
               P.PrereqDecl: "prerequisite"}

def check(ast: P.ModelAst, file: str, base_dir: Path) -> m.Model:
    """Check a parsed model and build the `Model`."""
    return Checker(ast, file, base_dir).run()
