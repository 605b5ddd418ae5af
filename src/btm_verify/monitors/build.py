"""Monitor construction: Büchi automata → SubsetMonitor (the paper's) or DfaMonitor (exact LTL3).

``subset`` keeps the translator's automaton as it is; the monitor's state is
the set of Büchi states it may be in (empty → unsafe; an accepting state
with a true self-loop → safe; else unknown).

``dfa`` builds the exact three-valued monitor (Bauer, Leucker & Schallhart's
LTL3 construction):

1. translate φ and ¬φ (with the same translator);
2. prune from each automaton the states whose language is empty (over the
   feasible letters, see below);
3. determinize both by the subset construction, run in lockstep: a DFA state
   is a pair (S_φ, S_¬φ); S_φ = ∅ means no continuation satisfies φ (the
   prefix is bad: ``unsafe``), S_¬φ = ∅ means every continuation satisfies
   φ (good: ``safe``), otherwise ``unknown``;
4. minimize (Moore partition refinement, initial partition by verdict);
5. write each state's transitions as compact DNF guards (one per target),
   which partition all valuations.

Feasible letters. The atoms p0, p1, ... are conditions on the model's
variables, and not every valuation can occur (``move == left`` and
``move == right`` never hold together). When every atom is an expression we
can evaluate (variables with finite domains; table lookups and node statuses
count as free values), `feasible_letters` enumerates the valuations that can
occur, and the DFA is built over those letters only: verdicts are exact LTL3
for words over them, the other valuations are don't-cares that make the
guards smaller (and the paper's loop monitor shrink from 17 to 6 states).
Pass ``feasible=False`` for the plain construction over all 2^n valuations.

Monitors given only as a never claim (no formula, so no automaton for ¬φ):
``unsafe`` is exact as above (pruned subset empty); ``safe`` is sound but may
come late: a subset is safe when it contains a state of the greatest set U
of accepting states in which every feasible letter has an edge into U (then
every continuation has an accepting run; this includes ``accept_all``).
"""
from __future__ import annotations

from itertools import product
from typing import Sequence

from ..dsl.model import VariablesRead
from ..errors import BtmError, InternalError
from ..ltl import automata
from ..ltl.boolean import guard_letter, letters as all_letters, minimize
from ..ltl.buchi import Buchi
from ..ltl.formula import Not
from ..ltl.never_claim import parse_never_claim
from ..semantics import EvalError, ExprVisitor, apply_binary, apply_unary, domain_size, is_member
from .base import SAFE, UNKNOWN, UNSAFE, DfaMonitor, SubsetMonitor

MAX_DFA_ATOMS = 16


# --------------------------------------------------------------------------- letters


def valuations(atoms: Sequence[str]) -> list[dict]:
    """Every valuation of the atoms as a dict (for code generators)."""
    return [{a: (a in l) for a in atoms} for l in all_letters(atoms)]


def compact_guard(on_letters, atoms: Sequence[str], dont_care=()):
    """A compact DNF guard true on `on_letters` (sets of true atoms), false
    outside `on_letters | dont_care`."""
    return minimize(set(on_letters), set(dont_care), atoms)


class _Inputs(VariablesRead):
    """The free inputs of atom conditions: each variable, and each table lookup
    or node-status atom as one opaque value of its type."""

    def __init__(self):
        super().__init__()
        self.inputs: dict = {}

    def visit_Var(self, e):
        self.inputs[("var", e.name)] = e.type

    def visit_TableCall(self, e):
        self.inputs[("opaque", e)] = e.type

    def visit_NodeStatus(self, e):
        self.inputs[("opaque", e)] = e.type


class _Eval(ExprVisitor):
    """A condition's value for one assignment `env` of the `_Inputs` (the
    operators mean what semantics/ says; a zero divisor raises)."""

    def __init__(self, env: dict):
        self.env = env

    def visit_Lit(self, e):
        return e.value

    def visit_Var(self, e):
        return self.env[("var", e.name)]

    def visit_TableCall(self, e):
        return self.env[("opaque", e)]

    visit_NodeStatus = visit_TableCall

    def visit_Unary(self, e):
        return apply_unary(e.op, self.visit(e.arg))

    def visit_Binary(self, e):
        return apply_binary(e.op, self.visit(e.left), self.visit(e.right))

    def visit_Ite(self, e):
        return self.visit(e.then) if self.visit(e.cond) else self.visit(e.other)

    def visit_InSet(self, e):
        return is_member(tuple(self.visit(x) for x in e.elems), e.members)


