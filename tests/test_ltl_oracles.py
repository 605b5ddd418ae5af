"""Independent oracles for the LTL/automata tests (no code shared with the
translator or with ltl/automata.py):

* `holds_on_lasso`: LTL semantics on u·v^ω, written from the definitions
  (fixpoints over the positions of the lasso);
* `Explicit`: a (generalized) Büchi automaton with predicate guards, its
  lasso acceptance and product emptiness decided with networkx SCCs over
  explicit letters;
* `lbt_automaton`: run Debian's lbt and read its generalized Büchi output.

The module also carries a few self-checks of the oracles themselves.
"""
from __future__ import annotations

import itertools
import random
import subprocess

import networkx as nx

from btm_verify.ltl.formula import FALSE, TRUE, Atom, BinOp, Const, Not, UnOp

ATOMS = ("p0", "p1", "p2", "p3")


# ----------------------------------------------------------------- random formulas

def random_formula(rng: random.Random, atoms, depth: int, allow_x: bool = True):
    if depth <= 0 or rng.random() < 0.2:
        r = rng.random()
        if r < 0.05:
            return TRUE if rng.random() < 0.5 else FALSE
        return Atom(rng.choice(atoms))
    un = ["not", "G", "F"] + (["X"] if allow_x else [])
    bi = ["and", "or", "implies", "iff", "U", "R", "W"]
    if rng.random() < 0.4:
        op = rng.choice(un)
        sub = random_formula(rng, atoms, depth - 1, allow_x)
        return Not(sub) if op == "not" else UnOp(op, sub)
    op = rng.choice(bi)
    return BinOp(op, random_formula(rng, atoms, depth - 1, allow_x),
                 random_formula(rng, atoms, depth - 1, allow_x))


def random_lasso(rng: random.Random, atoms, max_u=4, max_v=4):
    u = [frozenset(a for a in atoms if rng.random() < 0.5) for _ in range(rng.randint(0, max_u))]
    v = [frozenset(a for a in atoms if rng.random() < 0.5) for _ in range(rng.randint(1, max_v))]
    return u, v


# ----------------------------------------------------------------- LTL semantics on lassos

def holds_on_lasso(f, u, v) -> bool:
    """Does u·v^ω satisfy f?  Positions 0..n-1, after n-1 comes len(u)."""
    word = list(u) + list(v)
    n = len(word)
    nxt = list(range(1, n)) + [len(u)]

    def sat(g):  # set of positions where g holds
        if isinstance(g, Const):
            return set(range(n)) if g.value else set()
        if isinstance(g, Atom):
            return {i for i in range(n) if g.payload in word[i]}
        if isinstance(g, Not):
            return set(range(n)) - sat(g.arg)
        if isinstance(g, UnOp):
            a = sat(g.arg)
            if g.op == "X":
                return {i for i in range(n) if nxt[i] in a}
            if g.op == "F":
                return until(set(range(n)), a)
            if g.op == "G":
                return set(range(n)) - until(set(range(n)), set(range(n)) - a)
        if isinstance(g, BinOp):
            a, b = sat(g.left), sat(g.right)
            if g.op == "and":
                return a & b
            if g.op == "or":
                return a | b
            if g.op == "implies":
                return (set(range(n)) - a) | b
            if g.op == "iff":
                return {i for i in range(n) if (i in a) == (i in b)}
            if g.op == "U":
                return until(a, b)
            if g.op == "R":  # b holds until and including the first a, or forever
                return set(range(n)) - until(set(range(n)) - a, set(range(n)) - b)
            if g.op == "W":  # a U b, or G a
                g_a = set(range(n)) - until(set(range(n)), set(range(n)) - a)
                return until(a, b) | g_a
        raise TypeError(g)

    def until(a, b):  # least fixpoint: X = b ∪ (a ∩ pre(X))
        x = set(b)
        while True:
            y = x | {i for i in a if nxt[i] in x}
            if y == x:
                return x
            x = y

    return 0 in sat(f)


# ----------------------------------------------------------------- explicit automata

class Explicit:
    """states; init: set; acc: list of state sets (generalized Büchi; one set
    for plain Büchi; none: every infinite run accepts); trans[q]: list of
    (predicate on letter, dst)."""

    def __init__(self, states, init, acc, trans):
        self.states, self.init, self.acc, self.trans = list(states), set(init), acc, trans

    @staticmethod
    def from_buchi(b):
        def pred(guard):
            return lambda letter: any(all((a in letter) == pol for a, pol in cube) for cube in guard)
        trans = {q: [] for q in b.states}
        for s, g, d in b.edges:
            trans[s].append((pred(g), d))
        init = {b.initial} if b.initial is not None else set()
        return Explicit(b.states, init, [set(b.accepting)], trans)

    def accepts_lasso(self, u, v) -> bool:
        word = list(u) + list(v)
        n = len(word)
        nxt = list(range(1, n)) + [len(u)]
        G = nx.DiGraph()
        start = [(q, 0) for q in self.init]
        todo, seen = list(start), set(start)
        G.add_nodes_from(start)
        while todo:
            q, i = todo.pop()
            for pred, d in self.trans[q]:
                if pred(word[i]):
                    node = (d, nxt[i])
                    G.add_edge((q, i), node)
                    if node not in seen:
                        seen.add(node)
                        todo.append(node)
        return _fair_scc(G, [lambda node, s=s: node[0] in s for s in self.acc])

    def restricted_to(self, starts):
        return Explicit(self.states, set(starts), self.acc, self.trans)


