"""`btm-verify export --format btcpp`: BT.CPP 4 XML, and import(export(m)) == m
(the same tree: kinds, names/ids, ports, leaf kinds) for Nav2's trees and for a
hand-written model with a reused subtree; py_trees kinds are located errors."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from btm_verify import api
from btm_verify.btcpp import export_xml, load_xml
from btm_verify.cli import main
from btm_verify.dsl import loads
from btm_verify.dsl import model as m

NAV2 = Path(__file__).parents[1] / "fixtures" / "nav2_bts"


def shape(model, n=None):
    """The tree as nested tuples: what import(export(m)) must keep."""
    n = model.root if n is None else n
    if isinstance(n, (m.Action, m.Check)):
        recorded = model.views.get("btcpp", {}).get(n.name)
        kind = recorded or ("condition" if isinstance(n, m.Check) else "action") + "_" + n.name
        return ("leaf", n.id, kind)
    var = n.var.name if n.var is not None else None
    return (n.bt, n.id, tuple(n.ports), var, tuple(shape(model, c) for c in n.children))


def _round_trip(model, tmp_path) -> object:
    out = tmp_path / "exported.xml"
    out.write_text(export_xml(model))
    return load_xml(out)


@pytest.mark.parametrize("xml", sorted(NAV2.glob("*.xml")), ids=lambda p: p.stem)
def test_nav2_round_trip(xml, tmp_path):
    first = load_xml(xml)
    again = _round_trip(first, tmp_path)
    assert shape(again) == shape(first)
    assert again.name == first.name


MODEL = """
model rt
enum Mode { idle, busy }
blackboard { mode: Mode = any; ok: bool = any }
check ready = ok
action work { return success }
action rest { return running }
action other { return failure }
subtree guarded = ReactiveSequence { ready; work }
tree Fallback main {
  Switch2(variable: mode, case_1: idle, case_2: busy) { guarded; Repeat(num_cycles: 3) { rest }; other }
  Parallel(success_count: -1, failure_count: 1) par { guarded; RunOnce(then_skip: false) { Inverter { ForceSuccess { Delay(delay_msec: 10) { SequenceWithMemory { AlwaysOk } } } } } }
}
action AlwaysOk { return success }
"""


def test_hand_written_model_round_trip(tmp_path):
    model = loads(MODEL, "rt.bt")
    text = export_xml(model)
    root = ET.fromstring(text.split("-->", 1)[1])
    assert root.attrib == {"BTCPP_format": "4", "main_tree_to_execute": "rt"}
    assert [b.attrib["ID"] for b in root.findall("BehaviorTree")] == ["rt", "guarded"]
    assert len(root.findall(".//SubTree[@ID='guarded']")) == 2
    switch = root.find(".//Switch2")
    assert switch.attrib == {"name": "Switch21", "variable": "{mode}", "case_1": "idle", "case_2": "busy"}
    models = {e.attrib["ID"]: e.tag for e in root.find("TreeNodesModel")}
    assert models == {"ready": "Condition", "work": "Action", "rest": "Action", "other": "Action",
                      "AlwaysOk": "Action"}
    leaves = tmp_path / "leaves.bt"  # the blackboard the Switch reads
    leaves.write_text("enum Mode { idle, busy }\nblackboard { mode: Mode = any }\n")
    out = tmp_path / "rt.xml"
    out.write_text(text)
    again = load_xml(out, leaves=str(leaves))
    assert shape(again) == shape(model)


def test_py_trees_kind_is_a_located_error(tmp_path, capsys):
    bt = tmp_path / "py.bt"
    bt.write_text("action a { return success }\naction b { return success }\n\ntree sequence { a; b }\n")
    assert main(["export", str(bt), "--format", "btcpp"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{bt}:4:6: error: node 'sequence1' is a py_trees sequence")
    assert "ReactiveSequence" in err and len(err.splitlines()) == 1


def test_export_command_output_policy(tmp_path, capsys):
    xml = NAV2 / "navigate_w_replanning_speed.xml"
    out = tmp_path / "tree.xml"
    assert main(["export", str(xml), "--format", "btcpp", "-o", str(out)]) == 0
    assert main(["export", str(xml), "-o", str(out)]) == 0  # ours: replaced
    assert "SpeedController" in out.read_text()
    mine = tmp_path / "mine.xml"
    mine.write_text("<root/>")
    assert main(["export", str(xml), "-o", str(mine)]) == 2  # not ours: kept
    assert mine.read_text() == "<root/>"
    assert main(["export", str(xml), "-o", str(xml)]) == 2  # never the input
    capsys.readouterr()
    assert shape(api.load(out)) == shape(api.load(xml))


LOADABLE = """
model loadable
blackboard { ok: bool = any }
check ready = ok
action work { return success }
action rest { return running }
subtree guarded = ReactiveSequence { ready; work }
tree Fallback main { guarded; Repeat(num_cycles: 2) { rest }; RetryUntilSuccessful(num_attempts: 3) { guarded } }
"""


def test_real_behaviortree_cpp_loads_and_ticks_the_export():
    import behaviortreepy as bt  # real BT.CPP 4, a declared test dependency (the test extra)
    model = loads(LOADABLE, "loadable.bt")
    factory = bt.BehaviorTreeFactory()
    ticked = []

    def leaf(name, status):
        def step(node):
            ticked.append(node.name())
            return status
        return step

    factory.register_simple_stateful_action("work", leaf("work", bt.NodeStatus.SUCCESS),
                                            leaf("work", bt.NodeStatus.SUCCESS))
    factory.register_simple_stateful_action("rest", leaf("rest", bt.NodeStatus.RUNNING),
                                            leaf("rest", bt.NodeStatus.RUNNING))
    factory.register_simple_stateful_action("ready", leaf("ready", bt.NodeStatus.FAILURE),
                                            leaf("ready", bt.NodeStatus.FAILURE))
    factory.register_behavior_tree_from_text(export_xml(model))
    tree = factory.create_tree("loadable")
    assert tree.tick_exactly_once() == bt.NodeStatus.RUNNING  # ready fails, so Repeat runs `rest`
    assert ticked == ["ready", "rest"]
