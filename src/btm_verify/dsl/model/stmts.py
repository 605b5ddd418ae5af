"""Statements of the checked model (action bodies and the environment)."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...errors import Location
from .exprs import Expr


@dataclass(frozen=True)
class Stmt:
    """Base of statements. `id` is unique in the model, e.g. 'guard#2'."""


@dataclass(frozen=True)
class Assign(Stmt):
    id: str
    var: str
    expr: Expr
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Choose(Stmt):
    """`var := any {values}` — a nondeterministic choice, one fresh choice per tick.
    `choice` names the choice (unique in the model); the interpreter and the
    trace get its value from outside (environment/choices). `values` is a
    sequence in the domain's order: a lazy `range` for an interval of
    integers (`x := any` over 0..N), else a tuple."""

    id: str
    var: str
    values: tuple  # or a range
    choice: str
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class ChooseExpr(Stmt):
    """`var := any {e1, e2, …}` with expressions: a nondeterministic choice of
    one option, fresh each tick. The choice `choice` takes an index
    0..len(options)-1 (from outside, as for `Choose`); the value written is
    that option evaluated on the current stages."""

    id: str
    var: str
    options: tuple[Expr, ...]
    choice: str
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class If(Stmt):
    id: str
    cond: Expr
    then: tuple[Stmt, ...]
    other: tuple[Stmt, ...]
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class MonitorStmt(Stmt):
    """`var := test M [policy]` / `var := commit M [policy]`.

    The monitor reads its atoms on the current stages and takes one step:
    the verdict of the state it reaches is written to `var` (type Verdict).
    `test` leaves the monitor's state unchanged; `commit` keeps the new state.
    Reset policy, applied after a commit: `reset` — back to the initial
    state when the verdict is safe or unsafe; `reset_on_failure` — back to the
    initial state when unsafe; `no_reset` — never. `test` ignores the policy.
    A statement whose monitor is disabled (`--without-monitor`) is removed
    by `Model.without_monitors`; its variable keeps its previous stage."""

    id: str
    var: str
    monitor: str
    mode: str  # 'test' | 'commit'
    reset: str  # 'reset' | 'reset_on_failure' | 'no_reset'
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Return(Stmt):
    """Decides the action's status (an Expr of type STATUS) from the stages at
    this point. Statements after it still run in the same tick."""

    id: str
    status: Expr
    loc: Location | None = field(default=None, compare=False)
