"""Lowering of a syntactically safe LTL spec to an invariant over its monitors.

Each conjunct monitor (monitors/safety.py) becomes a state variable
``<spec>_q<k>`` (the DFA state after the ticks before this one, initially
the DFA's initial state) and a definition ``<spec>_succ<k>``: the state
after reading this tick's letter (the spec's atoms on the pre-tick state
and the tick's node statuses). ``next(q) = succ``. The invariant is
"no ``succ`` is dead": at trace state i it covers ticks 0..i, so a
counterexample is the finite path up to the tick that completes a bad prefix.
A conjunct ``G c`` with c free of temporal operators needs no monitor: it is c.
The monitor symbols have provenance kind 'aux': traces show the model, not them.
"""
from __future__ import annotations

from ...ltl import formula as L
from ...monitors.safety import SafetyMonitor
from ..names import sanitize
from ..provenance import Provenance
from ..ts import BOOL, FALSE, Const, IntT, Ref, and_, eq, not_, or_
from .monitors import dfa_successor


class SafetySpecs:
    """Mixin of the lowering (needs `Symbols`, `Expressions`)."""

    safety_vars: list  # the monitor state variables, declared after a BT.CPP tree's VAR blocks

    def safety_invariant(self, name: str, monitors: list[SafetyMonitor], env):
        """The invariant expression of a safe spec lowered as its conjunct monitors."""
        live = []
        for k, m in enumerate(monitors):
            if m.dead is None:
                continue  # this conjunct has no bad prefix
            c = m.conjunct
            if isinstance(c, L.UnOp) and c.op == "G" and not L.is_temporal(c.arg):
                live.append(self.formula(c.arg, env))  # G c: c in every state, no monitor needed
                continue
            dfa = m.dfa
            if dfa.n_states == 1:  # unsatisfiable: dead from the start
                live.append(FALSE)
                continue
            atoms = {}
            for p, payload in m.payloads.items():
                x = self.expr(payload, env, spec=True)
                atoms[p] = x if isinstance(x, (Ref, Const)) else Ref(self.define(
                    f"{sanitize(name)}_{p}_{k}", x, BOOL, Provenance("aux", detail=f"spec {name} monitor {k} atom {p}")))
            qt = IntT(0, dfa.n_states - 1)
            sv = self.state_var(f"{sanitize(name)}_q{k}", qt, (dfa.initial,),
                                Provenance("aux", detail=f"spec {name} monitor {k} state"),
                                comment=f"spec {name}: state of the monitor of conjunct {k} before the tick")
            self.safety_vars.append(sv.name)
            succ = self.define(f"{sanitize(name)}_succ{k}", _successor(dfa, Ref(sv.name), atoms), qt,
                               Provenance("aux", detail=f"spec {name} monitor {k} successor"),
                               comment=f"spec {name}: monitor {k} after reading this tick")
            sv.next = Ref(succ)
            live.append(not_(eq(Ref(succ), Const(m.dead))))
        return and_(*live)


def _successor(dfa, q: Ref, atoms: dict):
    """The DFA's successor of state `q` on the letter given by the `atoms` expressions."""

    def guard(g):
        return or_(*[and_(*[atoms[a] if pol else not_(atoms[a]) for a, pol in sorted(cube)]) for cube in g])

    return dfa_successor(dfa, q, guard)
