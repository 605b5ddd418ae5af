"""Named node-semantics cases of the BehaviorTree.CPP 4 and Nav2 kinds (issue 14),
each taken from the reference sources (the line is cited) and checked on:

* real BT.CPP 4.8.2 (`behaviortreepy`) for the kinds its factory registers:
  the cited facts, and every node's status in every tick equal to the
  interpreter's;
* the interpreter, for Nav2's kinds (not in the wheel): the cited facts,
  derived by hand from shared/reference/nav2_behavior_tree; RecoveryNode's
  also on real BT.CPP with the oracle's port of recovery_node.cpp
  (test_btcpp_oracle.NavRecovery: real BT.CPP children);
* NuSMV through the lowering, all cases in one model: every node's status
  in every tick equal to the interpreter's (= BT.CPP's where it ran).

Plus the checker's located errors for BT.CPP nodes.
"""
from __future__ import annotations

import functools

import pytest
from randmodels import OracleCase, oracle_leaf, oracle_model
from test_btcpp_oracle import TICKS, batch_model, run_btcpp, run_interpreter

from btm_verify.dsl import loads
from btm_verify.dsl import model as m
from btm_verify.engines import Property
from btm_verify.errors import BtmError
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render

S, F, R, K = "success", "failure", "running", "skipped"
REF = "shared/reference/"


def leaf(nid, *script):
    full = tuple(script) + (script[-1],) * (TICKS - len(script))
    return oracle_leaf(nid, full, TICKS), {nid: full}


def bt(nid, kind, kids, **ports):
    return m.BtNode(nid, nid, kind, tuple(kids), tuple(ports.items()))


def case(seed, root, *scripts):
    merged = {}
    for s in scripts:
        merged.update(s)
    return OracleCase(seed, TICKS, oracle_model(root, TICKS, f"k{seed}"), merged)


def observed(ss: list):
    """A node's statuses in one tick as the facts write them: None (not ticked),
    the status (ticked once), or the tuple of statuses (ticked again in the tick)."""
    return None if not ss else ss[0] if len(ss) == 1 else tuple(ss)


