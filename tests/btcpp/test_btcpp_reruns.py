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

from pathlib import Path

import pytest

from btm_verify import api
from btm_verify.dsl import loads
from btm_verify.engines.discovery import find_engine
from btm_verify.interp import Interpreter
from btm_verify.traces.render import render
from differential_support import interpreter_verdicts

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
    assert interpreter_verdicts(model) == WANT  # the interpreter's exhaustive search agrees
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


# RecoveryNode: main and recovery write the same variable. A tick that resumes a
# running recovery runs recovery, then main (recovery_node.cpp: current_child_idx_
# is 1), so main's write is the last: x == 1 after tick 1. Lowered in the fixed
# order main, recovery, the tick would end with the recovery's x == 2.
WRITE_ORDER = """
model recovery_write_order
environment { t: 0..3 = 0 }
blackboard { x: 0..3 = 0 }
action Main { x := 1; return if t == 0 then failure else success }
action Rec { x := 2; return if t == 0 then running else success }
update { t := min(t + 1, 3) }
tree RecoveryNode(number_of_retries: 2) Root { Main; Rec }
spec main_writes_last_in_tick_1 = invariant t == 2 -> x == 1
spec rec_writes_last_in_tick_0 = invariant t == 1 -> x == 2
spec show_tick_1 = invariant not (t == 2 and x == 1)
"""

# after(x, n) for a node that runs several times in one tick is x after its LAST
# run. Tick 0: Main (x 1) fails, Rec succeeds, Main (x 2), Rec, Main (x 3) fails:
# retries used up. Tick 1: Main (x 4) succeeds; Rec is not ticked, so after(x, Rec)
# is x at its place (after Main).
AFTER_LAST = """
model recovery_after_last_run
environment { t: 0..3 = 0 }
blackboard { x: 0..7 = 0 }
action Main { x := min(x + 1, 7); return if t == 0 then failure else success }
action Rec { return success }
update { t := min(t + 1, 3) }
tree RecoveryNode(number_of_retries: 2) Root { Main; Rec }
spec main_last_run = invariant t == 0 -> after(x, Main) == 3
spec rec_last_run = invariant t == 0 -> after(x, Rec) == 2
spec rec_not_ticked_at_its_place = invariant t == 1 -> (after(x, Rec) == 4 and not active(Rec))
spec not_the_first_run = invariant t == 0 -> after(x, Main) == 1
"""
ORDER_WANT = {"main_writes_last_in_tick_1": "holds", "rec_writes_last_in_tick_0": "holds", "show_tick_1": "violated"}
AFTER_WANT = {"main_last_run": "holds", "rec_last_run": "holds", "rec_not_ticked_at_its_place": "holds",
              "not_the_first_run": "violated"}


@pytest.mark.engine
@pytest.mark.parametrize("engine", ["nusmv", "abc"])
@pytest.mark.parametrize("text,want", [(WRITE_ORDER, ORDER_WANT), (AFTER_LAST, AFTER_WANT)], ids=["order", "after"])
def test_recovery_runs_in_tick_order(engine, text, want):
    model = loads(text, "r.bt")
    res = api.check(model, engine=find_engine(engine))
    assert res.fault is None, res.fault
    assert {r.result.name: r.result.verdict for r in res.reports} == want
    assert interpreter_verdicts(model) == want
    for r in res.reports:
        assert r.trace is None or r.trace.confirmed, r.result.name
    if text is WRITE_ORDER:
        (r,) = [r for r in res.reports if r.result.name == "show_tick_1"]
        tick = r.trace.ticks[1]
        assert [x.id for x in tick.nodes] == ["Root", "Rec", "Main"]  # the resumed recovery first
        assert [(w.var, w.new) for w in tick.writes if w.var == "x"] == [("x", 1)]  # Rec's x := 2 changes nothing


def test_root_retries_used_means_failed_with_the_retries_used_up(tmp_path):
    """btcpp/spec_interface.py's `root_retries_used` (failure(root) and the
    recovery neither failed nor was skipped in the tick) with the full loop,
    where a status atom means "some run in this tick": on every reachable tick
    of a RecoveryNode with 2 retries it holds iff the root failed and its last
    child run in the tick was main failing, i.e. recovery_node.cpp's `FAILURE`
    with retry_count_ == number_of_retries (its only other ways to fail end with
    the recovery's run)."""
    from btm_verify.btcpp import load_xml
    from btm_verify.interp.explore import reachable_pairs
    root = Path(__file__).parents[2]
    spec = tmp_path / "used.spec"
    spec.write_text("spec used = invariant root_retries_used\n")
    model = load_xml(root / "tests" / "fixtures" / "btcpp" / "recovery_round_robin.xml", spec_files=[str(spec)])
    interp = Interpreter(model, {})
    rn = model.root
    main, rec = (c.id for c in rn.children)
    seen = {True: 0, False: 0}
    loops = 0
    for state, _, r in reachable_pairs(interp):
        kids = [(nid, s) for (nid, _run), s in r.runs.items() if nid in (main, rec)]
        want = r.statuses[rn.id] == "failure" and kids[-1] == (main, "failure")
        assert interp.holds(model.specs["used"].expr, state, r) == want, (state, r.runs)
        seen[want] += r.statuses[rn.id] == "failure"
        loops += sum(nid == main for nid, _ in kids) == 3
    assert seen[True] and seen[False] and loops  # both kinds of failure, and ticks with main run 3 times