def feasible_letters(atom_exprs: dict, atoms: Sequence[str], limit: int = 200_000):
    """The valuations of `atoms` that the DSL conditions `atom_exprs[p]` can
    take together, as a list of frozensets; None if we cannot tell (an
    expression we do not know, or more than `limit` input combinations;
    domain sizes are computed first, so a huge domain is never enumerated)."""
    collect = _Inputs()
    try:
        for p in atoms:
            collect.visit(atom_exprs[p])
    except (InternalError, KeyError):
        return None
    keys = list(collect.inputs)
    total = 1
    for k in keys:
        total *= domain_size(collect.inputs[k])
        if total > limit:
            return None
    domains = [collect.inputs[k].values() for k in keys]
    found = set()
    try:
        for combo in product(*domains):
            ev = _Eval(dict(zip(keys, combo)))
            found.add(frozenset(p for p in atoms if ev.visit(atom_exprs[p])))
    except (EvalError, InternalError, TypeError, KeyError):  # a zero divisor, an operator we do not model: no restriction
        return None
    order = {l: i for i, l in enumerate(all_letters(atoms))}
    return sorted(found, key=order.__getitem__)


# --------------------------------------------------------------------------- automata over letters


class _Explicit:
    """A Büchi automaton with its edges evaluated on an explicit letter list."""

    def __init__(self, b: Buchi, alphabet: list):
        self.b = b
        self.alphabet = alphabet
        self.succ = {q: [frozenset() for _ in alphabet] for q in b.states}
        for s, g, d in b.edges:
            for i, l in enumerate(alphabet):
                if guard_letter(g, l):
                    self.succ[s][i] = self.succ[s][i] | {d}
        graph = {q: set().union(*self.succ[q]) if alphabet else set() for q in b.states}
        self.live = automata.nonempty_states(graph, set(b.accepting))

    def init(self) -> frozenset:
        return frozenset([self.b.initial]) & self.live if self.b.initial is not None else frozenset()

    def step(self, S: frozenset, i: int) -> frozenset:
        out = set()
        for q in S:
            out |= self.succ[q][i]
        return frozenset(out) & self.live

    def universal_core(self) -> set:
        """Greatest U ⊆ accepting ∩ live with: every letter has an edge into U."""
        U = set(self.b.accepting) & self.live
        changed = True
        while changed:
            changed = False
            for q in list(U):
                if any(not (self.succ[q][i] & U) for i in range(len(self.alphabet))):
                    U.discard(q)
                    changed = True
        return U


def build_dfa(name: str, atoms: Sequence[str], pos: Buchi, neg: Buchi | None,
              alphabet: list | None = None) -> DfaMonitor:
    """The minimized three-valued DFA from the automata for φ (`pos`) and ¬φ
    (`neg`, or None for a never-claim-only monitor)."""
    atoms = tuple(atoms)
    if alphabet is None:
        if len(atoms) > MAX_DFA_ATOMS:
            raise BtmError(f"monitor {name}: {len(atoms)} atoms are too many for the dfa encoding",
                           hint="use the subset encoding")
        alphabet = all_letters(atoms)
    A = _Explicit(pos, alphabet)
    B = _Explicit(neg, alphabet) if neg is not None else None
    univ = A.universal_core() if B is None else set()

    def verdict(st):
        s1, s2 = st
        if not s1:
            return UNSAFE
        if (B is not None and not s2) or (B is None and s1 & univ):
            return SAFE
        return UNKNOWN

    order, trans = _determinize(A, B, len(alphabet))
    verdicts = [verdict(st) for st in order]
    block = _moore(verdicts, trans)
    rep, num = _bfs_numbering(block, trans)
    delta = _guards(rep, num, block, trans, alphabet, atoms)
    verd = [None] * len(num)
    for b, i in num.items():
        verd[i] = verdicts[rep[b]]
    return DfaMonitor(name=name, atoms=atoms, n_states=len(num), initial=0, delta=tuple(delta),
                      verdicts=tuple(verd))


def _determinize(A: _Explicit, B: _Explicit | None, n_letters: int) -> tuple[list, list]:
    """Subset construction of A and B in lockstep: (states (S_A, S_B) in BFS
    order from the initial one, transition rows state -> [successor per letter])."""
    start = (A.init(), B.init() if B else frozenset())
    index = {start: 0}
    order = [start]
    trans = []
    k = 0
    while k < len(order):
        st = order[k]
        k += 1
        row = []
        for i in range(n_letters):
            nxt = (A.step(st[0], i), B.step(st[1], i) if B else frozenset())
            if nxt not in index:
                index[nxt] = len(order)
                order.append(nxt)
            row.append(index[nxt])
        trans.append(row)
    return order, trans


