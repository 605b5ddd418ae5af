"""Monitors of syntactically safe LTL specs, for checking them as invariants.

A safe spec φ (ltl/safety.py) is split into conjuncts; each conjunct's atoms
are numbered p0, p1, ... (ltl/abstraction.py), translated to a Büchi
automaton by the built-in translator, pruned to the states whose language
is not empty and determinized (monitors/build.py, over all 2^n letters):
the DFA's ``unsafe`` state is the one dead state (no continuation satisfies
the conjunct). A word violates φ iff some conjunct's DFA reaches its dead
state on a finite prefix, so "no conjunct monitor is dead after reading
this tick" is an invariant that holds iff φ holds on every run.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..ltl.abstraction import abstract
from ..ltl.formula import Formula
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
    out = []
    for k, c in enumerate(safety_conjuncts(formula)):
        abstracted, payloads = abstract(c)
        atoms = tuple(payloads)
        if len(atoms) > MAX_DFA_ATOMS:
            return None
        dfa = build_dfa(f"{name}#{k}", atoms, translate(abstracted, atoms=atoms), None)
        dead = [i for i, v in enumerate(dfa.verdicts) if v == UNSAFE]
        out.append(SafetyMonitor(c, dfa, payloads, dead[0] if dead else None))
    return out