def cases():
    """(name, case, facts {(tick, node): observed statuses}, source, on_btcpp):
    BT.CPP's kinds (the issue's surprises), then Nav2's."""
    out = []
    BT = REF + "behaviortree_cpp/"
    a, sa = leaf("c1_a", S)
    out.append(("repeat3_running_running_success", case(1, bt("c1_rep", "Repeat", [a], num_cycles=3), sa),
                {(0, "c1_rep"): R, (1, "c1_rep"): R, (2, "c1_rep"): S, (3, "c1_rep"): R},
                BT + "src/decorators/repeat_node.cpp:56 (wake-up: return RUNNING)", True))
    a, sa = leaf("c8_a", R, S)
    out.append(("repeat_loops_in_the_tick_after_a_running_child", case(8, bt("c8_rep", "Repeat", [a], num_cycles=3), sa),
                {(0, "c8_a"): R, (0, "c8_rep"): R, (1, "c8_a"): (S, S), (1, "c8_rep"): R, (2, "c8_a"): S,
                 (2, "c8_rep"): S},
                BT + "src/decorators/repeat_node.cpp:47,58 (prev_status RUNNING: the loop goes on; then IDLE: "
                "wake-up)", True))
    a, sa = leaf("c9_a", R, S)
    out.append(("repeat_finishes_in_the_second_run", case(9, bt("c9_rep", "Repeat", [a], num_cycles=2), sa),
                {(1, "c9_a"): (S, S), (1, "c9_rep"): S, (2, "c9_a"): S, (2, "c9_rep"): R},
                BT + "src/decorators/repeat_node.cpp:51 (do_loop false: the loop ends, SUCCESS)", True))
    a, sa = leaf("c10_a", R, F, F)
    r = bt("c10_retry", "RetryUntilSuccessful", [a], num_attempts=3)
    out.append(("retry_loops_in_the_tick_after_a_running_child", case(10, r, sa),
                {(1, "c10_a"): (F, F), (1, "c10_retry"): R, (2, "c10_a"): F, (2, "c10_retry"): F},
                BT + "src/decorators/retry_node.cpp:66,73 (the loop goes on after a running child)", True))
    a, sa = leaf("c11_a", S, R)
    b, sb = leaf("c11_b", R, F)
    r = bt("c11_retry", "RetryUntilSuccessful", [bt("c11_seq", "Sequence", [a, b])], num_attempts=3)
    out.append(("retry_second_run_returns_running", case(19, r, sa, sb),
                {(0, "c11_b"): R, (1, "c11_b"): F, (1, "c11_a"): R, (1, "c11_seq"): (F, R), (1, "c11_retry"): R},
                BT + "src/decorators/retry_node.cpp:86 (the loop's second run returns RUNNING)", True))
    a, sa = leaf("c12_a", R, S)
    inner = bt("c12_q", "Repeat", [a], num_cycles=2)
    out.append(("nested_repeats_rerun_inside_a_rerun", case(20, bt("c12_p", "Repeat", [inner], num_cycles=3), sa),
                {(1, "c12_a"): (S, S, S), (1, "c12_q"): (S, R), (1, "c12_p"): R, (2, "c12_q"): (S, R),
                 (3, "c12_p"): S},
                BT + "src/decorators/repeat_node.cpp:47 (each Repeat's loop, one inside the other)", True))
    a, sa = leaf("c2_a", S)
    b, sb = leaf("c2_b", F, F, S)
    swm = bt("c2_swm", "SequenceWithMemory", [a, b])
    out.append(("sequence_with_memory_keeps_index_after_failure", case(2, swm, sa, sb),
                {(0, "c2_a"): S, (0, "c2_swm"): R, (1, "c2_b"): F, (1, "c2_a"): None,
                 (2, "c2_a"): None, (2, "c2_b"): S, (2, "c2_swm"): S, (3, "c2_a"): S},
                BT + "src/controls/sequence_with_memory_node.cpp:63 (DO NOT reset current_child_idx_)", True))
    a, sa = leaf("c3_a", S)
    b, sb = leaf("c3_b", R)
    g, sg = leaf("c3_g", S, S, F, S)
    swm = bt("c3_swm", "SequenceWithMemory", [a, b])
    root = bt("c3_rs", "ReactiveSequence", [g, swm])
    out.append(("sequence_with_memory_keeps_index_when_halted", case(3, root, sa, sb, sg),
                {(1, "c3_b"): R, (2, "c3_swm"): None, (3, "c3_a"): None, (3, "c3_b"): R},
                BT + "src/controls/sequence_with_memory_node.cpp:110 (halt: reset commented out)", True))
    x, sx = leaf("c4_x", R, R, S)
    y, sy = leaf("c4_y", S, R, R)
    rf = bt("c4_rf", "ReactiveFallback", [x, y])
    out.append(("reactive_fallback_halts_the_other_running_child", case(4, rf, sx, sy),
                {(0, "c4_x"): R, (0, "c4_y"): None, (1, "c4_x"): R, (2, "c4_x"): S, (2, "c4_y"): None},
                BT + "src/controls/reactive_fallback.cpp:45 (haltChild(i) for i != index)", True))
    a, sa = leaf("c5_a", F, S)
    r = bt("c5_retry", "RetryUntilSuccessful", [a], num_attempts=3)
    other, so = leaf("c5_o", R, F, R)
    p = bt("c5_par", "Parallel", [r, other], success_count=2, failure_count=1)
    out.append(("retry_resets_its_count_on_halt", case(5, p, sa, so),
                {(0, "c5_retry"): R, (1, "c5_par"): F},
                BT + "src/decorators/retry_node.cpp:38 (halt: try_count_ = 0)", True))
    a, sa = leaf("c6_a", R, S, F)
    ro = bt("c6_once", "RunOnce", [a], then_skip=True)
    out.append(("run_once_skipped_forever", case(6, ro, sa),
                {(0, "c6_once"): R, (1, "c6_once"): S, (2, "c6_once"): K, (5, "c6_once"): K, (2, "c6_a"): None},
                BT + "include/behaviortree_cpp/decorators/run_once_node.h (already_ticked_ never reset)", True))
    a, sa = leaf("c7_a", F)
    b, sb = leaf("c7_b", R)
    c, sc = leaf("c7_c", R)
    p = bt("c7_par", "Parallel", [a, b, c], success_count=3, failure_count=3)
    out.append(("parallel_fails_when_success_unreachable", case(7, p, sa, sb, sc),
                {(0, "c7_par"): F, (0, "c7_b"): None},
                BT + "src/controls/parallel_node.cpp:117 ((children_count - failure_count_) < required)", True))
    return out + nav2_cases()


