"""The checked model: what the DSL means, with every name resolved and every type known.

The checker (dsl/checker.py) builds a `Model` from the parse tree. Everything
below reads only this module: the lowering to the IR (ir/lower.py), the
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
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from ..errors import Location
from ..ltl.formula import Formula
from ..semantics import TICK_STATUSES, VERDICTS, ExprVisitor

# --------------------------------------------------------------------------- types


@dataclass(frozen=True)
class IntType:
    """Integers lo..hi; `sparse`, when set, is the exact sorted value set of an
    integer set domain `x: {10, 100}` (lo/hi are then its least and greatest)."""

    lo: int
    hi: int
    sparse: tuple | None = None

    def values(self):
        """lo..hi as a lazy `range` (never materialised here; the checker keeps
        every variable domain within `limits.MAX_DOMAIN` values), or `sparse`."""
        return self.sparse if self.sparse is not None else range(self.lo, self.hi + 1)

    @property
    def size(self) -> int:
        return len(self.sparse) if self.sparse is not None else self.hi - self.lo + 1

    def __str__(self):
        return f"{self.lo}..{self.hi}" if self.sparse is None else "{" + ", ".join(map(str, self.sparse)) + "}"


@dataclass(frozen=True)
class BoolType:
    def values(self) -> list:
        return [False, True]

    def __str__(self):
        return "bool"


@dataclass(frozen=True)
class EnumType:
    """A named enumeration. Member names are globally unique across enums."""

    name: str
    members: tuple[str, ...]

    def values(self) -> list:
        return list(self.members)

    def __str__(self):
        return self.name


@dataclass(frozen=True)
class TupleType:
    """Only for tuples on the left of `in` and for table keys."""

    elems: tuple["Type", ...]


Type = Union[IntType, BoolType, EnumType, TupleType]

STATUS = EnumType("Status", tuple(s.value for s in TICK_STATUSES))  # success, failure, running
VERDICT = EnumType("Verdict", tuple(v.value for v in VERDICTS))  # safe, unsafe, unknown
BOOL = BoolType()

# --------------------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Expr:
    """Base of expressions. Subclasses set `type`; `loc` is excluded from equality."""


@dataclass(frozen=True)
class Lit(Expr):
    value: Union[int, bool, str]
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Var(Expr):
    """A blackboard or environment variable (its latest stage in the tick)."""

    name: str
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Unary(Expr):
    """op: 'not' (bool), 'neg' (int), 'abs' (int)."""

    op: str
    arg: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Binary(Expr):
    """op: '+', '-', '*', 'div', 'mod', 'min', 'max' (int → int);
    '==', '!=' (any equal types → bool); '<', '<=', '>', '>=' (int → bool);
    'and', 'or', 'implies', 'iff' (bool → bool).

    `div` truncates toward zero and `mod` takes the dividend's sign (as C and
    NuSMV 2.5.4 do); dividing by zero is rejected by the checker when the
    divisor's range contains 0.
    """

    op: str
    left: Expr
    right: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Ite(Expr):
    cond: Expr
    then: Expr
    other: Expr
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class InSet(Expr):
    """`(e1, ..., ek) in S` for a constant set S of k-tuples (k = 1: plain values).

    `members` is a set of tuples, even for k = 1: a `valueset.ValueSet` from
    the checker (the boxes as written, `.cover`, plus `.cover_points`; ranges
    are never enumerated unless the set is counted or iterated), or any
    frozenset of tuples. The checker clips it to what the left side can
    take, so it has at most `limits.MAX_DOMAIN` members.
    """

    elems: tuple[Expr, ...]
    members: frozenset  # or a ValueSet (a collections.abc.Set of tuples)
    type: Type = BOOL
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Stage(Expr):
    """Only in specs: variable `name` at a stage of the tick taken from the
    current state. `at` None: its value at the end of the tick (`after(x)`,
    `x'`: the next state's value); `at` a node id: its value right after that
    node's place in the tick (`after(x, n)`): the stages written by n and every
    node ticked before it; when n is not ticked in this tick, the value at
    that point anyway (what the nodes before it wrote). Without `after`, a
    spec reads the value before the tick."""

    name: str
    type: Type
    at: str | None = None
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class TableCall(Expr):
    """Lookup `table(args...)`; see `Table`."""

    table: str
    args: tuple[Expr, ...]
    type: Type
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class NodeStatus(Expr):
    """Only in specs: `success(n)`, `failure(n)`, `running(n)` — node n returned
    that status in the tick taken from the current state; `active(n)` — n was
    ticked in it. `node` is the node's unique id (see `Node.id`)."""

    status: str  # 'success' | 'failure' | 'running' | 'active'
    node: str
    type: Type = BOOL
    loc: Location | None = field(default=None, compare=False)


class VariablesRead(ExprVisitor):
    """The one "which variables does this read" walker over model expressions.

    `vars` maps each variable read to its first `Var`, in order of first
    appearance; table arguments are read, node-status atoms read no variable.
    Subclasses override `visit_TableCall` / `visit_NodeStatus` to treat those
    differently (as opaque inputs, or as an error)."""

    def __init__(self):
        self.vars: dict = {}

    def visit_Lit(self, e):
        pass

    def visit_Var(self, e):
        self.vars.setdefault(e.name, e)

    def visit_Unary(self, e):
        self.visit(e.arg)

    def visit_Binary(self, e):
        self.visit(e.left)
        self.visit(e.right)

    def visit_Ite(self, e):
        self.visit(e.cond)
        self.visit(e.then)
        self.visit(e.other)

    def visit_InSet(self, e):
        for x in e.elems:
            self.visit(x)

    def visit_TableCall(self, e):
        for x in e.args:
            self.visit(x)

    def visit_NodeStatus(self, e):
        pass

    def visit_Stage(self, e):  # a stage of the tick may be the pre-tick value: counted as read
        self.vars.setdefault(e.name, Var(e.name, e.type, e.loc))


def variables_read(*exprs) -> dict:
    """Variable name -> its first `Var`, over every expression (None ignored)."""
    v = VariablesRead()
    for e in exprs:
        if e is not None:
            v.visit(e)
    return v.vars


# --------------------------------------------------------------------------- declarations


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
        from ..ltl.syntax import to_ltl2ba  # the ltl package's printer

        return to_ltl2ba(self.formula)


# --------------------------------------------------------------------------- statements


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


# --------------------------------------------------------------------------- nodes


@dataclass(frozen=True)
class Node:
    """Base of tree nodes. `id` is unique in the expanded tree (a subtree used
    twice gives two ids, 'name', 'name@2'); `name` is what the user wrote or a
    generated one like 'sequence3'; `kind` is the class' node-type word."""


@dataclass(frozen=True)
class Check(Node):
    """success if `cond` holds on the current stages, else failure. `env` marks an
    environment check (it may read environment variables); they behave alike."""

    id: str
    name: str
    cond: Expr
    env: bool = False
    loc: Location | None = field(default=None, compare=False)
    kind = "check"


@dataclass(frozen=True)
class Action(Node):
    """Runs `body` in order; its status is decided by the first `Return` that runs
    (an action without one that runs returns success)."""

    id: str
    name: str
    body: tuple[Stmt, ...]
    loc: Location | None = field(default=None, compare=False)
    kind = "action"


@dataclass(frozen=True)
class Sequence(Node):
    """Ticks children left to right until one returns failure or running, and
    returns that; success if all succeed. With `memory`, a tick starts at the
    child that returned running in the previous tick (py_trees memory=True)."""

    id: str
    name: str
    children: tuple[Node, ...]
    memory: bool = False
    loc: Location | None = field(default=None, compare=False)
    kind = "sequence"


@dataclass(frozen=True)
class Selector(Node):
    """Fallback: ticks children left to right until one returns success or
    running, and returns that; failure if all fail. `memory` as for Sequence."""

    id: str
    name: str
    children: tuple[Node, ...]
    memory: bool = False
    loc: Location | None = field(default=None, compare=False)
    kind = "selector"


@dataclass(frozen=True)
class Parallel(Node):
    """Ticks every child left to right (each sees the earlier ones' writes).
    Policies (py_trees' ParallelPolicy): 'success_on_all', 'success_on_one',
    'success_on_selected' (children `selected`, indices): failure as soon as
    any child fails, else success if all / at least one / all selected
    children succeeded, else running. 'success_on_one_or_all_fail'
    (btm-verify's own): success if any succeeds, else running if any runs,
    else failure. With `memory` (py_trees synchronise=True), a child that
    succeeded in an earlier tick of the same run (the parallel returned
    running since) is not ticked again and counts as success. A parallel
    that finishes stops its running children (their memory resets)."""

    id: str
    name: str
    children: tuple[Node, ...]
    policy: str = "success_on_all"
    memory: bool = False
    loc: Location | None = field(default=None, compare=False)
    selected: tuple[int, ...] = ()
    kind = "parallel"


@dataclass(frozen=True)
class Inverter(Node):
    """success ↔ failure; running stays running."""

    id: str
    name: str
    child: Node
    loc: Location | None = field(default=None, compare=False)
    kind = "inverter"


@dataclass(frozen=True)
class Force(Node):
    """X_is_Y: the child's status `source` is reported as `target`
    (e.g. failure_is_success); other statuses pass through."""

    id: str
    name: str
    child: Node
    source: str
    target: str
    loc: Location | None = field(default=None, compare=False)
    kind = "force"


@dataclass(frozen=True)
class Repeat(Node):
    """py_trees Repeat(num_success=n): ticks its child once per tick; counts the
    child's successes: the n-th success of the run returns success, earlier
    ones return running; a child failure returns failure, running returns
    running."""

    id: str
    name: str
    child: Node
    n: int
    loc: Location | None = field(default=None, compare=False)
    kind = "repeat"


@dataclass(frozen=True)
class OneShot(Node):
    """py_trees OneShot: ticks its child like a pass-through until it returns a
    status of its policy, then returns that status forever without ticking
    the child. policy 'on_completion' (success or failure; BehaVerify
    success_failure), 'on_successful_completion' (success only; BehaVerify
    success_only), 'failure_only' (BehaVerify's)."""

    id: str
    name: str
    child: Node
    loc: Location | None = field(default=None, compare=False)
    policy: str = "on_completion"
    kind = "one_shot"

    @property
    def latches(self) -> tuple:
        return {"on_completion": ("success", "failure"), "on_successful_completion": ("success",),
                "failure_only": ("failure",)}[self.policy]


@dataclass(frozen=True)
class Retry(Node):
    """py_trees Retry(num_failures=n): a child failure returns running until
    the n-th failure of the run, which returns failure; success and running
    pass through."""

    id: str
    name: str
    child: Node
    n: int
    loc: Location | None = field(default=None, compare=False)
    kind = "retry"


@dataclass(frozen=True)
class Timeout(Node):
    """Timeout counted in ticks: the child's status passes through in the
    first n ticks of a run; in tick n+1 a child still running is stopped and
    the timeout returns failure (py_trees Timeout with duration = n tick
    periods)."""

    id: str
    name: str
    child: Node
    n: int
    loc: Location | None = field(default=None, compare=False)
    kind = "timeout"


@dataclass(frozen=True)
class EternalGuard(Node):
    """py_trees EternalGuard: `cond` (the check `guard`) is evaluated on the
    current stages each time the guard is ticked; false: failure, the child is
    not ticked (a running child is stopped); true: the child is ticked and its
    status passes through. The guard itself has no memory."""

    id: str
    name: str
    child: Node
    cond: Expr
    guard: str
    loc: Location | None = field(default=None, compare=False)
    kind = "eternal_guard"


@dataclass(frozen=True)
class BtNode(Node):
    """A BehaviorTree.CPP 4 / Nav2 node: `bt` is its registration ID
    (dsl/btcpp_kinds.py), `ports` its port values ((name, value), …) with the
    defaults filled in (ints, bools; a Switch's cases as values of its
    variable's type), `var` a Switch's variable. Tick and halt follow the
    BT.CPP/Nav2 sources: docs/btcpp-semantics.md, interp/btcpp.py."""

    id: str
    name: str
    bt: str
    children: tuple[Node, ...]
    ports: tuple = ()
    var: Expr | None = None
    loc: Location | None = field(default=None, compare=False)

    @property
    def kind(self) -> str:
        return self.bt

    def port(self, key: str):
        return dict(self.ports)[key]


COMPOSITES = (Sequence, Selector, Parallel)
DECORATORS = (Inverter, Force, Repeat, OneShot, Retry, Timeout, EternalGuard)


def children(node: Node) -> tuple[Node, ...]:
    if isinstance(node, (COMPOSITES, BtNode)):
        return node.children
    if isinstance(node, DECORATORS):
        return (node.child,)
    return ()


def walk(node: Node):
    """Pre-order traversal of the expanded tree."""
    yield node
    for c in children(node):
        yield from walk(c)


def statements(body) -> list:
    """The statements of a body in order, those inside `If` branches included."""
    out = []
    for s in body:
        out.append(s)
        if isinstance(s, If):
            out += statements(s.then) + statements(s.other)
    return out


@dataclass(frozen=True)
class NodeMemory:
    """What a node remembers between ticks, and when it forgets.

    "Kept" below means: the node was ticked and returned running, and so did
    every ancestor in that tick (a node that returns success or failure
    stops its running descendants, py_trees' stop(INVALID)); otherwise the
    memory is reset. docs/semantics.md has the table.

    * Sequence/Selector with memory: the index of the child to start from
      (0..len-1); reset: 0.
    * Parallel with memory: per child, whether it already succeeded; reset:
      all False.
    * Repeat: the number of successes so far (0..n-1); reset: 0.
    * Retry: the number of failures so far (0..n-1); reset: 0.
    * Timeout: the number of ticks of the run so far (0..n); reset: 0.
    * OneShot: 'pending' until the node returns a status of its policy, then
      that status forever (never reset, not even by a stop).
    """


# --------------------------------------------------------------------------- specs and model


@dataclass(frozen=True)
class Spec:
    """kind 'invariant' (`expr` is a bool Expr), 'ltl' or 'ctl' (`formula` is a
    Formula whose atoms are bool Exprs). Specs are evaluated on the state
    before each tick (plus that tick's node statuses, see NodeStatus)."""

    name: str
    kind: str
    expr: Expr | None = None
    formula: Formula | None = None
    loc: Location | None = field(default=None, compare=False)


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
        from .transform import remove_monitors

        return remove_monitors(self, set(names))
