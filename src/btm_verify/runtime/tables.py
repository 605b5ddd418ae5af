"""Monitor automata (monitors/base.py) flattened into the tables generated code uses.

A *letter* is the integer whose bit i is the truth of atom i (in
`monitor.atoms` order). Every table below is computed by calling the monitor
object's own `step`/`verdict`, so the generated code is the model checker's
automaton by construction.

* dfa: `delta[s][letter]` (next state), `verdicts[s]`.
* subset: Büchi states numbered 0..m-1 in `buchi.states` order; a state is a
  bitmask; `succ[q][letter]` is the mask of successors of q on that letter;
  the next mask is the OR of `succ[q][letter]` over the set bits q.

When 2^k letters times the states would exceed `TABLE_LIMIT` entries, the
generators fall back to *guarded* code: every guard cube becomes
`(letter & mask) == value` and transitions are scanned in order.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import BtmError
from ..monitors.base import DfaMonitor, SubsetMonitor

TABLE_LIMIT = 1 << 16


def valuation(atoms, letter: int) -> dict:
    return {a: bool((letter >> i) & 1) for i, a in enumerate(atoms)}


def cube_mask(atoms, cube) -> tuple[int, int]:
    index = {a: i for i, a in enumerate(atoms)}
    mask = value = 0
    for a, pol in cube:
        mask |= 1 << index[a]
        if pol:
            value |= 1 << index[a]
    return mask, value


@dataclass
class Tables:
    name: str
    encoding: str
    atoms: tuple
    tabled: bool  # False: guarded transitions instead of tables
    # dfa
    n_states: int = 0
    initial: int = 0
    delta: list | None = None  # [s][letter] -> s'
    verdicts: tuple = ()
    guarded: list | None = None  # dfa: [(src, mask, value, dst)], subset: [(q, mask, value, dst_bit)]
    # subset
    state_names: tuple = ()
    initial_mask: int = 0
    succ: list | None = None  # [q][letter] -> mask
    safe_mask: int = 0

    @property
    def n_letters(self) -> int:
        return 1 << len(self.atoms)


def _first(transitions, L, name, s):
    for cubes, d in transitions:
        if any((L & m) == v for m, v in cubes):
            return d
    raise BtmError(f"monitor {name}: incomplete transition from state {s}")


def tables(monitor) -> Tables:
    atoms = tuple(monitor.atoms)
    k = len(atoms)
    if isinstance(monitor, DfaMonitor):
        t = Tables(monitor.name, "dfa", atoms, tabled=monitor.n_states << k <= TABLE_LIMIT,
                   n_states=monitor.n_states, initial=monitor.initial,
                   verdicts=tuple(monitor.verdict(s) for s in range(monitor.n_states)))
        if t.tabled:
            # DfaMonitor.step's own rule (first transition of the state whose guard holds),
            # with the transitions grouped by source once
            # (a guard holds on letter L iff some cube has (L & mask) == value)
            by_src = {s: [] for s in range(monitor.n_states)}
            for src, g, d in monitor.delta:
                by_src[src].append(([cube_mask(atoms, c) for c in g], d))
            t.delta = [[_first(by_src[s], L, monitor.name, s) for L in range(1 << k)]
                       for s in range(monitor.n_states)]
        else:
            t.guarded = [(src, *cube_mask(atoms, cube), dst) for src, guard, dst in monitor.delta for cube in guard]
        return t
    if isinstance(monitor, SubsetMonitor):
        b = monitor.buchi
        names = tuple(b.states)
        for s, _, d in b.edges:
            if s not in names or d not in names:
                raise BtmError(f"monitor {monitor.name}: edge {s} -> {d} uses an undeclared state")
        index = {s: i for i, s in enumerate(names)}
        m = len(names)
        t = Tables(monitor.name, "subset", atoms, tabled=max(m, 1) << k <= TABLE_LIMIT, state_names=names,
                   n_states=m)
        t.initial_mask = sum(1 << index[s] for s in monitor.initial)
        t.safe_mask = sum(1 << index[s] for s in monitor.safe_states())
        if t.tabled:
            t.succ = []
            # SubsetMonitor.step restricted to one source state, edges grouped by source once
            for q in names:
                out = [([cube_mask(atoms, c) for c in g], 1 << index[d]) for s, g, d in b.edges if s == q]
                row = []
                for L in range(1 << k):
                    mask = 0
                    for cubes, bit in out:
                        if any((L & m) == v for m, v in cubes):
                            mask |= bit
                    row.append(mask)
                t.succ.append(row)
        else:
            t.guarded = [(index[s], *cube_mask(atoms, cube), index[d]) for s, g, d in b.edges for cube in g]
        return t
    raise BtmError(f"not a monitor: {type(monitor).__name__}")


def mask_to_names(t: Tables, mask: int) -> frozenset:
    return frozenset(n for i, n in enumerate(t.state_names) if (mask >> i) & 1)


def names_to_mask(t: Tables, names) -> int:
    return sum(1 << t.state_names.index(n) for n in names)


def rows_text(rows, open_: str, close: str, joiner: str, per_line: int = 32, indent: str = "    ") -> str:
    """A table's rows as source text, `per_line` items a line: C `{…}` rows
    joined by ",\n", Python `(…,),` rows joined by "\n"."""
    out = []
    for r in rows:
        items = [str(x) for x in r]
        chunks = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
        out.append(indent + open_ + (",\n" + indent + " ").join(chunks) + close)
    return joiner.join(out)
