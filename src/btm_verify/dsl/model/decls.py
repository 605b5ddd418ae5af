"""Declarations of the checked model: variables, tables, monitors."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from ...errors import Location
from ...ltl.formula import Formula
from .exprs import Expr
from .types import Type


@dataclass(frozen=True)
class Variable:
    """A blackboard (`env=False`) or environment (`env=True`) variable.

    `init` is the initial value; None means any value of `init_choices`
    (a nondeterministic initial state), which defaults to the whole domain.
    `init_choices` is a sequence in the domain's order: a lazy `range` when
    the values are one interval of integers, else a tuple.
    `init_expr`, when set (`x: 0..9 = y`), is an initial constraint: x's
    initial value is that expression over the initial values of the variables
    it reads (then `init` is None and `init_choices` the whole domain; the
    checker rejects cycles and values outside the domain).
    """

    name: str
    type: Type
    env: bool
    init: Union[int, bool, str, None]
    init_choices: tuple = ()
    loc: Location | None = field(default=None, compare=False)
    init_expr: Expr | None = None


@dataclass(frozen=True)
class Table:
    """A finite lookup table: `rows[key_tuple] = value`; keys missing → `default`.

    `default` None means every key of the parameter domains is in `rows`
    (the checker enforces it)."""

    name: str
    params: tuple[Type, ...]
    result: Type
    rows: dict
    default: Union[int, bool, str, None]
    loc: Location | None = field(default=None, compare=False)
    source: str | None = field(default=None, compare=False)  # the CSV file the rows came from

    def __hash__(self):
        return hash(self.name)

    def lookup(self, key: tuple):
        return self.rows.get(key, self.default)


@dataclass(frozen=True)
class MonitorDecl:
    """A monitor. `formula` is an LTL formula whose atoms are named 'p0', 'p1', …;
    `atoms[name]` is the DSL condition (bool Expr) behind each name, evaluated on
    the current stages when a monitor statement runs. `never_file`, when set,
    is the path of a never claim given by the user instead of `formula`."""

    name: str
    formula: Formula | None
    atoms: dict
    never_file: str | None = None
    loc: Location | None = field(default=None, compare=False)

    def __hash__(self):
        return hash(self.name)

    def ltl2ba_input(self) -> str:
        from ...ltl.syntax import to_ltl2ba  # the ltl package's printer

        return to_ltl2ba(self.formula)
