"""The built-in LTL → Büchi translator (LTL2BA's construction, plus simulation).

Algorithm (Gastin & Oddoux, "Fast LTL to Büchi automata translation",
CAV 2001 — the algorithm of LTL2BA), in five steps:

1. **Negation normal form** over literals, ∧, ∨, X, U, R (LTL2BA's V), with
   G a = false R a, F a = true U a, a W b = b R (a ∨ b), a → b = ¬a ∨ b,
   a ↔ b = (a ∧ b) ∨ (¬a ∧ ¬b). Smart constructors apply LTL2BA-style
   rewrites (X true = true, a U false = false, false U b = b, F F a = F a, ...)
   and flatten ∧/∨ into sets (so equal subformulas are one state).

2. **Very weak alternating automaton** (VWAA). States: the X-, U-, R-rooted
   subformulas and the literals behind an X. A transition is a pair (α, e):
   a cube α (conjunction of literals) and a set e of states (a conjunction).
   δ(p) = {(p, ∅)}, δ(a ∧ b) = δ(a) ⊗ δ(b), δ(a ∨ b) = δ(a) ∪ δ(b),
   δ(X a) = {(⊤, e) | e ∈ ā}, δ(a U b) = δ(b) ∪ (δ(a) ⊗ {(⊤, {a U b})}),
   δ(a R b) = δ(b) ⊗ (δ(a) ∪ {(⊤, {a R b})}), where ā is a's DNF as sets of
   states and ⊗ conjoins cubes and unions state sets (contradictory cubes
   vanish). The U-states are the co-Büchi final states: no branch of an
   accepting run stays in one forever. A transition (α1, e1) is dropped
   when another (α2, e2) has α1 ⇒ α2 and e2 ⊆ e1 (G&O's simplification).

3. **Transition-based generalized Büchi automaton** (GBA). States are sets
   of VWAA states (conjunctions), initial states the sets of φ̄; the
   transitions of e are ⊗ over q ∈ e of δ(q). One acceptance set T_u per
   U-state u = a U b: a transition (e, α, e') is in T_u iff u ∉ e', or some
   (β, e'') ∈ δ(u) has α ⇒ β, e'' ⊆ e' and u ∉ e'' (b was fulfilled).
   A transition is dropped when another from the same state has a weaker
   cube, a smaller target and belongs to at least the same sets (G&O's
   simplification of the GBA).

4. **Büchi automaton** by G&O's degeneralization: states (e, i) with
   i ∈ 0..r (r acceptance sets), accepting iff i = r; a transition t from
   (e, i) goes to level max{j | ∀ i < k ≤ j: t ∈ T_k} (counting from 0
   again when i = r). As LTL2BA does, a fresh initial state carries the
   union of the transitions of the initial states (e₀, 0).

5. **Reduction** — where we do better than LTL2BA: states with an empty
   language are removed, then the automaton is quotiented by direct-
   simulation equivalence and edges to "little brothers" are dropped,
   repeated to a fixpoint (see automata.py). Direct simulation subsumes
   LTL2BA's merging of states with identical transitions and its removal of
   subsumed transitions; each step preserves the language.

States are named like LTL2BA's: `accept_init` / `T0_init` (the initial
state), `accept_S<n>` (accepting), `T<i>_S<n>` (level i of the
degeneralization), `accept_all` (accepting, only a true self-loop), with n
numbered in breadth-first order. The empty language gives an automaton with
no states (printed `false;`).
"""
from __future__ import annotations

from .automata import CubeNBA, simulation_reduce, to_buchi
from .buchi import Buchi
from .formula import Atom, BinOp, Const, Formula, Not, UnOp, atoms as formula_atoms

# ----------------------------------------------------------------- 1. NNF

TT = ("t",)
FF = ("f",)


def _lit(name, pol):
    return ("l", name, pol)


def _mk_junction(items, tag, unit, zero):
    """The flattened conjunction (tag '&', unit TT, zero FF) or disjunction ('|', FF, TT)
    of `items`: `zero` if an item or a complementary literal pair is, `unit` if empty."""
    out = set()
    for f in items:
        if f == zero:
            return zero
        if f == unit:
            continue
        if f[0] == tag:
            out |= f[1]
        else:
            out.add(f)
    for f in out:
        if f[0] == "l" and _lit(f[1], not f[2]) in out:
            return zero
    if not out:
        return unit
    if len(out) == 1:
        return next(iter(out))
    return (tag, frozenset(out))


def _mk_and(items):
    return _mk_junction(items, "&", TT, FF)


def _mk_or(items):
    return _mk_junction(items, "|", FF, TT)


def _mk_x(a):
    return a if a in (TT, FF) else ("X", a)


def _mk_u(a, b):
    if b in (TT, FF) or a == FF or a == b:
        return b
    if a == TT and b[0] == "U" and b[1] == TT:  # F F x = F x
        return b
    if b[0] == "U" and b[1] == a:  # a U (a U c) = a U c
        return b
    return ("U", a, b)


