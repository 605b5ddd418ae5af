"""The VAR declaration order of trees with BT.CPP nodes (ir/lower/order.py):
one block per node in pre-order (a child ticked again in the same tick once
more per run, after its first), holding that node's memory, choice, leaf
choices, pinned statuses and the variables only it writes; models without BT.CPP nodes keep the three
groups. Only the order changes: NuSMV's verdicts are the same either way."""
from __future__ import annotations

import re
from pathlib import Path

from btm_verify import api
from btm_verify.btcpp import load_xml
from btm_verify.dsl import model as m
from btm_verify.engines.discovery import find_engine
from btm_verify.ir.lower import LowerOptions
from btm_verify.pipeline import MonitorOptions, lower_model

ROOT = Path(__file__).parents[2]
SMALL = ROOT / "tests" / "fixtures" / "btcpp" / "recovery_round_robin.xml"
NAV2 = ROOT / "tests" / "fixtures" / "nav2_bts" / "navigate_to_pose_w_replanning_and_recovery.xml"
SPECS, LEAVES = str(ROOT / "specs" / "nav2.spec"), str(ROOT / "specs" / "nav2_leaves.bt")


def _lowered(xml, order: bool):
    model = load_xml(xml, spec_files=[SPECS], leaves=LEAVES)
    return model, lower_model(model, MonitorOptions(), LowerOptions(gf_as_ctl=True, subtree_order=order))


def _declared(smv: str) -> list[str]:
    """VAR names in declaration order (main module, before DEFINE)."""
    main = smv[smv.index("MODULE main"):smv.index("\nDEFINE")]
    return re.findall(r"^  (\w+) :", main, re.M)


def test_blocks_follow_the_tree_in_pre_order():
    model, low = _lowered(NAV2, True)
    rank = {n.id: i for i, n in enumerate(m.walk(model.root))}
    owners, firsts = [], set()
    for _, names in low.ts.var_blocks:
        provs = [low.ts.provenance[n] for n in names if n in low.ts.provenance and low.ts.provenance[n].node]
        keys = {(p.node, p.run) for p in provs}
        assert len(keys) <= 1, names
        for node, run in keys:
            if run:  # a child ticked again in the same tick: after its first run
                assert node in firsts, (node, run)
            else:
                owners.append(rank[node])
                firsts.add(node)
    assert owners == sorted(owners) and len(owners) > 20
    decl = _declared(low.smv)
    # the root's memory comes first, and the recovery memory sits next to its own leaves' choices
    assert decl[0] == "bt_NavigateRecovery"
    i = decl.index("bt_RecoveryActions")
    # (after the RoundRobin's and its first child's pinned status and next memory, which the
    # root RecoveryNode's re-runs read)
    assert "ch_ClearLocalCostmap_Subtree_ClearLocalCostmap_Subtree_result_1" in decl[i:i + 8]
    assert sorted(decl) == sorted(_declared(_lowered(NAV2, False)[1].smv))  # the same VARs


def test_the_old_order_is_state_with_choices_beside_then_pinned():
    """Without subtree blocks and without an order file (no comparisons: smv/order.py gives none),
    each choice is declared right after the variable it writes (smv/emit.py), then the pinned VARs."""
    _, low = _lowered(NAV2, False)
    assert low.ts.var_blocks == []
    heads = re.findall(r"^VAR -- (.*)$", low.smv, re.M)
    assert heads == ["state: what persists from one tick to the next; in the order the tick first reads them, "
                     "each choice after the variable it writes",
                     "shared sub-expressions, pinned by INVAR below"]
    decl = _declared(low.smv)
    for c in low.ts.choices:
        var = low.ts.provenance[c.name].var
        if c.name in decl and var in decl:
            between = decl[decl.index(var) + 1:decl.index(c.name)]
            assert all(n.startswith("ch_") for n in between), (c.name, between)


def test_models_without_btcpp_nodes_keep_the_groups():
    low = api.lower(api.load(ROOT / "models" / "examples" / "memory.bt"))
    assert low.ts.var_blocks == []
    assert "by subtree" not in low.smv


def test_same_verdicts_in_both_orders():
    nusmv = find_engine("nusmv")
    got = []
    for order in (True, False):
        _, low = _lowered(SMALL, order)
        res = api.check(low, engine=nusmv, timeout=120)
        assert res.fault is None, res.fault
        got.append({r.result.name: r.result.verdict for r in res.reports})
    assert got[0] == got[1] and set(got[0].values()) <= {"holds", "violated"}
