"""Behaviour tree nodes of the checked model, tree walks, and what nodes remember."""
from __future__ import annotations

from dataclasses import dataclass, field

from ...errors import Location
from .exprs import Expr
from .stmts import If, Stmt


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