def nav2_cases():
    """Nav2's kinds (not in the wheel): facts derived from the cited lines."""
    out = []
    NAV = REF + "nav2_behavior_tree/plugins/"
    a, sa = leaf("n1_a", S, R, R)
    b, sb = leaf("n1_b", R, S, S)
    ps = bt("n1_pipe", "PipelineSequence", [a, b])
    out.append(("pipeline_keeps_earlier_children_running", case(11, ps, sa, sb),
                {(0, "n1_pipe"): R, (1, "n1_a"): R, (1, "n1_b"): S, (1, "n1_pipe"): S},
                NAV + "control/pipeline_sequence.cpp:55 (RUNNING before last_child_ticked_: go on)", False))
    main, sm = leaf("n2_main", F, F, S)
    rec, sr = leaf("n2_rec", R, S)
    rn = bt("n2_rn", "RecoveryNode", [main, rec], number_of_retries=1)
    out.append(("recovery_node_retries_main_after_recovery", case(12, rn, sm, sr),
                {(0, "n2_rec"): R, (1, "n2_rec"): S, (1, "n2_main"): F, (1, "n2_rn"): F},
                NAV + "control/recovery_node.cpp:65,100 (retry_count_ < number_of_retries_; ++)", True))
    main, sm = leaf("n3_main", F)
    rec, sr = leaf("n3_rec", S)
    rn = bt("n3_rn", "RecoveryNode", [main, rec], number_of_retries=1)
    out.append(("recovery_succeeding_retries_main_in_the_same_tick", case(13, rn, sm, sr),
                {(0, "n3_main"): (F, F), (0, "n3_rec"): S, (0, "n3_rn"): F, (1, "n3_main"): (F, F)},
                NAV + "control/recovery_node.cpp:42,100 (the while loop: main again in the same tick)", True))
    main, sm = leaf("n8_main", F, F, F, S)
    rec, sr = leaf("n8_rec", S)
    rn = bt("n8_rn", "RecoveryNode", [main, rec], number_of_retries=3)
    out.append(("recovery_with_more_retries_loops_in_the_same_tick", case(18, rn, sm, sr),
                {(0, "n8_main"): (F, F, F, F), (0, "n8_rec"): (S, S, S), (0, "n8_rn"): F,
                 (2, "n8_main"): (F, F, F, F), (3, "n8_main"): S, (3, "n8_rec"): None, (3, "n8_rn"): S},
                NAV + "control/recovery_node.cpp:42,65,100 (the while loop: main N+1 times, the recovery N "
                "times in one tick)", True))
    main, sm = leaf("n9_main", R, F, F, S)
    rec, sr = leaf("n9_rec", S, S, R, S)
    rn = bt("n9_rn", "RecoveryNode", [main, rec], number_of_retries=2)
    out.append(("recovery_loop_resumed_from_a_running_recovery", case(19, rn, sm, sr),
                {(0, "n9_rn"): R, (1, "n9_main"): (F, F, F), (1, "n9_rec"): (S, S), (1, "n9_rn"): F,
                 (2, "n9_main"): F, (2, "n9_rec"): R, (3, "n9_rec"): S, (3, "n9_main"): S, (3, "n9_rn"): S},
                NAV + "control/recovery_node.cpp:42,100 (a running recovery: resumed first, then main)", True))
    main, sm = leaf("n7_main", F)
    once, so = leaf("n7_o", R, S)  # the recovery: R, S, then skipped (RunOnce), at t == 3 a leaf: S
    late, sl = leaf("n7_late", S)
    never, sn = leaf("n7_never", S)
    rec = m.BtNode("n7_rec", "n7_rec", "Switch2", (late, never, bt("n7_once", "RunOnce", [once], then_skip=True)),
                   (("case_1", 3), ("case_2", TICKS)), m.Var("t", m.IntType(0, TICKS)))
    rn = bt("n7_rn", "RecoveryNode", [main, rec], number_of_retries=2)
    out.append(("recovery_skipped_keeps_retry_count", case(17, rn, sm, so, sl, sn),
                # tick 1: the recovery succeeds (count 1), main fails, the recovery is skipped: failure,
                # count kept; tick 3: one more success uses the retries up, so main runs twice, not 3 times
                {(0, "n7_rn"): R, (1, "n7_rec"): (S, K), (1, "n7_rn"): F, (2, "n7_rec"): K, (2, "n7_rn"): F,
                 (3, "n7_main"): (F, F), (3, "n7_rec"): S, (3, "n7_rn"): F, (4, "n7_rec"): K, (4, "n7_rn"): F},
                NAV + "control/recovery_node.cpp:75 (SKIPPED: index reset, no halt(): retry_count_ kept)", True))
    kids, scripts = [], []
    for i, sc in enumerate([(F,), (S,), (S,)]):
        x, s = leaf(f"n4_{i}", *sc)
        kids.append(x)
        scripts.append(s)
    rr = bt("n4_rr", "RoundRobin", kids, wrap_around=False)
    out.append(("round_robin_last_success_is_failure", case(14, rr, *scripts),
                {(0, "n4_rr"): S, (0, "n4_1"): S, (1, "n4_2"): S, (1, "n4_rr"): F, (2, "n4_0"): F, (2, "n4_1"): S},
                NAV + "control/round_robin_node.cpp:58 (`break` after the last child, then FAILURE)", False))
    a, sa = leaf("n5_a", R, S)
    b, sb = leaf("n5_b", S, S)
    nb = bt("n5_nb", "NonblockingSequence", [a, b])
    out.append(("nonblocking_sequence_ticks_all", case(15, nb, sa, sb),
                {(0, "n5_b"): S, (0, "n5_nb"): R, (1, "n5_nb"): S},
                NAV + "control/nonblocking_sequence.cpp:50 (RUNNING: all_success = false, go on)", False))
    a, sa = leaf("n6_a", R, F, S)
    p = bt("n6_ps", "PersistentSequence", [leaf("n6_z", S)[0], a])
    out.append(("persistent_sequence_resumes", case(16, p, sa, {"n6_z": (S,) * TICKS}),
                {(0, "n6_ps"): R, (1, "n6_z"): None, (1, "n6_ps"): F, (2, "n6_z"): S},
                NAV + "control/persistent_sequence.cpp:51 (failure: current_child_idx = 0)", False))
    return out