def _mk_r(a, b):
    if b in (TT, FF) or a == TT or a == b:
        return b
    if a == FF and b[0] == "R" and b[1] == FF:  # G G x = G x
        return b
    if b[0] == "R" and b[1] == a:  # a R (a R c) = a R c
        return b
    return ("R", a, b)


def nnf(f: Formula, neg: bool = False):
    """Negation normal form of f (negated if `neg`) in the internal tuple form."""
    if isinstance(f, Const):
        return TT if f.value != neg else FF
    if isinstance(f, Atom):
        return _lit(str(f.payload), not neg)
    if isinstance(f, Not):
        return nnf(f.arg, not neg)
    if isinstance(f, UnOp):
        if f.op == "X":
            return _mk_x(nnf(f.arg, neg))
        if (f.op == "G") != neg:  # G a, or ¬F a = G ¬a
            return _mk_r(FF, nnf(f.arg, neg))
        return _mk_u(TT, nnf(f.arg, neg))  # F a, or ¬G a = F ¬a
    if isinstance(f, BinOp):
        op, l, r = f.op, f.left, f.right
        if op == "and":
            return (_mk_or if neg else _mk_and)([nnf(l, neg), nnf(r, neg)])
        if op == "or":
            return (_mk_and if neg else _mk_or)([nnf(l, neg), nnf(r, neg)])
        if op == "implies":
            return nnf(BinOp("or", Not(l), r), neg)
        if op == "iff":
            if neg:
                return _mk_or([_mk_and([nnf(l), nnf(r, True)]), _mk_and([nnf(l, True), nnf(r)])])
            return _mk_or([_mk_and([nnf(l), nnf(r)]), _mk_and([nnf(l, True), nnf(r, True)])])
        if op == "U":
            return _mk_r(nnf(l, True), nnf(r, True)) if neg else _mk_u(nnf(l), nnf(r))
        if op == "R":
            return _mk_u(nnf(l, True), nnf(r, True)) if neg else _mk_r(nnf(l), nnf(r))
        if op == "W":  # a W b = b R (a or b)
            return nnf(BinOp("R", r, BinOp("or", l, r)), neg)
    raise TypeError(f"not an LTL formula: {f!r}")


# ----------------------------------------------------------------- 2. VWAA

EMPTY = frozenset()


def _product(t1, t2):
    out = set()
    for c1, e1 in t1:
        for c2, e2 in t2:
            c = c1 | c2
            if len(c) == len({a for a, _ in c}):
                out.add((c, e1 | e2))
    return out


def _prune(trans):
    """Drop (α1, e1) when some other (α2, e2) has α2 ⊆ α1 and e2 ⊆ e1."""
    items = sorted(trans, key=lambda t: (len(t[0]) + len(t[1])))
    kept = []
    for c, e in items:
        if not any(c2 <= c and e2 <= e for c2, e2 in kept):
            kept.append((c, e))
    return frozenset(kept)


class _Vwaa:
    def __init__(self):
        self.memo = {}

    def bar(self, f):
        if f == TT:
            return {EMPTY}
        if f == FF:
            return set()
        if f[0] == "&":
            out = {EMPTY}
            for g in f[1]:
                out = {a | b for a in out for b in self.bar(g)}
            return _minimal_sets(out)
        if f[0] == "|":
            return _minimal_sets(set().union(*(self.bar(g) for g in f[1])))
        return {frozenset([f])}

    def delta(self, f):
        if f in self.memo:
            return self.memo[f]
        k = f[0]
        if k == "t":
            t = {(EMPTY, EMPTY)}
        elif k == "f":
            t = set()
        elif k == "l":
            t = {(frozenset([(f[1], f[2])]), EMPTY)}
        elif k == "&":
            t = {(EMPTY, EMPTY)}
            for g in f[1]:
                t = _product(t, self.delta(g))
        elif k == "|":
            t = set().union(*(self.delta(g) for g in f[1]))
        elif k == "X":
            t = {(EMPTY, e) for e in self.bar(f[1])}
        elif k == "U":
            t = set(self.delta(f[2])) | _product(self.delta(f[1]), {(EMPTY, frozenset([f]))})
        elif k == "R":
            t = _product(self.delta(f[2]), set(self.delta(f[1])) | {(EMPTY, frozenset([f]))})
        else:
            raise AssertionError(f)
        t = _prune(t)
        self.memo[f] = t
        return t


def _minimal_sets(sets):
    ordered = sorted(sets, key=len)
    kept = []
    for s in ordered:
        if not any(k <= s for k in kept):
            kept.append(s)
    return set(kept)


# ----------------------------------------------------------------- 3.-4. GBA and BA


