"""The plain AST of a .bt file: dataclasses with locations, built by parser.py.

Nothing here knows what a name means (that is the checker's job, dsl/check/).
Operators are already normalised by the parser (`!`→not, `&&`→and, `||`→or,
`->`→implies, `<->`→iff, `[]`→G, `<>`→F, `V`→R, `AG p`→PathE('A', Unop('G', p))).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from ..errors import Location

# --------------------------------------------------------------------------- AST: expressions


@dataclass
class A:
    """Base of AST nodes; every node has a `loc`."""


@dataclass
class Num(A):
    value: int
    loc: Location


@dataclass
class BoolLit(A):
    value: bool
    loc: Location


@dataclass
class Name(A):
    name: str
    loc: Location


@dataclass
class QualName(A):
    """`Enum.member`."""

    enum: str
    member: str
    loc: Location


@dataclass
class Call(A):
    func: str
    args: list
    loc: Location


@dataclass
class NodeRef(A):
    """`success(name@2)`: a node id with an instance number."""

    func: str
    ref: str
    loc: Location


@dataclass
class Unop(A):
    """op: 'not', 'neg', or a temporal 'G' 'F' 'X'."""

    op: str
    arg: A
    loc: Location


@dataclass
class Binop(A):
    """op: + - * div mod == != < <= > >= and or implies iff, temporal U R W."""

    op: str
    left: A
    right: A
    loc: Location


@dataclass
class PathE(A):
    """CTL path quantifier 'A' | 'E' over a temporal Unop/Binop."""

    quant: str
    inner: A
    loc: Location


@dataclass
class IteE(A):
    cond: A
    then: A
    other: A
    loc: Location


@dataclass
class CaseE(A):
    """`case subject { items: value, ... else: other }`; subject None = guard case."""

    subject: Optional[A]
    arms: list  # list of (list of item ASTs, value AST, loc)
    other: Optional[A]
    loc: Location


@dataclass
class TupleE(A):
    items: list
    loc: Location


@dataclass
class InE(A):
    lhs: A
    rhs: A  # SetE | RangeE | other expression (a named set constant)
    loc: Location


@dataclass
class RangeE(A):
    lo: A
    hi: A
    loc: Location


@dataclass
class SetE(A):
    items: list
    loc: Location


class NumSetE(SetE):
    """A set literal of integers, ranges and flat tuples of them, read by the
    parser's fast path (parse_exprs.num_set) straight into `boxes`: one tuple
    of `valueset.Span` columns per written element, all of one `arity` (None
    for `{}`), every bound within the engines' integers and every range
    non-empty. `items` (one AST node per written number) is built only when
    something asks for it; the checker reads `boxes`."""

    def __init__(self, boxes: list, arity, loc: Location, read_items):
        self.boxes = boxes
        self.arity = arity
        self.loc = loc
        self._read_items = read_items  # () -> the items as ASTs (the general reader)
        self._items = None

    @property
    def items(self) -> list:
        if self._items is None:
            self._items = self._read_items()
        return self._items


TEMPORAL_UNARY = {"G", "F", "X"}
TEMPORAL_BINARY = {"U", "R", "W"}

# --------------------------------------------------------------------------- AST: declarations


@dataclass
class BoolT(A):
    loc: Location


@dataclass
class NamedT(A):
    name: str
    loc: Location


@dataclass
class SetT(A):
    """An integer set domain `{10, 100}`."""

    items: A  # SetE
    loc: Location


@dataclass
class RangeT(A):
    lo: A
    hi: A
    loc: Location


@dataclass
class ModelHeader(A):
    name: str
    loc: Location


@dataclass
class ConstDecl(A):
    name: str
    value: A
    loc: Location


@dataclass
class EnumDecl(A):
    name: str
    members: list  # list of (name, loc)
    loc: Location


@dataclass
class VarDecl(A):
    name: str
    type: A
    init: Any  # None | ('value', A) | ('any', A | None)
    env: bool
    loc: Location


@dataclass
class DefineDecl(A):
    name: str
    expr: A
    loc: Location


@dataclass
class TableDecl(A):
    name: str
    params: list  # list of (name, type AST | None, loc)
    result: A
    rows: Optional[list]  # list of (key item AST, value AST, loc) for inline tables
    default: Optional[A]
    file: Optional[str]
    file_loc: Optional[Location]
    loc: Location


@dataclass
class MonitorLtl(A):
    name: str
    formula: A
    loc: Location


@dataclass
class MonitorNever(A):
    name: str
    file: str
    file_loc: Location
    where: list  # list of (name, expr AST, loc)
    loc: Location


@dataclass
class CheckDecl(A):
    name: str
    expr: A
    env: bool
    loc: Location
    params: list = field(default_factory=list)  # a template `check near(d) = …`: [(name, loc)]


@dataclass
class ActionDecl(A):
    name: str
    body: list
    loc: Location
    params: list = field(default_factory=list)  # a template `action move(dx, dy) { … }`: [(name, loc)]


@dataclass
class UpdateDecl(A):
    body: list
    loc: Location


@dataclass
class PrereqDecl(A):
    expr: A
    loc: Location


@dataclass
class SpecDecl(A):
    name: str
    kind: str
    formula: A
    loc: Location


@dataclass
class ImportDecl(A):
    """`import specs "file"`: replaced by the file's specs before checking (spec_files.py)."""

    what: str
    file: str
    file_loc: Location
    loc: Location


