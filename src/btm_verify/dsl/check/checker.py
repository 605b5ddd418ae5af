"""The checker: declarations in order, then the checked `Model`."""
from __future__ import annotations

from pathlib import Path

from ...errors import Location
from .. import ast_nodes as P
from .. import model as m
from .common import Ctx, _err
from .exprs import Expressions
from .formulas import Formulas
from .scopes import Scopes
from .sets import Sets
from .statements import Statements
from .tables import Tables
from .tree import Tree


class Checker(Scopes, Sets, Expressions, Tables, Formulas, Statements, Tree):
    """One checker run over one `ModelAst`; the parts are mixins sharing the
    state that `Scopes.__init__` sets up."""

    def run(self) -> m.Model:
        ast = self.ast
        specs_ast, views_ast, trees, subtrees = [], [], [], {}
        updates, prereqs = [], []
        for d in ast.decls:
            if isinstance(d, P.ConstDecl):
                self._declare(d.name, "constant", d, d.loc)
            elif isinstance(d, P.EnumDecl):
                self._declare(d.name, "enum", d, d.loc)
                for mem, loc in d.members:
                    self._declare(mem, "enum member", d, loc)
            elif isinstance(d, P.VarDecl):
                self._declare(d.name, "environment variable" if d.env else "blackboard variable", d, d.loc)
            elif isinstance(d, P.DefineDecl):
                self._declare(d.name, "define", d, d.loc)
            elif isinstance(d, P.TableDecl):
                self._declare(d.name, "table", d, d.loc)
            elif isinstance(d, (P.MonitorLtl, P.MonitorNever)):
                self._declare(d.name, "monitor", d, d.loc)
            elif isinstance(d, P.CheckDecl):
                self._declare(d.name, "env_check" if d.env else "check", d, d.loc)
            elif isinstance(d, P.ActionDecl):
                self._declare(d.name, "action", d, d.loc)
            elif isinstance(d, P.SubtreeDecl):
                self._declare(d.name, "subtree", d, d.loc)
                subtrees[d.name] = d
            elif isinstance(d, P.TreeDecl):
                trees.append(d)
            elif isinstance(d, P.SpecDecl):
                specs_ast.append(d)
            elif isinstance(d, P.ViewDecl):
                views_ast.append(d)
            elif isinstance(d, P.UpdateDecl):
                updates.append(d)
            elif isinstance(d, P.PrereqDecl):
                prereqs.append(d)
        # enums (members are global)
        for d in ast.decls:
            if isinstance(d, P.EnumDecl):
                t = m.EnumType(d.name, tuple(mem for mem, _ in d.members))
                self.enums[d.name] = t
                for mem, _ in d.members:
                    self.members[mem] = t
        for d in ast.decls:
            if isinstance(d, P.ConstDecl):
                self._const(d.name, d.loc)
        for d in ast.decls:
            if isinstance(d, P.VarDecl):
                self.variables[d.name] = self._variable(d)
        for d in ast.decls:
            if isinstance(d, P.TableDecl):
                self.tables[d.name] = self._table(d)
        for d in ast.decls:
            if isinstance(d, (P.MonitorLtl, P.MonitorNever)):
                self.monitors[d.name] = self._monitor(d)
        if len(updates) > 1:
            raise _err("a second `update` block", updates[1].loc, "merge it into the first one")
        if len(prereqs) > 1:
            raise _err("a second `prerequisite`", prereqs[1].loc, "combine the conditions with `and`")
        if not trees:
            raise _err("the model has no `tree`", Location(self.file, 1, 1),
                       "add `tree sequence { … }` naming the root of the behavior tree")
        if len(trees) > 1:
            raise _err("a second `tree`", trees[1].loc, "a model has one root; use `subtree` for parts")
        root = self._tree(trees[0], subtrees)
        environment = ()
        if updates:
            environment = self._stmts(updates[0].body, "environment", Ctx("the environment update"), [0])
        prerequisite = None
        if prereqs:
            prerequisite = self._bool(prereqs[0].expr, Ctx("the prerequisite"))
        # unused monitors
        for name, decl in self.monitors.items():
            if name not in self.monitor_used:
                raise _err(f"monitor '{name}' is never used", decl.loc,
                           f"add `v := test {name}` or `v := commit {name}` to an action, or remove it")
        # defines once (errors in unused defines), permissive context
        for d in ast.decls:
            if isinstance(d, P.DefineDecl):
                self._expr(P.Name(d.name, d.loc), Ctx("a define", status=True))
        specs = {}
        for s in specs_ast:
            if s.name in specs:
                raise _err(f"spec '{s.name}' is already declared at {specs[s.name].loc}", s.loc,
                           "rename one of them")
            specs[s.name] = self._spec(s)
        views = {}
        for v in views_ast:
            if v.name in views:
                raise _err(f"view '{v.name}' is declared twice", v.loc, "merge the two blocks")
            views[v.name] = self._view(v)
        name = ast.header.name if ast.header else Path(self.file).stem
        user_enums = {k: v for k, v in self.enums.items() if k not in ("Status", "Verdict")}
        return m.Model(name=name, file=self.file, enums=user_enums, variables=self.variables,
                       tables=self.tables, monitors=self.monitors, root=root,
                       environment=environment, prerequisite=prerequisite, specs=specs, views=views)


def check(ast: P.ModelAst, file: str, base_dir: Path) -> m.Model:
    """Check a parsed model and build the `Model`."""
    return Checker(ast, file, base_dir).run()