CASES = cases()


@pytest.mark.parametrize("name,case,facts,source,on_btcpp", CASES, ids=[c[0] for c in CASES])
def test_case_facts(name, case, facts, source, on_btcpp):
    got = run_interpreter(case)
    assert {k: observed(got[k[0]][k[1]]) for k in facts} == facts, f"interpreter vs {source}"
    if on_btcpp:
        want = run_btcpp(case)
        assert {k: observed(want[k[0]][k[1]]) for k in facts} == facts, f"real BT.CPP vs {source}"
        assert got == want


@pytest.mark.engine
def test_cases_on_nusmv(nusmv, tmp_path):
    batch = [(c, run_interpreter(c)) for _, c, _, _, _ in CASES]
    ts = lower(batch_model(batch), {})
    smv = tmp_path / "kinds.smv"
    smv.write_text(render(ts))
    by_name = {r.name: r for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
    verdicts = {p.spec: by_name[p.name].verdict for p in ts.specs}
    assert verdicts == {**{f"tree{c.seed}": "holds" for _, c, _, _, _ in CASES}, "control": "violated"}


# --------------------------------------------------------------------------- checker errors

HEAD = "action a { }\naction b { return running }\naction c { }\n"


@pytest.mark.parametrize("tree,msg", [
    ("Inverter { a; b }", "has 2 children, needs exactly 1"),
    ("RecoveryNode { a }", "needs exactly 2"),
    ("Repeat { a }", "needs the port 'num_cycles'"),
    ("Sequence(num_cycles: 2) { a }", "Sequence has no port 'num_cycles'"),
    ("Parallel(success_count: 3) { a; b }", "2 children but success_count 3"),
    ("Switch2(variable: nope, case_1: 1, case_2: 2) { a; b; c }", "must name a blackboard"),
    ("Repeat(num_cycles: true) { a }", "must be an integer"),
    ("RunOnce(then_skip: 1) { a }", "must be true or false"),
    ("Timeout(msec: 1.5) { a }", None),
    ("Sequence(num_cycles: 1.5) { a }", "no port"),
])
def test_checker_errors_are_located(tree, msg):
    text = HEAD + f"tree {tree}\n"
    if msg is None:
        loads(text, "t.bt")
        return
    with pytest.raises(BtmError) as e:
        loads(text, "t.bt")
    assert msg in str(e.value)
    assert e.value.loc is not None and e.value.loc.line == 4


# --------------------------------------------------------------------------- out-of-order children that write

# RecoveryNode ticks its recovery after the main child or, when the memory says
# so, before it; RoundRobin(wrap_around) starts anywhere. Children writing
# variables make each child's status read its own activity, and the activity
# reads a sibling's status in the other order: a define cycle that once
# stopped the lowering ("cyclic definition act_Main", Nav2's
# navigate_w_recovery_and_replanning_only_if_path_becomes_invalid.xml) and sent
# the AIGER bit-blaster into a RecursionError (models/examples/btcpp.bt).
CYCLE = """
model writes_out_of_order
blackboard { m: Status = success; r: Status = success; g: bool = false; d: Status = success;
            d2: Status = success; e: Status = success }
action Main { m := any; return m }
action Clear { r := any; return r }
action Goal { g := any; return if g then success else failure }
action D { d := any; return d }
action D2 { d2 := any; return d2 }
action Back { e := any; return e }
tree RecoveryNode(number_of_retries: 1) Root {
  PipelineSequence Pipe { Main; RecoveryNode(number_of_retries: 1) Inner { Clear; D } }
  ReactiveFallback Recover { Goal; RoundRobin(wrap_around: true) Rr { D2; Back } }
}
spec inner_both_only_after_failure = invariant (active(D) and active(Clear)) -> (failure(Clear) or success(D))
spec recovery_branch_only_after_failure = invariant active(Recover) -> (failure(Pipe) or not active(Pipe))
spec never_fails = invariant not failure(Root)
spec clear_and_d_never_both = invariant not (active(Clear) and active(D))
spec rr_one_child_when_first_succeeds = invariant success(D2) -> not active(Back)
spec root_fails_after_a_child_failed = invariant failure(Root) -> (failure(Pipe) or failure(Recover))
"""


@functools.lru_cache(maxsize=1)
def _cycle_verdicts() -> dict:
    """The interpreter's exhaustive verdicts on CYCLE (once for both engines)."""
    from differential_support import interpreter_verdicts
    return interpreter_verdicts(loads(CYCLE, "t.bt"))


@pytest.mark.engine
@pytest.mark.parametrize("engine", ["nusmv", "abc"])
def test_out_of_order_children_that_write(engine):
    from btm_verify import api
    from btm_verify.engines.discovery import find_engine

    model = loads(CYCLE, "t.bt")
    res = api.check(model, engine=find_engine(engine))
    assert res.fault is None, res.fault
    for r in res.reports:
        spec = model.specs[r.result.name]
        want = _cycle_verdicts()[spec.name]
        assert r.result.verdict == want, (engine, spec.name)
        if want == "violated":
            assert r.trace is not None and r.trace.confirmed, (engine, spec.name)
    assert {r.result.verdict for r in res.reports} == {"holds", "violated"}


def test_btcpp_example_on_abc_has_verdicts_not_a_traceback():
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).parents[2]
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", "models/examples/btcpp.bt",
                           "--engine", "abc"], capture_output=True, text=True, timeout=120, cwd=root)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 1, proc.stdout + proc.stderr  # holds/violated as its `# expect:` comments say
    assert "never_fails" in proc.stdout and "confirmed" in proc.stdout