def _fair_scc(G, acc_preds) -> bool:
    for comp in nx.strongly_connected_components(G):
        comp = list(comp)
        if len(comp) == 1 and not G.has_edge(comp[0], comp[0]):
            continue
        if all(any(p(node) for node in comp) for p in acc_preds):
            return True
    return False


def letters_of(atoms):
    return [frozenset(a for a, b in zip(atoms, bits) if b)
            for bits in itertools.product((0, 1), repeat=len(atoms))]


def product_nonempty(A: Explicit, B: Explicit, alphabet) -> bool:
    """Is L(A) ∩ L(B) nonempty (over words of `alphabet`)?"""
    G = nx.DiGraph()
    start = [(a, b) for a in A.init for b in B.init]
    G.add_nodes_from(start)
    todo, seen = list(start), set(start)
    while todo:
        a, b = todo.pop()
        for l in alphabet:
            for pa, da in A.trans[a]:
                if not pa(l):
                    continue
                for pb, db in B.trans[b]:
                    if pb(l):
                        node = (da, db)
                        G.add_edge((a, b), node)
                        if node not in seen:
                            seen.add(node)
                            todo.append(node)
    preds = [lambda n, s=s: n[0] in s for s in A.acc] + [lambda n, s=s: n[1] in s for s in B.acc]
    return _fair_scc(G, preds)


def nonempty_from(A: Explicit, starts, alphabet) -> bool:
    """Is there an accepted infinite word from some state in `starts`?"""
    G = nx.DiGraph()
    todo, seen = list(starts), set(starts)
    G.add_nodes_from(starts)
    while todo:
        q = todo.pop()
        for pred, d in A.trans[q]:
            if any(pred(l) for l in alphabet):
                G.add_edge(q, d)
                if d not in seen:
                    seen.add(d)
                    todo.append(d)
    return _fair_scc(G, [lambda n, s=s: n in s for s in A.acc])


def run_states(A: Explicit, word):
    S = set(A.init)
    for l in word:
        S = {d for q in S for pred, d in A.trans[q] if pred(l)}
    return S


# ----------------------------------------------------------------- lbt

def _prefix_pred(toks, pos):
    """Parse one prefix guard at toks[pos]; returns (predicate, next position)."""
    t = toks[pos]
    pos += 1
    if t == "t":
        return (lambda l: True), pos
    if t == "f":
        return (lambda l: False), pos
    if t == "!":
        a, pos = _prefix_pred(toks, pos)
        return (lambda l: not a(l)), pos
    if t in ("&", "|", "i", "e", "^"):
        a, pos = _prefix_pred(toks, pos)
        b, pos = _prefix_pred(toks, pos)
        return {"&": lambda l: a(l) and b(l), "|": lambda l: a(l) or b(l),
                "i": lambda l: (not a(l)) or b(l), "e": lambda l: a(l) == b(l),
                "^": lambda l: a(l) != b(l)}[t], pos
    return (lambda l, t=t: t in l), pos


def parse_lbt(text: str) -> Explicit:
    toks = text.split()
    n, m = int(toks[0]), int(toks[1])
    pos = 2
    states, init, acc, trans = [], set(), [set() for _ in range(m)], {}
    for _ in range(n):
        q = int(toks[pos]); is_init = toks[pos + 1] == "1"; pos += 2
        states.append(q)
        if is_init:
            init.add(q)
        while toks[pos] != "-1":
            acc[int(toks[pos])].add(q); pos += 1
        pos += 1
        trans[q] = []
        while toks[pos] != "-1":
            d = int(toks[pos])
            pred, pos = _prefix_pred(toks, pos + 1)
            trans[q].append((pred, d))
        pos += 1
    return Explicit(states, init, acc, trans)


def lbt_automaton(formula) -> Explicit:
    from btm_verify.ltl.syntax import to_lbt
    out = subprocess.run(["lbt"], input=to_lbt(formula) + "\n", capture_output=True,
                         text=True, timeout=30, check=True).stdout
    return parse_lbt(out)


# ----------------------------------------------------------------- self-checks

def test_lasso_evaluator_known_cases():
    from btm_verify.ltl.syntax import parse_ltl2ba as P
    p, q, e = frozenset({"p0"}), frozenset({"p1"}), frozenset()
    assert holds_on_lasso(P("[] <> p0"), [], [p, e])
    assert not holds_on_lasso(P("<> [] p0"), [], [p, e])
    assert holds_on_lasso(P("p0 U p1"), [p, p], [q])
    assert not holds_on_lasso(P("p0 U p1"), [p, e], [q])
    assert holds_on_lasso(P("p0 V p1"), [], [q])            # p1 forever
    assert not holds_on_lasso(P("p0 V p1"), [q], [e])
    assert holds_on_lasso(P("X p0"), [e, p], [e])
    assert holds_on_lasso(P("p0 W p1"), [], [p])


def test_lbt_oracle_agrees_with_semantics():
    from btm_verify.ltl.syntax import parse_ltl2ba as P
    rng = random.Random(7)
    for text in ["[] (p0 -> X !p1)", "<> p0", "p0 U (p1 && X p0)", "[] <> p0 && <> [] p1", "false"]:
        A = lbt_automaton(P(text))
        for _ in range(40):
            u, v = random_lasso(rng, ("p0", "p1"))
            assert A.accepts_lasso(u, v) == holds_on_lasso(P(text), u, v), (text, u, v)
