"""Operations on Büchi automata with cube-labelled edges.

`CubeNBA` is the working form: ``edges[q]`` is a list of ``(cube, dst)``.
Conversions to and from `buchi.Buchi` (one DNF guard per source/target pair)
and the language-preserving reductions used by the translator:

* `prune_empty`: drop states whose language is empty (they cannot reach an
  accepting state on a cycle) and unreachable states;
* `simulation_reduce`: quotient by direct-simulation equivalence and drop
  edges to "little brothers" (a cube of an edge to d is dropped when, letter
  by letter, an edge from the same state goes to a state that strictly
  direct-simulates d). Both preserve the language (Etessami & Holzmann 2000;
  Bustan & Grumberg 2003) and subsume LTL2BA's merging of states with equal
  transitions and its removal of subsumed transitions.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .boolean import covered, simplify
from .buchi import Buchi


@dataclass
class CubeNBA:
    atoms: tuple
    init: object | None
    accepting: set
    edges: dict = field(default_factory=dict)  # state -> list[(cube, dst)]

    def states(self):
        return list(self.edges)

    def copy(self) -> "CubeNBA":
        return CubeNBA(self.atoms, self.init, set(self.accepting),
                       {q: list(es) for q, es in self.edges.items()})


def from_buchi(b: Buchi) -> CubeNBA:
    edges = {q: [] for q in b.states}
    for s, g, d in b.edges:
        for c in g:
            edges[s].append((c, d))
    return CubeNBA(tuple(b.atoms), b.initial, set(b.accepting), edges)


def to_buchi(a: CubeNBA, names: dict | None = None, order: list | None = None) -> Buchi:
    """Merge the cubes of each (src, dst) pair into one simplified DNF guard."""
    names = names or {q: q for q in a.edges}
    order = order or list(a.edges)
    rank = {q: i for i, q in enumerate(order)}
    edges = []
    for q in order:
        by_dst: dict = {}
        for c, d in a.edges[q]:
            by_dst.setdefault(d, []).append(c)
        for d in sorted(by_dst, key=lambda x: rank[x]):
            g = simplify(by_dst[d])
            if g:
                edges.append((names[q], g, names[d]))
    return Buchi(atoms=tuple(a.atoms), states=[names[q] for q in order],
                 initial=names[a.init] if a.init is not None else None,
                 accepting=frozenset(names[q] for q in order if q in a.accepting),
                 edges=edges)


def _sccs(nodes, succ):
    """Tarjan's algorithm, iterative. Returns a list of SCCs (lists)."""
    index, low, onstack, stack, out = {}, {}, set(), [], []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(succ(root)))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        onstack.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    onstack.add(w)
                    work.append((w, iter(succ(w))))
                    advanced = True
                    break
                if w in onstack:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    onstack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def nonempty_states(edges: dict, accepting: set) -> set:
    """States from which some infinite path visits `accepting` infinitely often
    (edges: state -> iterable of successor states)."""
    nodes = list(edges)
    comps = _sccs(nodes, lambda q: edges[q])
    good = set()
    for comp in comps:
        cs = set(comp)
        cyclic = len(comp) > 1 or comp[0] in edges[comp[0]]
        if cyclic and cs & accepting:
            good |= cs
    # backward closure
    pred: dict = {q: set() for q in nodes}
    for q in nodes:
        for d in edges[q]:
            pred.setdefault(d, set()).add(q)
    todo = list(good)
    while todo:
        q = todo.pop()
        for p in pred.get(q, ()):
            if p not in good:
                good.add(p)
                todo.append(p)
    return good


def reachable(a: CubeNBA) -> set:
    if a.init is None:
        return set()
    seen, todo = {a.init}, [a.init]
    while todo:
        q = todo.pop()
        for _, d in a.edges.get(q, ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def prune_empty(a: CubeNBA) -> CubeNBA:
    """Keep reachable states with a nonempty language (possibly none: init None)."""
    succ = {q: {d for _, d in es} for q, es in a.edges.items()}
    live = nonempty_states(succ, a.accepting)
    edges = {q: [(c, d) for c, d in es if d in live] for q, es in a.edges.items() if q in live}
    out = CubeNBA(a.atoms, a.init if a.init in live else None, a.accepting & live, edges)
    keep = reachable(out)
    out.edges = {q: es for q, es in out.edges.items() if q in keep}
    out.accepting &= keep
    return out


def direct_simulation(a: CubeNBA) -> dict:
    """sim[q] = set of states r that direct-simulate q (q <= r)."""
    states = list(a.edges)
    sim = {q: {r for r in states if q not in a.accepting or r in a.accepting} for q in states}
    changed = True
    while changed:
        changed = False
        for q in states:
            for r in list(sim[q]):
                if r == q:
                    continue
                for c, d in a.edges[q]:
                    cover = [c2 for c2, d2 in a.edges[r] if d2 in sim[d]]
                    if not covered(c, cover):
                        sim[q].discard(r)
                        changed = True
                        break
    return sim


def transient_states(a: CubeNBA) -> set:
    """States on no cycle: no run visits them twice, so whether they accept
    does not change the language."""
    succ = {q: [d for _, d in es] for q, es in a.edges.items()}
    return {c[0] for c in _sccs(list(a.edges), lambda q: succ[q])
            if len(c) == 1 and c[0] not in succ[c[0]]}


def simulation_reduce(a: CubeNBA, prefer=None, transient_accepting: bool | None = None) -> CubeNBA:
    """Quotient by simulation equivalence, then prune little brothers; repeat.

    Transient states (on no cycle) may be accepting or not without changing
    the language; `transient_accepting` True/False fixes them so before each
    round (it lets, e.g., an initial state merge with a state that has the
    same transitions); None (default) tries both and keeps the smaller result.
    """
    if transient_accepting is None:
        results = [simulation_reduce(a.copy(), prefer, flag) for flag in (False, True)]
        return min(results, key=lambda b: (len(b.edges), sum(map(len, b.edges.values()))))
    a = prune_empty(a)
    while a.init is not None:
        tr = transient_states(a)
        if transient_accepting:
            a.accepting |= tr
        else:
            a.accepting -= tr
        sim = direct_simulation(a)
        states = list(a.edges)
        rank = {q: i for i, q in enumerate(states)}
        key = prefer or (lambda q: (q != a.init, rank[q]))
        rep = {}
        for q in states:
            cls = [r for r in sim[q] if q in sim[r]]
            rep[q] = min(cls, key=key)
        new_edges = {}
        for q in states:
            if rep[q] != q:
                continue
            seen = set()
            es = []
            for c, d in a.edges[q]:
                item = (c, rep[d])
                if item not in seen:
                    seen.add(item)
                    es.append(item)
            new_edges[q] = es
        # little brothers (on the quotient, with sim restricted to representatives)
        pruned = {}
        for q, es in new_edges.items():
            keep = []
            for i, (c, d) in enumerate(es):
                bigger = [c2 for j, (c2, d2) in enumerate(es)
                          if d2 != d and d2 in sim[d] and d not in sim[d2]]
                same = [c2 for j, (c2, d2) in enumerate(es)
                        if j != i and d2 == d and c2 < c]
                if (bigger and covered(c, bigger)) or same:
                    continue
                keep.append((c, d))
            pruned[q] = keep
        b = prune_empty(CubeNBA(a.atoms, rep[a.init], {q for q in a.accepting if rep[q] == q},
                                pruned))
        if (len(b.edges), sum(map(len, b.edges.values()))) == \
                (len(a.edges), sum(map(len, a.edges.values()))):
            return b
        a = b
    return a