def test_bit_blaster_cuts_an_aux_cycle_and_refuses_a_define_cycle():
    """A cycle through an AuxVar (x = v & !y, y = x & !v: one solution, x = v)
    is cut there, x built as an input pinned to its expression (its SMV
    meaning); a cycle of DEFINEs only is a one-line EngineError naming one."""
    from btm_verify.aiger.blast import Blaster
    from btm_verify.errors import EngineError
    from btm_verify.ir.ts import BOOL, AuxVar, Define, Ref, StateVar, TransitionSystem, and_, not_

    v = StateVar("v", BOOL, None, Ref("v"))
    x = and_(Ref("v"), not_(Ref("y")))
    ts = TransitionSystem("t", state_vars=[v], aux_vars=[AuxVar("x", BOOL, x)],
                          defines=[Define("y", BOOL, and_(Ref("x"), not_(Ref("v"))))])
    b = Blaster(ts)
    assert b._cuts == {"x"}
    with pytest.raises(EngineError) as e:
        Blaster(TransitionSystem("t", state_vars=[v], defines=[Define("y", BOOL, and_(Ref("x"), Ref("v"))),
                                                                Define("x", BOOL, Ref("y"))]))
    assert "cyclic definition" in e.value.one_line() and "\n" not in e.value.one_line()


