"""Exhaustive exploration of small models with the interpreter.

The graph's nodes are interpreter `State`s (pre-tick persistent values).
Its edges are the distinct ticks from a state (`Interpreter.successors`):
each edge carries the choices it read and its `TickResult`.

Specs are judged like the SMV model judges them: an SMV state is a pre-tick
state *plus* the choices of that tick, so an invariant must hold for every
reachable (state, tick) pair — a node-status atom depends on the tick.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from ..dsl import model as m
from ..errors import BtmError
from .events import TickResult
from .interpreter import Interpreter
from .state import State


class ExplorationLimit(BtmError):
    """More reachable states than the limit allows."""


@dataclass
class Graph:
    """The reachable part of the transition system.

    * ``states``: reachable states in BFS order (initial states first);
    * ``index``: state -> position in ``states``;
    * ``initial``: indices of the initial states;
    * ``edges[i]``: list of (choices, TickResult, j) for the ticks from state i;
    * ``parent[j]``: (i, choices, TickResult) of the BFS edge that first
      reached j, None for initial states.
    """

    states: list = field(default_factory=list)
    index: dict = field(default_factory=dict)
    initial: list = field(default_factory=list)
    edges: dict = field(default_factory=dict)
    parent: dict = field(default_factory=dict)

    def __len__(self):
        return len(self.states)

    def n_ticks(self) -> int:
        return sum(len(v) for v in self.edges.values())

    def path_to(self, j: int) -> list:
        """[(state, choices, TickResult), ...] along BFS parents, ending with
        the edge into state j (j itself is not included)."""
        out = []
        while self.parent.get(j) is not None:
            i, ch, r = self.parent[j]
            out.append((self.states[i], ch, r))
            j = i
        out.reverse()
        return out


def _bfs(interp: Interpreter, limit: int, on_tick=None):
    g = Graph()

    def add(s: State, parent) -> int | None:
        if s in g.index:
            return None
        if len(g.states) >= limit:
            raise ExplorationLimit(f"more than {limit} reachable states",
                                   hint="raise the limit or shrink the model")
        g.index[s] = len(g.states)
        g.states.append(s)
        g.parent[g.index[s]] = parent
        return g.index[s]

    queue = deque()
    for s in interp.initial_states():
        i = add(s, None)
        if i is not None:
            g.initial.append(i)
            queue.append(i)
    while queue:
        i = queue.popleft()
        s = g.states[i]
        out = []
        for ch, r in interp.successors(s):
            if on_tick is not None:
                stop = on_tick(g, i, ch, r)
                if stop is not None:
                    return g, stop
            j = add(r.next_state, (i, ch, r))
            if j is not None:
                queue.append(j)
            else:
                j = g.index[r.next_state]
            out.append((ch, r, j))
        g.edges[i] = out
    return g, None


def explore(interp: Interpreter, limit: int = 200_000) -> Graph:
    """BFS over every initial state and every distinct choice combination."""
    g, _ = _bfs(interp, limit)
    return g


def check_invariant(interp: Interpreter, expr: m.Expr, limit: int = 200_000):
    """None if `expr` holds on every reachable (state, tick) pair, else a
    shortest counterexample [(state, choices, TickResult), ...] whose last
    entry is the violating state and tick."""

    def on_tick(g, i, ch, r):
        if not interp.holds(expr, g.states[i], r):
            return g.path_to(i) + [(g.states[i], ch, r)]
        return None

    _, cex = _bfs(interp, limit, on_tick)
    return cex


def reachable_pairs(interp: Interpreter, limit: int = 200_000):
    """Every reachable (state, choices, TickResult) triple."""
    g = explore(interp, limit)
    for i, s in enumerate(g.states):
        for ch, r, _ in g.edges[i]:
            yield s, ch, r


@dataclass
class Lasso:
    """An infinite counterexample: ``prefix`` then ``loop`` repeated forever; each a
    list of (state, choices, TickResult) — the pre-tick state and the tick taken."""

    prefix: list
    loop: list


def check_ltl(interp: Interpreter, formula, limit: int = 200_000, graph: Graph | None = None):
    """Explicit-state LTL check: None if `formula` (an LTL `Formula` whose atoms
    carry bool `Expr`s, as `Spec.formula`) holds on every infinite run, else a `Lasso`.

    The Kripke structure is the one NuSMV sees: one node per reachable
    (state, tick) pair, labelled by the spec atoms on the pre-tick state and
    the tick's statuses. The Büchi automaton of the negation comes from the
    built-in translator (ltl/translate.py), which the SMV path does not use
    for specs; the emptiness check is a product + SCC search (networkx).
    """
    from ..ltl.abstraction import abstract
    from ..ltl.formula import Not
    from ..ltl.translate import translate

    g = graph if graph is not None else explore(interp, limit)
    abs_f, payloads = abstract(formula)
    ba = translate(Not(abs_f), atoms=tuple(payloads))
    if ba.initial is None or not ba.states:
        return None
    dg, parent = _product(interp, g, ba, payloads)
    return _accepting_lasso(g, dg, parent, ba.accepting)


def _product(interp: Interpreter, g: Graph, ba, payloads: dict):
    """BFS over the product of the (state, tick) structure and the Büchi automaton `ba`:
    (networkx DiGraph of (state index, tick index, Büchi state) nodes, BFS parent map)."""
    import networkx as nx

    from ..ltl.guards import guard_holds

    succ_ba = {q: ba.successors(q) for q in ba.states}
    letters = {}

    def letter(i, k):
        key = (i, k)
        if key not in letters:
            r = g.edges[i][k][1]
            letters[key] = {p: interp.holds(e, g.states[i], r) for p, e in payloads.items()}
        return letters[key]

    def nexts(node):
        i, k, q = node
        j = g.edges[i][k][2]
        lt = letter(i, k)
        for guard, q2 in succ_ba[q]:
            if guard_holds(guard, lt):
                for k2 in range(len(g.edges[j])):
                    yield (j, k2, q2)

    init = [(i, k, ba.initial) for i in g.initial for k in range(len(g.edges[i]))]
    dg = nx.DiGraph()
    parent = {n: None for n in init}
    queue = deque(init)
    dg.add_nodes_from(init)
    while queue:
        n = queue.popleft()
        for n2 in nexts(n):
            dg.add_edge(n, n2)
            if n2 not in parent:
                parent[n2] = n
                queue.append(n2)
    return dg, parent


def _accepting_lasso(g: Graph, dg, parent: dict, accepting) -> Lasso | None:
    """A lasso through the smallest accepting node of the first non-trivial SCC
    that has one (BFS prefix, shortest cycle back), or None: the product is empty."""
    import networkx as nx

    def entry(node):
        i, k, _ = node
        ch, r, _ = g.edges[i][k]
        return (g.states[i], ch, r)

    for scc in nx.strongly_connected_components(dg):
        acc = [n for n in scc if n[2] in accepting]
        if not acc:
            continue
        a = min(acc)
        if len(scc) == 1 and not dg.has_edge(a, a):
            continue
        prefix = []
        n = parent[a]
        while n is not None:
            prefix.append(n)
            n = parent[n]
        prefix.reverse()
        sub = dg.subgraph(scc)
        if dg.has_edge(a, a):
            cycle = [a]
        else:
            back = min((nx.shortest_path(sub, b, a) for b in sub.successors(a)), key=len)
            cycle = [a] + back[:-1]
        return Lasso([entry(n) for n in prefix], [entry(n) for n in cycle])
    return None


def replay(interp: Interpreter, initial_state: State, choices_per_tick) -> list[TickResult]:
    """Tick from `initial_state` once per entry of `choices_per_tick` (each a
    dict choice -> value); returns the tick results in order."""
    out = []
    state = initial_state
    for choices in choices_per_tick:
        r = interp.tick(state, choices)
        out.append(r)
        state = r.next_state
    return out
