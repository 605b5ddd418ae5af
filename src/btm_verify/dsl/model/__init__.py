"""The checked model: what the DSL means, with every name resolved and every type known.

The checker (dsl/check/) builds a `Model` from the parse tree. Everything
below reads only this package: the lowering to the IR (ir/lower/), the
independent interpreter (interp/), the runtime generators (runtime/).

Conventions
-----------
* Constants, `define`s, `case` and `clamp` are gone: constants are `Lit`s,
  defines are substituted at their use sites, `case` is nested `Ite`, and
  `clamp(e, lo, hi)` is `min(max(e, lo), hi)`.
* Values: ints are `int`, booleans `bool`, enum members and statuses `str`.
* Every `Expr` carries its `type` and, where it came from the file, `loc`.
* Variable reads (`Var`) inside a tick mean "the latest stage": the value
  written by the last statement that ran before this read in this tick, or
  the pre-tick value if none (docs/interpreter.md, tick semantics).

Tick semantics (one step of the transition system)
--------------------------------------------------
1. If `model.prerequisite` is not None and is false, the tree is not ticked
   (no node is active, no statement runs).
2. Otherwise the root is ticked once: node statuses follow `Node` docstrings.
3. Then the `environment` statements run (they can read the tick's stages).
4. The final stage of every variable is its value in the next state.
Memory of nodes (`memory` composites, Repeat, Retry, Timeout, OneShot) is in `NodeMemory`.

The package re-exports every name, so `from btm_verify.dsl import model` and
`model.X` work as before; the parts: `types`, `exprs`, `decls`, `stmts`, `nodes`, `toplevel`.
"""
from __future__ import annotations  # noqa: F401

from dataclasses import dataclass, field  # noqa: F401 (model.X as before)
from typing import Union  # noqa: F401 (model.X as before)
from ...errors import Location  # noqa: F401 (model.X as before)
from ...ltl.formula import Formula  # noqa: F401 (model.X as before)
from ...semantics import TICK_STATUSES, VERDICTS, ExprVisitor  # noqa: F401 (model.X as before)
from .types import (  # noqa: F401
    IntType,
    BoolType,
    EnumType,
    TupleType,
    Type,
    STATUS,
    VERDICT,
    BOOL,
)
from .exprs import (  # noqa: F401
    Expr,
    Lit,
    Var,
    Unary,
    Binary,
    Ite,
    InSet,
    Stage,
    TableCall,
    NodeStatus,
    VariablesRead,
    variables_read,
    subexpressions,
)
from .decls import (  # noqa: F401
    Variable,
    Table,
    MonitorDecl,
)
from .stmts import (  # noqa: F401
    Stmt,
    Assign,
    Choose,
    ChooseExpr,
    If,
    MonitorStmt,
    Return,
)
from .nodes import (  # noqa: F401
    Node,
    Check,
    Action,
    Sequence,
    Selector,
    Parallel,
    Inverter,
    Force,
    Repeat,
    OneShot,
    Retry,
    Timeout,
    EternalGuard,
    BtNode,
    COMPOSITES,
    DECORATORS,
    children,
    walk,
    statements,
    NodeMemory,
)
from .toplevel import (  # noqa: F401
    Spec,
    Model,
)

__all__ = [
    'dataclass',
    'field',
    'Union',
    'Location',
    'Formula',
    'TICK_STATUSES',
    'VERDICTS',
    'ExprVisitor',
    'IntType',
    'BoolType',
    'EnumType',
    'TupleType',
    'Type',
    'STATUS',
    'VERDICT',
    'BOOL',
    'Expr',
    'Lit',
    'Var',
    'Unary',
    'Binary',
    'Ite',
    'InSet',
    'Stage',
    'TableCall',
    'NodeStatus',
    'VariablesRead',
    'variables_read',
    'subexpressions',
    'Variable',
    'Table',
    'MonitorDecl',
    'Stmt',
    'Assign',
    'Choose',
    'ChooseExpr',
    'If',
    'MonitorStmt',
    'Return',
    'Node',
    'Check',
    'Action',
    'Sequence',
    'Selector',
    'Parallel',
    'Inverter',
    'Force',
    'Repeat',
    'OneShot',
    'Retry',
    'Timeout',
    'EternalGuard',
    'BtNode',
    'COMPOSITES',
    'DECORATORS',
    'children',
    'walk',
    'statements',
    'NodeMemory',
    'Spec',
    'Model',
]
