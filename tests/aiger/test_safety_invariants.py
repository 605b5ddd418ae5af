"""Safe LTL specs checked as invariants of their monitors (ir/lower/safety.py):
differential against NuSMV's own LTL check on small random models, with real
NuSMV and ABC; every counterexample is replayed by the interpreter and its
prefix confirmed bad by the strong semantics of the negation (traces/confirm.py)."""
from __future__ import annotations

import os
import random
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "ltl"))
from test_safety import random_safe  # noqa: E402

from btm_verify import api  # noqa: E402
from btm_verify.engines.discovery import find_engine  # noqa: E402
from btm_verify.ir.lower import LowerOptions  # noqa: E402
from btm_verify.ltl.formula import Atom, Const, Not, UnOp  # noqa: E402
from btm_verify.pipeline import MonitorOptions, lower_model  # noqa: E402

CONDITIONS = {"p0": "a", "p1": "b", "p2": "c == 2"}
BODIES = [
    "b := a; a := any {true, false}; c := if a then min(c + 1, 2) else 0; return success",
    "a := any {true, false}; b := not b; c := any {c, 0, min(c + 1, 2)}; return success",
    "c := if a then 2 else min(c + 1, 2); a := b; b := any {true, false}; return success",
]


def dsl(f) -> str:
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Atom):
        return f"({CONDITIONS[f.payload]})"
    if isinstance(f, Not):
        return f"(not {dsl(f.arg)})"
    if isinstance(f, UnOp):
        return f"({f.op} {dsl(f.arg)})"
    op = {"and": "and", "or": "or", "implies": "->", "iff": "<->"}.get(f.op, f.op)
    return f"({dsl(f.left)} {op} {dsl(f.right)})"


def random_model(tmp_path, seed: int, n_specs: int = 12):
    rng = random.Random(seed)
    specs = "\n".join(f"spec s{i} = ltl {dsl(random_safe(rng, 3))}" for i in range(n_specs))
    text = (f"model rnd{seed}\nblackboard {{ a: bool = false  b: bool = false  c: 0..2 = 0 }}\n"
            f"action step {{ {BODIES[seed % len(BODIES)]} }}\ntree step\n{specs}\n")
    path = tmp_path / f"rnd{seed}.bt"
    path.write_text(text)
    return api.load(path)


def verdicts(model, engine, as_invariant: bool) -> dict:
    lowered = lower_model(model, MonitorOptions(), LowerOptions(gf_as_ctl=True, safety_as_invariant=as_invariant))
    kinds = {p.spec: p.kind for p in lowered.ts.specs}
    assert set(kinds.values()) == {"invariant" if as_invariant else "ltl"}
    res = api.check(lowered, engine=engine, timeout=60)
    assert res.fault is None, res.fault
    for r in res.reports:
        if r.result.verdict == "violated":
            assert r.trace is not None and r.trace.confirmed, r.result.name
            if as_invariant:  # the finite path to the bad prefix's last tick
                assert r.trace.loop_start is None and "as invariant" in r.result.method
    return {r.result.name: r.result.verdict for r in res.reports}


@pytest.mark.parametrize("seed", range(6))
def test_invariant_form_agrees_with_nusmv_ltl(seed, tmp_path):
    model = random_model(tmp_path, seed)
    nusmv = find_engine("nusmv")
    want = verdicts(model, nusmv, as_invariant=False)
    assert set(want.values()) <= {"holds", "violated"}
    assert verdicts(model, nusmv, as_invariant=True) == want
    assert verdicts(model, find_engine("abc"), as_invariant=True) == want


def test_both_verdicts_occur(tmp_path):
    """The random specs are not all trivially true or false."""
    seen = set()
    for seed in range(6):
        seen |= set(verdicts(random_model(tmp_path, seed), find_engine("nusmv"), as_invariant=False).values())
    assert seen == {"holds", "violated"}


COUNTER = """model counter
const MAX = 5
blackboard { n: 0..MAX = 0 }
action inc { n := min(n + 1, MAX); return success }
tree inc
spec below = ltl (n < 3) W (n == 4)
spec jump = ltl G (n < MAX -> X n == MAX)
"""


@pytest.mark.parametrize("engine", ["nusmv", "abc"])
def test_counterexample_ends_at_the_bad_prefix_and_a_shorter_one_is_refused(engine, tmp_path):
    """`(n < 3) W (n == 4)` on a counter from 0: the bad prefix is complete when n
    reaches 3 (3 ticks, then the final state n = 3, where the spec is read). The
    same path one tick shorter is a good run so far: the confirmation refuses it."""
    from dataclasses import replace

    from btm_verify.errors import InternalError
    from btm_verify.traces.confirm import confirm

    path = tmp_path / "counter.bt"
    path.write_text(COUNTER)
    res = api.check(api.load(path), engine=find_engine(engine), timeout=60)
    assert res.fault is None, res.fault
    got = {r.result.name: r for r in res.reports}
    below = got["below"].trace
    assert got["below"].result.verdict == "violated" and below.confirmed
    assert len(below.ticks) == 3 and below.final_state == {"n": 3} and below.loop_start is None
    assert got["jump"].result.verdict == "violated" and len(got["jump"].trace.ticks) == 1  # n = 1 after tick 0
    shorter = replace(below, ticks=below.ticks[:-1], final_state=below.ticks[-1].state, confirmed=None)
    with pytest.raises(InternalError, match="not a bad prefix"):
        confirm(res.lowered.model, res.lowered.monitors, shorter)
