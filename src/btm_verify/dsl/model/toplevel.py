"""The top level of the checked model: specs and the `Model`."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...errors import Location
from ...ltl.formula import Formula
from .exprs import Expr
from .nodes import Action, Node, statements, walk
from .stmts import MonitorStmt, Stmt


@dataclass(frozen=True)
class Spec:
    """kind 'invariant' (`expr` is a bool Expr), 'ltl' or 'ctl' (`formula` is a
    Formula whose atoms are bool Exprs). Specs are evaluated on the state
    before each tick (plus that tick's node statuses, see NodeStatus).
    `lemma`: an invariant declared with `lemma`: proved first, then assumed
    by the specs after it (api.check, docs/language.md)."""

    name: str
    kind: str
    expr: Expr | None = None
    formula: Formula | None = None
    loc: Location | None = field(default=None, compare=False)
    lemma: bool = False


@dataclass
class Model:
    name: str
    file: str
    enums: dict  # name -> EnumType
    variables: dict  # name -> Variable, in declaration order
    tables: dict  # name -> Table
    monitors: dict  # name -> MonitorDecl
    root: Node
    environment: tuple[Stmt, ...] = ()
    prerequisite: Expr | None = None
    specs: dict = field(default_factory=dict)  # name -> Spec
    views: dict = field(default_factory=dict)  # e.g. {'grid': {...}} for terminal pictures

    def nodes(self):
        return list(walk(self.root))

    def statements(self) -> list:
        """Every statement: the actions' in tree order, then the environment's."""
        bodies = [n.body for n in walk(self.root) if isinstance(n, Action)] + [self.environment]
        return [s for body in bodies for s in statements(body)]

    def spec_files(self) -> list:
        """The spec files (dsl/spec_files.py) some of the specs came from, in order."""
        return list(dict.fromkeys(s.loc.file for s in self.specs.values() if s.loc and s.loc.file != self.file))

    def monitors_used(self) -> list:
        """The monitors some monitor statement uses, in order of first use."""
        return list(dict.fromkeys(s.monitor for s in self.statements() if isinstance(s, MonitorStmt)))

    def node(self, node_id: str) -> Node:
        for n in walk(self.root):
            if n.id == node_id:
                return n
        raise KeyError(node_id)

    def without_monitors(self, names) -> "Model":
        """The same model with every statement of the named monitors removed
        (their verdict variables keep their previous stage)."""
        from ..transform import remove_monitors

        return remove_monitors(self, set(names))
