"""Same-tick re-ticks (issue 14) through the lowering, on NuSMV and ABC.

BT.CPP's Repeat ticks a child that was RUNNING and now succeeds again at once
(repeat_node.cpp: the while loop; the second run starts IDLE, so a success
there returns RUNNING by the wake-up rule). `Repeat(num_cycles: 3)` over a
leaf that runs once and then succeeds: tick 0 running; tick 1 the leaf
succeeds twice (count 2, running); tick 2 success. The verdicts must be
BT.CPP's (checked on the real library by test_btcpp_kinds.py's
repeat_loops_in_the_tick_after_a_running_child), and a counterexample's tick
trace shows both runs of the leaf in tick 1, confirmed by the interpreter.
"""
from __future__ import annotations

import pytest

from btm_verify import api
from btm_verify.dsl import loads
from btm_verify.engines.discovery import find_engine
from btm_verify.interp import Interpreter, check_invariant
from btm_verify.traces.render import render

MODEL = """
model repeat_rerun
environment { t: 0..7 = 0 }
blackboard { n: 0..7 = 0; pick: bool = false }
action Work { n := min(n + 1, 7); return if n == 1 then running else success }
action Pick { pick := any; return if pick then success else failure }
update { t := min(t + 1, 7) }
tree Sequence S { Repeat(num_cycles: 3) R { Work }; RetryUntilSuccessful(num_attempts: 2) Y { Pick } }
spec done_in_the_third_tick = invariant t == 2 -> success(R)
spec a_runs_twice_in_tick_one = invariant not (t == 2 and n == 3)
spec a_twice_means_success_twice = invariant (t == 1 and active(Work)) -> (success(Work) and not failure(Work))
spec b_fails_then_succeeds_in_one_tick = invariant not (failure(Pick) and success(Pick))
"""
WANT = {"done_in_the_third_tick": "holds", "a_runs_twice_in_tick_one": "violated",
        "a_twice_means_success_twice": "holds", "b_fails_then_succeeds_in_one_tick": "holds"}


@pytest.mark.engine
@pytest.mark.parametrize("engine", ["nusmv", "abc"])
def test_repeat_over_running_then_success_gives_btcpps_verdicts(engine):
    model = loads(MODEL, "r.bt")
    res = api.check(model, engine=find_engine(engine))
    assert res.fault is None, res.fault
    assert {r.result.name: r.result.verdict for r in res.reports} == WANT
    interp = Interpreter(model, {})
    for name, want in WANT.items():  # the interpreter's exhaustive search agrees
        assert (check_invariant(interp, model.specs[name].expr) is None) == (want == "holds"), name
    (r,) = [r for r in res.reports if r.result.name == "a_runs_twice_in_tick_one"]
    trace = r.trace
    assert trace is not None and trace.confirmed
    runs = [(x.id, x.run, x.status) for x in trace.ticks[1].nodes]
    assert ("Work", "", "success") in runs and ("Work", "@R.2", "success") in runs
    assert [x.id for x in trace.ticks[1].nodes].count("Work") == 2
    writes = [(w.var, w.new, w.run) for w in trace.ticks[1].writes]
    assert ("n", 2, "") in writes and ("n", 3, "@R.2") in writes  # the second run reads the first's write
    assert any("again in this tick" in str(line) for line in render(trace).renderables[2].split("\n"))


def test_retry_second_run_has_its_own_choice():
    """The re-run of a child gets its own choices (`<choice>@<node>.<k>`); Pick
    never returns running, so a failure (Pick was IDLE) returns running by the
    wake-up rule: one run per tick. Work's re-run reads no choice."""
    model = loads(MODEL, "r.bt")
    it = Interpreter(model, {})
    assert set(it.choice_domains()) == {"Pick.pick#1", "Pick.pick#1@Y.2"}
    state = next(iter(it.initial_states()))
    seen = []
    for _ in range(4):
        r = it.tick(state, {c: False for c in it.choice_domains()})
        seen.append({k: v for k, v in r.runs.items() if k[0] in ("Work", "Pick", "Y")})
        state = r.next_state
    assert seen[1] == {("Work", ""): "success", ("Work", "@R.2"): "success"}
    assert seen[2][("Pick", "")] == "failure" and seen[2][("Y", "")] == "running" and ("Pick", "@Y.2") not in seen[2]
