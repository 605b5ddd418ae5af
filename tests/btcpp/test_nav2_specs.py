"""specs/nav2.spec on Nav2's 10 shipped trees with real ABC: every tree
imports and checks the spec library, a second import of its export gives the
same verdicts, and a violation's tick trace names the XML's nodes (confirmed
by the interpreter). The verdict table is docs/btcpp-import.md's.

ABC, not NuSMV: with RecoveryNode's exact same-tick loop (Nav2's root has 6
retries: up to 7 copies of the navigation subtree in one tick) NuSMV does not
finish building the BDDs of the four recovery trees in 300 s, while ABC checks
every spec (invariants; the LTL specs are syntactically safe and checked as
invariants over their monitor, docs/specs-safety.md) in seconds."""
from __future__ import annotations

from pathlib import Path

import pytest

from btm_verify import api
from btm_verify.btcpp import export_xml, load_xml
from btm_verify.dsl import model as m
from btm_verify.engines.discovery import find_engine

ROOT = Path(__file__).parents[2]
NAV2 = Path(__file__).parents[1] / "fixtures" / "nav2_bts"
SPECS = str(ROOT / "specs" / "nav2.spec")
LEAVES = str(ROOT / "specs" / "nav2_leaves.bt")
# All 10 trees, the four with RecoveryNode and RoundRobin too: ABC takes 1-2 s
# per spec (scripts/bench_nav2.py --engine abc); LIMIT is far over that.
TREES = sorted(NAV2.glob("*.xml"))
LIMIT = 120
RECOVERY = ("navigate_through_poses_w_replanning_and_recovery", "navigate_to_pose_w_replanning_and_recovery",
            "navigate_w_recovery_and_replanning_only_if_path_becomes_invalid",
            "navigate_w_routing_global_planning_and_control_w_recovery")
SPEC_NAMES = ("recovery_after_failure", "failure_after_retries", "round_robin_fair")
# BT.CPP's semantics (the exact RecoveryNode loop), each violation confirmed by the
# interpreter: the six trees without recovery leaves, RecoveryNode or RoundRobin hold
# trivially; the four recovery trees violate all three (docs/btcpp-import.md says why).
EXPECTED = {p.stem: dict.fromkeys(SPEC_NAMES, "violated" if p.stem in RECOVERY else "holds") for p in TREES}
SMALL = Path(__file__).parents[1] / "fixtures" / "btcpp" / "recovery_round_robin.xml"


@pytest.fixture(scope="module")
def nusmv():
    return find_engine("nusmv")


def _verdicts(model, engine) -> tuple[dict, dict]:
    res = api.check(model, engine=engine, timeout=LIMIT)
    assert res.fault is None, res.fault
    return ({r.result.name: r.result.verdict for r in res.reports},
            {r.result.name: r.trace for r in res.reports if r.trace is not None})


@pytest.mark.parametrize("xml", TREES, ids=lambda p: p.stem)
def test_spec_library_and_round_trip_verdicts(xml, tmp_path, abc):
    model = load_xml(xml, spec_files=[SPECS], leaves=LEAVES)
    verdicts, traces = _verdicts(model, abc)
    assert verdicts == EXPECTED[xml.stem]
    exported = tmp_path / "exported.xml"
    exported.write_text(export_xml(model))
    again, _ = _verdicts(load_xml(exported, spec_files=[SPECS], leaves=LEAVES), abc)
    assert again == verdicts
    names = {n.name: n.loc for n in m.walk(model.root)}
    for spec, trace in traces.items():
        assert trace.confirmed, spec
        ran = {r.name for t in trace.ticks for r in t.nodes}
        assert ran and ran <= set(names), (spec, ran)  # the trace speaks the XML's node names
        assert all(names[r].file == str(xml) for r in ran)  # ... and each is located in the XML


def test_nav2_trees_checked_here():
    assert len(TREES) == 10 and {p.stem for p in TREES if "<RecoveryNode" in p.read_text()} == set(RECOVERY)


def test_recovery_and_round_robin_verdicts(nusmv):
    """Without a leaves file ControllerSelector may fail: the RecoveryNode then
    runs a recovery with no planner/controller failure (violated), and a
    RoundRobin whose three recoveries fail fails the tree with retries left
    (violated). RecoveryNode's haltChild(1) after a recovery's SUCCESS does not
    halt the (no longer running) RoundRobin, so its index moves on: fair."""
    model = load_xml(SMALL, spec_files=[SPECS])
    verdicts, traces = _verdicts(model, nusmv)
    assert verdicts == {"recovery_after_failure": "violated", "failure_after_retries": "violated",
                        "round_robin_fair": "holds"}
    first = traces["recovery_after_failure"].ticks[0]
    ran = {r.name: r.status for r in first.nodes}
    assert ran["ControllerSelector1"] == "failure" and ran["robin"] in ("failure", "running", "success")
    assert {r.name for r in first.nodes} <= {n.name for n in m.walk(model.root)}
    # with Nav2's leaves (selectors succeed) a recovery needs FollowPath to fail first
    refined, _ = _verdicts(load_xml(SMALL, spec_files=[SPECS], leaves=LEAVES), nusmv)
    assert refined["recovery_after_failure"] == "holds"


def test_counterexamples_reach_the_violation(abc):
    """A violated spec is explained by the path to the tick that completes the
    bad prefix: the recovery trace ends in a tick that runs a recovery action,
    the RoundRobin trace in one that ticks a RoundRobin child again."""
    model = load_xml(NAV2 / "navigate_to_pose_w_replanning_and_recovery.xml", spec_files=[SPECS], leaves=LEAVES)
    verdicts, traces = _verdicts(model, abc)
    assert verdicts["recovery_after_failure"] == verdicts["round_robin_fair"] == "violated"
    recovery = traces["recovery_after_failure"]
    last = {r.name for r in recovery.ticks[-1].nodes}
    assert len(recovery.ticks) > 1 and any(x.startswith(("Clear", "Spin", "Wait", "BackUp")) for x in last)
    robin = traces["round_robin_fair"]
    children = {c.name for n in m.walk(model.root) if n.name == "RecoveryActions" for c in n.children}
    assert len(robin.ticks) >= 2 and children & {r.name for r in robin.ticks[-1].nodes}  # the repeat: a later tick


CYCLIC = NAV2 / "navigate_w_recovery_and_replanning_only_if_path_becomes_invalid.xml"


@pytest.mark.parametrize("engine", ["nusmv", "abc"])
def test_recovery_nodes_whose_children_write_lower_and_check(engine):
    """This tree's RecoveryNodes have leaves that write their status variables:
    the lowering once stopped with "cyclic definition act_FollowPath1" (status
    aliases reading each other in the two tick orders). One cheap invariant:
    the root can fail in the first tick (main and the recovery branch fail),
    on NuSMV (BMC: its BDDs of this tree take minutes with the exact loop) and
    on ABC, the counterexample confirmed by the interpreter."""
    from btm_verify.interp import Interpreter, check_invariant

    model = load_xml(CYCLIC, spec_files=[SPECS], leaves=LEAVES)
    res = api.check(model, specs=["failure_after_retries"], engine=find_engine(engine),
                    **({"method": "bmc", "bound": 3} if engine == "nusmv" else {}))
    assert res.fault is None, res.fault
    (r,) = res.reports
    want = "holds" if check_invariant(Interpreter(model, {}), model.specs[r.result.name].expr) is None else "violated"
    assert r.result.verdict == want == "violated"
    assert r.trace.confirmed and len(r.trace.ticks) == 1