def _writers_model(retries: int, nested: bool) -> str:
    """A RecoveryNode whose main and recovery both write x (main counts its
    runs in n), every leaf's status free."""
    rec = "Sequence Rs { Rec; Rec2 }" if nested else "Rec"
    return f"""
model rn_writers
blackboard {{ x: 0..3 = 0; ms: Status = success; rs: Status = success; r2: Status = success;
             n: 0..4 = 0 }}
action Main {{ x := 1; n := min(n + 1, 4); ms := any {{success, failure, running}}; return ms }}
action Rec {{ x := 2; rs := any {{success, failure, running}}; return rs }}
action Rec2 {{ x := 3; r2 := any {{success, failure}}; return r2 }}
tree RecoveryNode(number_of_retries: {retries}) Root {{ Main; {rec} }}
spec success_means_main_wrote_last = invariant success(Root) -> after(x) == 1
spec failure_ends_with_main_or_recovery = invariant failure(Root) -> ((after(x) == 1) != failure({"Rs" if nested else "Rec"}))
spec after_rec_is_its_write = invariant active(Rec) -> after(x, Rec) == 2
spec main_runs_at_most_n_plus_1 = invariant after(n) <= n + {retries + 1}
spec main_runs_n_plus_1_times = invariant not (n == 0 and after(n) == {retries + 1})
spec recovery_last_and_running = invariant not (running(Root) and after(x) != 1)
spec after_main_its_last_run = invariant active(Main) -> after(x, Main) == 1
"""


@pytest.mark.engine
@pytest.mark.parametrize("engine", ["nusmv", "abc"])
@pytest.mark.parametrize("retries,nested", [(1, False), (2, False), (3, False), (2, True)])
def test_recovery_writers_agree_with_the_interpreter(engine, retries, nested):
    """Lowering (RecoveryNode `apart`: the recovery's runs numbered by their
    place in the tick) vs the interpreter's exhaustive search, on every spec:
    the same verdicts, every counterexample confirmed."""
    model = loads(_writers_model(retries, nested), "w.bt")
    res = api.check(model, engine=find_engine(engine))
    assert res.fault is None, res.fault
    want = interpreter_verdicts(model)
    assert {r.result.name: r.result.verdict for r in res.reports} == want
    assert all(r.trace.confirmed for r in res.reports if r.trace is not None)
    assert want["main_runs_n_plus_1_times"] == "violated" and want["recovery_last_and_running"] == "violated"
    assert want["success_means_main_wrote_last"] == want["after_main_its_last_run"] == "holds"


def test_trace_shows_a_resumed_recovery_first():
    """Main and recovery write different variables (not `apart`: runs numbered
    by occurrence): the trace still lists tick 1 in BT.CPP's order, the running
    recovery resumed before main (interp/btcpp.tick_runs with the tick's runs)."""
    text = WRITE_ORDER.replace("action Rec { x := 2;", "action Rec { y := 2;").replace(
        "blackboard { x: 0..3 = 0 }", "blackboard { x: 0..3 = 0; y: 0..3 = 0 }") + \
        "spec tick_1_succeeds = invariant not (t == 1 and success(Root))\n"
    model = loads(text, "r.bt")
    res = api.check(model, specs=["tick_1_succeeds"], engine=find_engine("nusmv"))
    (r,) = res.reports
    assert r.result.verdict == "violated" and r.trace.confirmed
    assert [x.id for x in r.trace.ticks[0].nodes] == ["Root", "Main", "Rec"]
    assert [x.id for x in r.trace.ticks[1].nodes] == ["Root", "Rec", "Main"]


HAZARD = """
model hazard
environment { t: 0..3 = 0 }
blackboard { x: 0..3 = 0 }
action Main { x := 1; return if t == 0 then failure else success }
action Rec { return if t == 0 then running else success }
update { t := min(t + 1, 3) }
tree RecoveryNode(number_of_retries: 2) Root { Main; Rec }
spec s = invariant after(x, Rec) == 1
"""


def test_after_of_a_resumable_recovery_over_mains_write_is_a_located_error(tmp_path):
    """after(x, Rec) with x written by main, under a RecoveryNode numbered by
    occurrence whose recovery can be resumed: the lowering would order that
    stage wrongly in a resumed tick, so it refuses, one located line, exit 2.
    A recovery that never returns running is fine (no tick resumes it)."""
    import subprocess
    import sys
    bad = tmp_path / "hazard.bt"
    bad.write_text(HAZARD)
    p = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(bad), "--engine", "nusmv"],
                       capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    (line,) = p.stderr.strip().splitlines()
    assert line.startswith(f"{bad}:9:26: error: after(x, Rec): x is written by Main"), line
    ok = tmp_path / "fine.bt"
    ok.write_text(HAZARD.replace("then running else success", "then success else success"))
    p = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(ok), "--engine", "nusmv", "-q"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
