"""`G F p` as a safety output: the liveness-to-safety construction (Biere, Artho, Schuppan 2002).

`G F p` (LTL) and its CTL twin `AG AF p` (p without temporal operators; the
lowering emits that form for the BDD engines) fail exactly when a lasso exists
whose loop never meets p. The AIG guesses the loop start with a free input
`l2s_save`: at that frame it copies the current value of every state variable
into shadow latches and sets `l2s_saved`; `l2s_notp` remembers that p was false
in every frame since. The output

    bad = saved & notp & (state == shadow) & valid

is reachable iff such a lasso exists with every constraint holding on it. A
witness of frames 0..k that saved at frame j is the lasso s_0 … s_(k-1) with
the loop back to s_j (state k equals state j; the trace repeats state j last,
as NuSMV does).
"""
from __future__ import annotations

from ..ir.ts import Property, Temporal
from .builder import value


def gf_argument(prop: Property):
    """p if `prop` is `G F p` (LTL) or `AG AF p` (CTL) with p free of temporal operators."""
    e = prop.expr
    pairs = {"ltl": ("G", "F"), "ctl": ("AG", "AF")}.get(prop.kind)
    if pairs is None or not isinstance(e, Temporal) or e.op != pairs[0]:
        return None
    inner = e.args[0]
    if not isinstance(inner, Temporal) or inner.op != pairs[1]:
        return None
    p = inner.args[0]
    return None if _has_temporal(p) else p


def _has_temporal(e) -> bool:
    if isinstance(e, Temporal):
        return True
    for v in getattr(e, "__dict__", {}).values():
        for x in v if isinstance(v, tuple) else (v,):
            if isinstance(x, tuple):
                if any(_has_temporal(y) for y in x if hasattr(y, "__dict__")):
                    return True
            elif hasattr(x, "__dict__") and _has_temporal(x):
                return True
    return False


class Loop:
    """Finds the loop start in a simulated witness and cuts the lasso."""

    def __init__(self, saving: int):
        self.saving = saving

    def cut(self, frames, states):
        j = next(i for i, f in enumerate(frames) if value(f, self.saving))
        return states[:-1] + [dict(states[j])], j


def liveness_output(bl, prop: Property, valid: int | None = None):
    """(bad literal, Loop) of the liveness-to-safety product for `G F p` (`valid`:
    `bl.valid`, or `bl.valid_under(...)` with assumed lemmas)."""
    g = bl.g
    p = bl.ev(gf_argument(prop), bl.main)
    save = g.input(f"l2s_save_{prop.name}")
    saved = g.latch(f"l2s_saved_{prop.name}")
    saving = g.and_(save, saved ^ 1)
    g.set_next(saved, g.or_(saved, saving))
    same = []
    for name, _d, _scope, _lat, _xor in bl._latches:
        v = bl.values[name]
        for i, b in enumerate((v,) if isinstance(v, int) else v.bits):
            if b in (0, 1):  # a constant bit (the sign of a non-negative type) needs no shadow
                continue
            shadow = g.latch(f"l2s_{name}[{i}]")
            g.set_next(shadow, g.mux(saving, b, shadow))
            same.append(g.xor(shadow, b) ^ 1)
    notp = g.latch(f"l2s_notp_{prop.name}")
    g.set_next(notp, g.mux(saving, p ^ 1, g.and_(notp, p ^ 1)))
    bad = g.all_([saved, notp, bl.valid if valid is None else valid] + same)
    return bad, Loop(saving)


def k_liveness_output(bl, prop: Property, k: int) -> int:
    """The k-liveness output (Claessen, Sörensson 2012) for `G F p`: some valid prefix
    has more than k frames where the negation's Büchi automaton (F G !p) accepts.
    Unreachable for some k ⇒ `G F p` holds; reachable proves nothing."""
    g = bl.g
    p = bl.ev(gf_argument(prop), bl.main)
    jump = g.input(f"kl_jump_{prop.name}")
    mode = g.latch(f"kl_mode_{prop.name}")
    dead = g.latch(f"kl_dead_{prop.name}")
    now = g.or_(mode, jump)
    g.set_next(mode, now)
    g.set_next(dead, g.or_(dead, g.and_(now, p)))
    acc = g.all_([now, p ^ 1, dead ^ 1, bl.valid])
    prev = 1  # TRUE: at least 0 acceptances
    counts = []
    for i in range(k + 1):
        c = g.latch(f"kl_count{i + 1}_{prop.name}")
        counts.append((c, prev))
        prev = c
    for c, before in counts:
        g.set_next(c, g.or_(c, g.and_(before, acc)))
    return counts[-1][0]