def _gba_trans(vwaa, e, us_index):
    t = {(EMPTY, EMPTY)}
    for q in e:
        t = _product(t, vwaa.delta(q))
    out = []
    for c, e2 in t:
        acc = set()
        for u, i in us_index.items():
            if u not in e2 or any(b <= c and e3 <= e2 and u not in e3 for b, e3 in vwaa.delta(u)):
                acc.add(i)
        out.append((c, e2, frozenset(acc)))
    # G&O GBA simplification: drop t1 if some t2 has c2 ⊆ c1, e2 ⊆ e1, acc1 ⊆ acc2
    out.sort(key=lambda t: (len(t[0]) + len(t[1]), -len(t[2])))
    kept = []
    for c, e2, acc in out:
        if not any(c2 <= c and f2 <= e2 and acc <= a2 for c2, f2, a2 in kept):
            kept.append((c, e2, acc))
    return kept


def _u_states(f, out):
    if f[0] == "U":
        out.add(f)
    if f[0] in ("&", "|"):
        for g in f[1]:
            _u_states(g, out)
    elif f[0] in ("X",):
        _u_states(f[1], out)
    elif f[0] in ("U", "R"):
        _u_states(f[1], out)
        _u_states(f[2], out)
    return out


def _atom_order(f: Formula, atoms):
    if atoms is not None:
        return tuple(atoms)
    seen = []
    for a in formula_atoms(f):
        if str(a.payload) not in seen:
            seen.append(str(a.payload))
    return tuple(seen)


def translate(formula: Formula, atoms=None, reduce: bool = True) -> Buchi:
    """Translate an LTL formula over Atom(name) into a Büchi automaton.

    `atoms` fixes the atom tuple of the result (default: the formula's atoms
    in first-occurrence order). `reduce=False` skips step 5 (for tests).
    """
    atoms = _atom_order(formula, atoms)
    phi = nnf(formula)
    vwaa = _Vwaa()
    init_sets = vwaa.bar(phi)
    # Acceptance sets: one per U-subformula (sorted for determinism).
    us = sorted(_u_states(phi, set()), key=repr)
    us_index = {u: i for i, u in enumerate(us)}
    r = len(us)

    def nxt(i, acc):
        j = i if i < r else 0
        while j < r and j in acc:
            j += 1
        return j

    INIT = ("init",)
    edges: dict = {}
    accepting = set()
    todo = []
    init_edges = []
    gtrans_memo: dict = {}

    def gtrans(e):
        if e not in gtrans_memo:
            gtrans_memo[e] = _gba_trans(vwaa, e, us_index)
        return gtrans_memo[e]

    for e0 in init_sets:
        for c, e2, acc in gtrans(e0):
            init_edges.append((c, (e2, nxt(0, acc))))
    edges[INIT] = list(dict.fromkeys(init_edges))
    if r == 0:
        accepting.add(INIT)
    todo = [d for _, d in edges[INIT]]
    while todo:
        q = todo.pop()
        if q in edges:
            continue
        e, i = q
        if i == r:
            accepting.add(q)
        es = []
        for c, e2, acc in gtrans(e):
            d = (e2, nxt(i, acc))
            es.append((c, d))
            if d not in edges:
                todo.append(d)
        edges[q] = list(dict.fromkeys(es))
    nba = CubeNBA(atoms, INIT if init_sets else None, accepting,
                  edges if init_sets else {})
    if reduce:
        nba = simulation_reduce(nba)
    return _name(nba, r)


def _name(nba: CubeNBA, r: int) -> Buchi:
    if nba.init is None:
        return Buchi(atoms=tuple(nba.atoms), states=[], initial=None,
                     accepting=frozenset(), edges=[])
    order = [nba.init]
    seen = {nba.init}
    i = 0
    while i < len(order):
        q = order[i]
        i += 1
        for _, d in nba.edges[q]:
            if d not in seen:
                seen.add(d)
                order.append(d)

    def level(q):
        return 0 if q == ("init",) else (q[1] if isinstance(q, tuple) and len(q) == 2 else 0)

    names = {}
    n = 1
    accept_all = None
    for q in order:
        es = nba.edges[q]
        if (q != nba.init and q in nba.accepting and es
                and all(d == q for _, d in es) and any(not c for c, _ in es)):
            accept_all = q
            break
    for q in order:
        acc = q in nba.accepting
        if q == nba.init:
            names[q] = "accept_init" if acc else f"T{level(q)}_init"
        elif q == accept_all:
            names[q] = "accept_all"
        else:
            n += 1
            names[q] = f"accept_S{n}" if acc else f"T{level(q)}_S{n}"
    if accept_all is not None:  # LTL2BA prints accept_all last
        order.remove(accept_all)
        order.append(accept_all)
    nba.edges = {q: ([(frozenset(), q)] if q == accept_all else es) for q, es in nba.edges.items()}
    return to_buchi(nba, names, order)
