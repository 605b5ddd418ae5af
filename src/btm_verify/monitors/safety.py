"""Monitors of syntactically safe LTL specs, for checking them as invariants.

A safe spec φ (ltl/safety.py) is split into conjuncts; each conjunct's atoms
are numbered p0, p1, ... (ltl/abstraction.py), translated to a Büchi
automaton by the built-in translator, pruned to the states whose language
is not empty and determinized (monitors/build.py, over all 2^n letters):
the DFA's ``unsafe`` state is the one dead state (no continuation satisfies
the conjunct). A word violates φ iff some conjunct's DFA reaches its dead
state on a finite prefix, so "no conjunct monitor is dead after reading
this tick" is an invariant that holds iff φ holds on every run. A conjunct
``G c`` (c without temporal operators) needs no automaton (the lowering checks
c); when the other conjuncts have at most JOINT_ATOMS atoms together, one DFA
of their conjunction is used instead when its state needs fewer bits.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..ltl.abstraction import abstract
from ..ltl.formula import BinOp, Formula, UnOp, is_temporal
from ..ltl.safety import is_safety, safety_conjuncts
from ..ltl.translate import translate
from .base import UNSAFE, DfaMonitor
from .build import MAX_DFA_ATOMS, build_dfa


@dataclass(frozen=True)
class SafetyMonitor:
    """One conjunct's DFA; `payloads[p]` is the condition atom p stands for;
    `dead` the DFA state of a bad prefix (None: the conjunct cannot be violated)."""

    conjunct: Formula
    dfa: DfaMonitor
    payloads: dict
    dead: int | None


def safety_monitors(name: str, formula: Formula) -> list[SafetyMonitor] | None:
    """The conjunct monitors of spec `name`, or None when φ is not syntactically
    safe or a conjunct has more than MAX_DFA_ATOMS distinct atoms."""
    if not is_safety(formula):
        return None
    conjuncts = safety_conjuncts(formula)
    plain = [c for c in conjuncts if _is_g_condition(c)]  # G c: an invariant, no state
    temporal = [c for c in conjuncts if not _is_g_condition(c)]
    out = []
    for c in temporal:
        m = _monitor(name, len(out), c)
        if m is None:
            return None
        out.append(m)
    if len(out) > 1 and len({p for m in out for p in m.payloads.values()}) <= JOINT_ATOMS:
        joint = _monitor(name, 0, _conjunction(temporal))  # one DFA may need fewer bits than the parts
        if joint is not None and _bits(joint) < sum(_bits(m) for m in out):
            out = [joint]
    return out + [_monitor(name, len(out) + k, c) for k, c in enumerate(plain)]


JOINT_ATOMS = 6  # conjunct monitors over at most this many atoms together: also try one joint DFA


def _is_g_condition(c: Formula) -> bool:
    return isinstance(c, UnOp) and c.op == "G" and not is_temporal(c.arg)


def _conjunction(parts: list) -> Formula:
    f = parts[0]
    for c in parts[1:]:
        f = BinOp("and", f, c)
    return f


def _bits(m: SafetyMonitor) -> int:
    return (m.dfa.n_states - 1).bit_length()


def _monitor(name: str, k: int, c: Formula) -> SafetyMonitor | None:
    abstracted, payloads = abstract(c)
    atoms = tuple(payloads)
    if len(atoms) > MAX_DFA_ATOMS:
        return None
    dfa = build_dfa(f"{name}#{k}", atoms, translate(abstracted, atoms=atoms), None)
    dead = [i for i, v in enumerate(dfa.verdicts) if v == UNSAFE]
    return SafetyMonitor(c, dfa, payloads, dead[0] if dead else None)