@dataclass
class ViewDecl(A):
    name: str
    items: list  # list of (key, value AST, loc)
    loc: Location


@dataclass
class TreeDecl(A):
    root: A
    loc: Location


@dataclass
class SubtreeDecl(A):
    name: str
    root: A
    loc: Location


# --------------------------------------------------------------------------- AST: statements


@dataclass
class SAssign(A):
    var: str
    expr: A
    loc: Location


@dataclass
class SChoose(A):
    var: str
    values: Optional[A]  # SetE | RangeE | Name of a set constant | None (whole domain)
    loc: Location


@dataclass
class SMonitor(A):
    var: str
    mode: str
    monitor: str
    policy: Optional[str]
    monitor_loc: Location
    loc: Location


@dataclass
class SIf(A):
    cond: A
    then: list
    other: list
    loc: Location


@dataclass
class SReturn(A):
    expr: A
    loc: Location


# --------------------------------------------------------------------------- AST: tree


@dataclass
class TComposite(A):
    kind: str  # sequence | selector | parallel
    mods: list  # list of (word, loc): memory | with_partial_memory | with_true_memory | a policy
    name: Optional[str]
    children: list
    loc: Location
    selected: Optional[list] = None  # success_on_selected(a, b): [(name, loc), ...]


@dataclass
class TDecorator(A):
    kind: str  # inverter | force | repeat | retry | timeout | one_shot | eternal_guard | not
    child: A
    arg: Any  # force: 'failure_is_success'; repeat/retry/timeout: Num | Name; one_shot: policy word | None;
    # eternal_guard: Name of a check
    loc: Location
    name: Optional[str] = None


@dataclass
class TBt(A):
    """A BehaviorTree.CPP/Nav2 node `KIND(port: value, …) NAME { children }`
    (dsl/btcpp_kinds.py)."""

    kind: str  # the registration ID, e.g. 'ReactiveSequence'
    ports: list  # [(port name, value AST (Num | BoolLit | Name) or str (1.5, "map"), loc of the name)]
    name: Optional[str]
    children: list
    loc: Location


@dataclass
class TRef(A):
    name: str
    loc: Location


@dataclass
class TInstance(A):
    """`go_right = move(1, 0)`: a node `name` made from the template leaf `template`."""

    name: str
    template: str
    args: list
    loc: Location
    template_loc: Location


@dataclass
class ModelAst:
    file: str
    header: Optional[ModelHeader]
    decls: list = field(default_factory=list)
