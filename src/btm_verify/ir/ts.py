"""A small typed transition-system IR: the waist between the tree and SMV.

Everything above (dsl/, lowering) knows Behavior Trees; everything below
(smv/emit.py) knows only this module. One IR step is one tick.

Symbols
-------
Every symbol has a type (`BoolT`, `IntT`, `EnumT`) and is one of

* a state variable (`StateVar`): persists between steps; `init` is its set of
  initial values (None: any value of its type), `next` the expression of its
  value in the next step (None: unconstrained);
* a choice (`ChoiceVar`): free in every step (an SMV VAR without next/init,
  so specs and definitions may read it);
* an auxiliary variable (`AuxVar`): a VAR pinned by one INVAR ``name = expr``
  (a big expression computed once instead of expanded at every use);
* a definition (`Define`): ``name := expr`` over current-step symbols;
* a monitor-module symbol ``<instance>.<name>`` (see `ModuleDef`).

Expressions
-----------
`Const`, `Ref`, `Op`, `Ite`, `Case`, `Member` (set membership) and `Temporal`
(LTL/CTL operators, only in properties). `div`/`mod` mean C semantics (truncate
toward zero, remainder takes the dividend's sign); emit.py keeps that meaning on
every engine. The smart constructors (`and_`, `or_`, `not_`, `ite`, `eq`, ...)
fold constants so lowering does not produce ``TRUE & x``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Union

from ..semantics import BINARY_IR, Verdict, intervals
from ..semantics import c_div, c_mod  # noqa: F401  (re-exported: C division is defined in semantics/)
from ..semantics import TICK_STATUSES as _TICK

# --------------------------------------------------------------------------- types


@dataclass(frozen=True)
class BoolT:
    def values(self):
        return (False, True)

    def size(self) -> int:
        return 2

    def __str__(self):
        return "boolean"


@dataclass(frozen=True)
class IntT:
    """Integers lo..hi; `sparse`, when set, is the exact (sorted) value set.

    The interval stays an interval: `values()` is a lazy `range` (length,
    indexing and membership in constant time), never a materialised list."""

    lo: int
    hi: int
    sparse: tuple | None = None

    def values(self):
        return self.sparse if self.sparse is not None else range(self.lo, self.hi + 1)

    def size(self) -> int:
        return len(self.sparse) if self.sparse is not None else self.hi - self.lo + 1

    def __str__(self):
        return f"{self.lo}..{self.hi}" if self.sparse is None else "{" + ", ".join(map(str, self.sparse)) + "}"


@dataclass(frozen=True)
class EnumT:
    """Symbolic values (model-level names; emit.py maps them to legal SMV symbols)."""

    name: str
    members: tuple

    def values(self):
        return self.members

    def size(self) -> int:
        return len(self.members)

    def __str__(self):
        return self.name


Type = Union[BoolT, IntT, EnumT]
BOOL = BoolT()
STATUS_T = EnumT("Status", tuple(s.value for s in _TICK))
VERDICT_T = EnumT("Verdict", tuple(v.value for v in Verdict))


def int_type_of(values: Iterable[int]) -> IntT:
    """The IntT of an explicit value set (an interval when the values are contiguous)."""
    vs = tuple(sorted(set(values)))
    if vs[-1] - vs[0] + 1 == len(vs):  # sorted, distinct: contiguous iff the span is the count
        return IntT(vs[0], vs[-1])
    return IntT(vs[0], vs[-1], vs)


def type_of_values(values: Iterable, name: str = "Choice") -> Type:
    vs = tuple(values)
    if all(isinstance(v, bool) for v in vs):
        return BOOL
    if all(isinstance(v, int) and not isinstance(v, bool) for v in vs):
        return int_type_of(vs)
    return EnumT(name, tuple(dict.fromkeys(vs)))


# --------------------------------------------------------------------------- expressions


class Expr:
    """Base of IR expressions (frozen dataclasses, hashable)."""


@dataclass(frozen=True, eq=False)
class Const(Expr):
    """A constant; equality distinguishes True from 1 (Python does not)."""

    value: Union[int, bool, str]

    def __eq__(self, other):
        return isinstance(other, Const) and type(other.value) is type(self.value) and other.value == self.value

    def __hash__(self):
        return hash((type(self.value).__name__, self.value))


@dataclass(frozen=True)
class Ref(Expr):
    """A symbol of the IR (state var, choice, aux var, define, or ``inst.name``)."""

    name: str


@dataclass(frozen=True)
class Op(Expr):
    """op: 'not' 'neg' (unary); 'and' 'or' (n-ary); 'implies' 'iff' 'eq' 'ne'
    'lt' 'le' 'gt' 'ge' 'add' 'sub' 'mul' 'div' 'mod' (binary)."""

    op: str
    args: tuple


@dataclass(frozen=True)
class Ite(Expr):
    cond: Expr
    then: Expr
    other: Expr


@dataclass(frozen=True)
class Case(Expr):
    """First arm whose condition holds; `default` when none does."""

    arms: tuple  # ((cond, value), ...)
    default: Expr


@dataclass(frozen=True)
class Member(Expr):
    """`arg in {values}` (values: constants of the arg's type)."""

    arg: Expr
    values: tuple


@dataclass(frozen=True)
class Temporal(Expr):
    """LTL: 'X' 'G' 'F' (unary), 'U' 'V' (binary); CTL: 'AX' 'AG' 'AF' 'EX' 'EG'
    'EF' (unary), 'AU' 'EU' (binary)."""

    op: str
    args: tuple


TRUE = Const(True)
FALSE = Const(False)


def and_(*args: Expr) -> Expr:
    out = []
    for a in args:
        if a.__class__ is Const and a.value.__class__ is bool:  # a == TRUE / FALSE, without __eq__ calls
            if a.value:
                continue
            return FALSE
        if isinstance(a, Op) and a.op == "and":
            for x in a.args:
                _add_unique(out, x)
        else:
            _add_unique(out, a)
    if not out:
        return TRUE
    if len(out) == 1:
        return out[0]
    return Op("and", tuple(out))


def or_(*args: Expr) -> Expr:
    out = []
    for a in args:
        if a.__class__ is Const and a.value.__class__ is bool:  # a == FALSE / TRUE, without __eq__ calls
            if not a.value:
                continue
            return TRUE
        if isinstance(a, Op) and a.op == "or":
            for x in a.args:
                _add_unique(out, x)
        else:
            _add_unique(out, a)
    if not out:
        return FALSE
    if len(out) == 1:
        return out[0]
    return Op("or", tuple(out))


def _add_unique(out: list, a: Expr):
    # dedupe cheaply: deep equality of big operands is expensive and never needed for correctness
    if len(out) < 12 and a in out:
        return
    out.append(a)


def not_(a: Expr) -> Expr:
    if isinstance(a, Const):
        return Const(not a.value)
    if isinstance(a, Op) and a.op == "not":
        return a.args[0]
    if isinstance(a, Op) and a.op in _NEGATED:
        return Op(_NEGATED[a.op], a.args)
    return Op("not", (a,))


_NEGATED = {"eq": "ne", "ne": "eq", "lt": "ge", "ge": "lt", "gt": "le", "le": "gt"}


def ite(c: Expr, a: Expr, b: Expr) -> Expr:
    if c == TRUE or a == b:
        return a
    if c == FALSE:
        return b
    if a == TRUE and b == FALSE:
        return c
    if a == FALSE and b == TRUE:
        return not_(c)
    return Ite(c, a, b)


def eq(a: Expr, b: Expr) -> Expr:
    if isinstance(a, Const) and isinstance(b, Const):
        return Const(a.value == b.value)
    if a == b:
        return TRUE
    if b == TRUE:
        return a
    if b == FALSE:
        return not_(a)
    return Op("eq", (a, b))


def ne(a: Expr, b: Expr) -> Expr:
    return not_(eq(a, b))


def binop(op: str, a: Expr, b: Expr) -> Expr:
    if op == "and":
        return and_(a, b)
    if op == "or":
        return or_(a, b)
    if op == "eq":
        return eq(a, b)
    if op == "ne":
        return ne(a, b)
    if op == "implies":
        return or_(not_(a), b)
    if isinstance(a, Const) and isinstance(b, Const) and op in _FOLD:
        return Const(_FOLD[op](a.value, b.value))
    if op == "add" and b == Const(0):
        return a
    return Op(op, (a, b))


_FOLD = {name: o.fn for name, o in BINARY_IR.items()
         if name in ("add", "sub", "mul", "div", "mod", "lt", "le", "gt", "ge", "iff")}


def refs(e: Expr) -> set:
    """Names of all symbols an expression reads."""
    out: set = set()
    _refs(e, out, set())
    return out


class _InOrder(dict):
    """An insertion-ordered set (`add`), for `ordered_refs`."""

    def add(self, k):
        self.setdefault(k, None)


def ordered_refs(e: Expr) -> list:
    """`refs(e)` in the order the symbols first occur in `e` (left to right, condition first)."""
    out = _InOrder()
    _refs(e, out, set())
    return list(out)


def _refs(e, out, seen):
    """Add e's symbols to out; `seen`: ids of the compound nodes already walked
    (a sub-expression shared by several parents is walked once)."""
    if isinstance(e, Ref):
        out.add(e.name)
        return
    if isinstance(e, Const) or id(e) in seen:
        return
    seen.add(id(e))
    if isinstance(e, (Op, Temporal)):
        for a in e.args:
            _refs(a, out, seen)
    elif isinstance(e, Ite):
        _refs(e.cond, out, seen)
        _refs(e.then, out, seen)
        _refs(e.other, out, seen)
    elif isinstance(e, Case):
        for c, v in e.arms:
            _refs(c, out, seen)
            _refs(v, out, seen)
        _refs(e.default, out, seen)
    elif isinstance(e, Member):
        _refs(e.arg, out, seen)


def size(e: Expr) -> int:
    """Number of AST nodes (a measure of what NuSMV expands at each use).

    Cached on the (immutable) node: the lowering compares sizes of big
    candidate formulas often."""
    if isinstance(e, (Const, Ref)):
        return 1
    n = e.__dict__.get("_size")
    if n is None:
        n = _size(e)
        object.__setattr__(e, "_size", n)  # not a field: equality and hashing ignore it
    return n


def _size(e: Expr) -> int:
    if isinstance(e, (Op, Temporal)):
        return 1 + sum(size(a) for a in e.args)
    if isinstance(e, Ite):
        return 1 + size(e.cond) + size(e.then) + size(e.other)
    if isinstance(e, Case):
        return 1 + sum(size(c) + size(v) for c, v in e.arms) + size(e.default)
    if isinstance(e, Member):
        return 1 + size(e.arg) + len(e.values)
    raise TypeError(e)


# --------------------------------------------------------------------------- typing


def infer(e: Expr, types: dict) -> Type:
    """The type of `e` (integers: a sound interval) given the symbol types."""
    if isinstance(e, Const):
        v = e.value
        if isinstance(v, bool):
            return BOOL
        if isinstance(v, int):
            return IntT(v, v)
        return EnumT("?", (v,))
    if isinstance(e, Ref):
        return types[e.name]
    if isinstance(e, (Member, Temporal)):
        return BOOL
    if isinstance(e, Ite):
        return join(infer(e.then, types), infer(e.other, types))
    if isinstance(e, Case):
        t = infer(e.default, types)
        for _, v in e.arms:
            t = join(t, infer(v, types))
        return t
    if isinstance(e, Op):
        if e.op in ("not", "and", "or", "implies", "iff", "eq", "ne", "lt", "le", "gt", "ge"):
            return BOOL
        ts = [infer(a, types) for a in e.args]
        if e.op == "neg":
            return IntT(*intervals.neg((ts[0].lo, ts[0].hi)))
        a, b = ts
        f = intervals.ARITH.get(e.op)
        if f is not None:
            return IntT(*f((a.lo, a.hi), (b.lo, b.hi)))
    raise TypeError(e)


def join(a: Type, b: Type) -> Type:
    if isinstance(a, IntT) and isinstance(b, IntT):
        if a.sparse is not None and b.sparse is not None:
            return int_type_of(a.sparse + b.sparse)
        return IntT(min(a.lo, b.lo), max(a.hi, b.hi))
    if isinstance(a, EnumT) and isinstance(b, EnumT):
        if a.name == "?" and b.name != "?":
            a, b = b, a
        members = tuple(dict.fromkeys(a.members + b.members))
        return EnumT(a.name if a.name != "?" else b.name, members)
    return a


def domain(t: Type):
    """The values of t as a sequence (lazy `range` for an integer interval: never expanded)."""
    return t.values()


def domain_size(t: Type) -> int:
    """How many values t has (computed, not counted; `len` of a huge range overflows)."""
    return t.size()


# --------------------------------------------------------------------------- declarations


@dataclass
class StateVar:
    name: str
    type: Type
    init: tuple | None  # allowed initial values; None = any value of the type
    next: Expr | None
    comment: str = ""


@dataclass
class ChoiceVar:
    name: str
    type: Type
    comment: str = ""


@dataclass
class AuxVar:
    """A VAR constrained by the single INVAR ``name = expr``."""

    name: str
    type: Type
    expr: Expr
    comment: str = ""


@dataclass
class Define:
    name: str
    type: Type
    expr: Expr
    comment: str = ""


@dataclass
class Property:
    name: str
    kind: str  # 'invariant' | 'ltl' | 'ctl'
    expr: Expr
    comment: str = ""
    spec: str = ""  # the model's spec name (`name` is the SMV property name; equal when legal)


@dataclass
class ModuleDef:
    """An SMV module other than main (monitor state holders and step functions).

    `params` are formal parameter names; `vars`/`defines` are local (their
    expressions read params and locals by bare name). `template` names the
    jinja2 template that renders it."""

    name: str
    params: list
    vars: list = field(default_factory=list)  # StateVar
    defines: list = field(default_factory=list)  # Define
    template: str = "monitor_step.smv.j2"
    comment: str = ""


@dataclass
class Instance:
    """``name : module(args)`` in main."""

    name: str
    module: str
    args: list  # Expr
    comment: str = ""


@dataclass
class MonitorInfo:
    """What main holds of one monitor: its state symbols and every statement's step."""

    name: str
    encoding: str  # 'dfa' | 'subset'
    state_module: str | None  # None: state never advances (only `test`) → constant
    state_instance: str | None
    state_symbols: list  # SMV symbols of the pre-tick state (e.g. ['mon_loop.q'])
    state_values: list  # what each state symbol means: [None] (dfa: int state) or Büchi state names
    steps: list = field(default_factory=list)  # [(stmt_id, node_id, instance_name)]


@dataclass
class VarInfo:
    """How a model variable appears in the IR.

    kind 'state': `symbol` is the state var holding the pre-tick value.
    kind 'constant': never written, deterministic init; `symbol` a define.
    kind 'derived': definitely written before any read in every tick and read
    by no spec, so not state: its value before tick i is `final` of state
    i-1 (`initial` before tick 0). `stages` lists every stage (stmt, node, symbol)."""

    name: str
    kind: str
    symbol: str | None
    final: str
    initial: object
    stages: list = field(default_factory=list)


@dataclass
class TransitionSystem:
    name: str
    state_vars: list = field(default_factory=list)
    choices: list = field(default_factory=list)
    aux_vars: list = field(default_factory=list)
    defines: list = field(default_factory=list)  # topologically ordered
    invars: list = field(default_factory=list)  # extra INVAR expressions
    inits: list = field(default_factory=list)  # INIT constraints (initial values that read variables)
    specs: list = field(default_factory=list)  # Property
    modules: list = field(default_factory=list)  # ModuleDef
    instances: list = field(default_factory=list)  # Instance
    monitors: dict = field(default_factory=dict)  # name -> MonitorInfo
    variables: dict = field(default_factory=dict)  # model var -> VarInfo
    nodes: dict = field(default_factory=dict)  # node id -> (status symbol, active symbol)
    constants: list = field(default_factory=list)  # every symbolic constant used
    provenance: dict = field(default_factory=dict)  # symbol -> Provenance
    symbol_names: dict = field(default_factory=dict)  # model enum symbol -> SMV symbol
    notes: list = field(default_factory=list)  # human-readable lowering decisions
    var_blocks: list = field(default_factory=list)  # [(comment, [VAR names])]: declaration order (empty: by group)

    @property
    def properties(self) -> list:
        return [(p.name, p.kind) for p in self.specs]

    def types(self) -> dict:
        """Types of every main-level symbol (including ``inst.name`` of modules)."""
        out = {}
        for group in (self.state_vars, self.choices, self.aux_vars, self.defines):
            for d in group:
                out[d.name] = d.type
        mods = {m.name: m for m in self.modules}
        for inst in self.instances:
            m = mods[inst.module]
            for d in list(m.vars) + list(m.defines):
                out[f"{inst.name}.{d.name}"] = d.type
        return out