# --------------------------------------------------------------------------- PathLongerOnApproach leaves its child running

PARKED = """
model path_longer_parks
action Ga { return success }
action Gb { return running }
tree PathLongerOnApproach P { Sequence Sq { Ga; Gb } }
spec a_never_after_b = ltl G (active(Gb) -> X G not active(Ga))
spec never_succeeds = invariant not success(P)
"""


def test_path_longer_on_approach_leaves_its_child_running():
    """decorator/path_longer_on_approach.cpp:38: closed → SUCCESS, the child is not
    halted; the Sequence resumes at Gb when P is ticked open again."""
    from btm_verify.interp import Interpreter
    model = loads(PARKED, "p.bt")
    it = Interpreter(model, {})
    state = next(iter(it.initial_states()))
    got = []
    for open_ in (True, False, False, True):
        r = it.tick(state, {c: open_ for c in it.choice_domains()})
        got.append((r.statuses["P"], r.statuses["Ga"], r.statuses["Gb"]))
        state = r.next_state
    assert got == [(R, S, R), (S, None, None), (S, None, None), (R, None, R)]


@pytest.mark.engine
def test_path_longer_on_approach_lowering_agrees(nusmv, tmp_path):
    from differential_support import assert_nusmv_agrees_with_interpreter
    model = loads(PARKED, "p.bt")
    assert_nusmv_agrees_with_interpreter(model, {}, nusmv, tmp_path, "parked")


def test_a_kept_retry_count_survives_a_parent_reset():
    """recovery_node.cpp:75 returns FAILURE without halt(); ControlNode::haltChild
    halts RUNNING children only (control_node.cpp:58): a reset keeps the count."""
    from btm_verify.interp import btcpp
    rn = next(c for n, c, _, _, _ in CASES if n == "recovery_skipped_keeps_retry_count").model.root
    assert btcpp.not_ticked(rn, (0, 1, True)) == (0, 1, True)
    assert btcpp.not_ticked(rn, (0, 1, False)) == btcpp.halted(rn, (1, 1, False)) == (0, 0, False)