def _moore(verdicts: list, trans: list) -> dict:
    """Moore partition refinement from the partition by verdict: state -> block."""
    states = range(len(verdicts))
    block = {s: verdicts[s] for s in states}
    while True:
        sig = {s: (block[s], tuple(block[t] for t in trans[s])) for s in states}
        ids: dict = {}
        new = {s: ids.setdefault(sig[s], len(ids)) for s in states}
        if len(ids) == len(set(block.values())):
            return new
        block = new


def _bfs_numbering(block: dict, trans: list) -> tuple[dict, dict]:
    """(block -> representative state, block -> number in BFS order from the initial block)."""
    rep: dict = {}
    for s in range(len(trans)):
        rep.setdefault(block[s], s)
    num = {block[0]: 0}
    queue = [block[0]]
    while queue:
        b = queue.pop(0)
        for t in trans[rep[b]]:
            if block[t] not in num:
                num[block[t]] = len(num)
                queue.append(block[t])
    return rep, num


def _guards(rep, num, block, trans, alphabet, atoms) -> list:
    """Each minimized state's transitions as compact DNF guards that partition
    all valuations (letters outside `alphabet` are don't-cares)."""
    full = all_letters(atoms) if len(alphabet) < 2 ** len(atoms) else alphabet
    dc = set(full) - set(alphabet)
    delta = []
    for b in sorted(num, key=num.__getitem__):
        targets: dict = {}
        for i, t in enumerate(trans[rep[b]]):
            targets.setdefault(num[block[t]], set()).add(alphabet[i])
        # the target with the most letters goes last and absorbs the leftover don't-cares
        dsts = sorted(targets, key=lambda d: (len(targets[d]), -d))
        free = set(dc)
        out = []
        for j, d in enumerate(dsts):
            if j == len(dsts) - 1:
                g = minimize(targets[d] | free, set(), atoms)
            else:
                g = minimize(targets[d], free, atoms)
                free -= {l for l in free if guard_letter(g, l)}
            out.append((num[b], g, d))
        delta.extend(sorted(out, key=lambda e: e[2]))
    return delta


# --------------------------------------------------------------------------- entry point


def monitor_atoms(decl) -> tuple:
    from ..ltl.boolean import atom_key
    return tuple(sorted(decl.atoms, key=atom_key))


def monitor_automata(decl, translator="builtin", translator_path=None, negation=True):
    """(atoms, Büchi for φ, Büchi for ¬φ or None) of a MonitorDecl."""
    from ..ltl.external import translate_with
    atoms = monitor_atoms(decl)
    if decl.formula is not None:
        pos = translate_with(decl.formula, translator, translator_path, atoms=atoms)
        neg = translate_with(Not(decl.formula), translator, translator_path, atoms=atoms) \
            if negation else None
        return atoms, pos, neg
    if decl.never_file is None:
        raise BtmError(f"monitor {decl.name} has neither a formula nor a never claim", decl.loc)
    try:
        with open(decl.never_file, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise BtmError(f"cannot read never claim {decl.never_file}: {exc.strerror}", decl.loc) from None
    return atoms, parse_never_claim(text, atoms=atoms, file=str(decl.never_file)), None


def build_monitor(decl, encoding: str = "dfa", translator: str = "builtin",
                  translator_path: str | None = None, feasible: bool | list = True):
    """Build the runtime monitor of a `dsl.model.MonitorDecl`.

    encoding 'dfa' → DfaMonitor (exact LTL3, minimized), 'subset' →
    SubsetMonitor (the paper's). `feasible`: True — restrict the DFA to the
    valuations the atoms' conditions can take (when computable); False — all
    valuations; or an explicit list of letters (frozensets of true atoms).
    """
    if encoding not in ("dfa", "subset"):
        raise BtmError(f"unknown monitor encoding {encoding!r}", hint="dfa or subset")
    atoms, pos, neg = monitor_automata(decl, translator, translator_path,
                                       negation=(encoding == "dfa"))
    if encoding == "subset":
        return SubsetMonitor(name=decl.name, atoms=atoms, buchi=pos)
    if feasible is True:
        alphabet = feasible_letters(decl.atoms, atoms)
    elif feasible is False or feasible is None:
        alphabet = None
    else:
        alphabet = list(feasible)
    return build_dfa(decl.name, atoms, pos, neg, alphabet)
