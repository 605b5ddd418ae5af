"""BehaviorTree.CPP XML import (btcpp/): Nav2's shipped trees, names, line
comments, SubTree remapping, the leaves side file, BT.CPP 3 spellings, and
bad XML as one located line with exit 2. No engine is run here."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from btm_verify import api
from btm_verify.btcpp import import_text, load_xml
from btm_verify.cli import main
from btm_verify.dsl import model as m

NAV2 = Path(__file__).parents[1] / "fixtures" / "nav2_bts"
TREES = sorted(NAV2.glob("*.xml"))
SPECS = Path(__file__).parents[2] / "specs" / "nav2.spec"
LEAVES = Path(__file__).parents[2] / "specs" / "nav2_leaves.bt"


def _xml(tmp_path, body: str, name="t.xml", fmt="4", main_tree="Main") -> Path:
    p = tmp_path / name
    p.write_text(f'<root BTCPP_format="{fmt}" main_tree_to_execute="{main_tree}">\n{body}\n</root>\n')
    return p


def _error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_the_ten_nav2_trees_are_here():
    assert len(TREES) == 10 and (NAV2 / "LICENSE.nav2").is_file()


@pytest.mark.parametrize("xml", TREES, ids=lambda p: p.stem)
def test_nav2_tree_imports_and_checks_with_the_spec_library(xml):
    model = api.load(xml, spec_files=[SPECS])
    assert model.file == str(xml)
    assert set(model.specs) == {"recovery_after_failure", "failure_after_retries", "round_robin_fair"}
    elements = sum(1 for line in xml.read_text().splitlines()
                   if re.match(r"\s*<[A-Z]", line) and "<BehaviorTree" not in line)
    assert len(list(m.walk(model.root))) == elements  # one .bt node per XML node
    for n in m.walk(model.root):  # every node points back into the XML
        assert n.loc.file == str(xml), n
        assert xml.read_text().splitlines()[n.loc.line - 1].strip().startswith("<"), n


def test_names_kept_ids_counted_and_line_comments():
    xml = NAV2 / "navigate_to_pose_w_replanning_and_recovery.xml"
    text = import_text(xml).text
    assert "RecoveryNode(number_of_retries: 6) NavigateRecovery {  # navigate_to_pose_w_replanning_and_recovery.xml:9" in text
    assert "action ClearGlobalCostmap_Context {" in text  # name="ClearGlobalCostmap-Context"
    assert "    Sequence Sequence3 {" in text  # unnamed: ID + counter
    assert "WouldAControllerRecoveryHelp2" in text
    # a condition may succeed or fail, an action also run
    assert ("action GoalUpdated1 { GoalUpdated1_result := any {success, failure}; "
            "return GoalUpdated1_result }") in text
    assert "action Spin1 { Spin1_result := any {success, failure, running}; return Spin1_result }" in text
    assert "update {" in text and "  Spin1_result := success" in text  # reset after every tick
    assert 'RateController RateController1 {  # navigate_to_pose_w_replanning_and_recovery.xml:16 hz="1.0"' in text


def test_import_command_writes_a_checkable_bt(tmp_path, capsys):
    out = tmp_path / "nav.bt"
    xml = NAV2 / "navigate_w_replanning_time.xml"
    assert main(["import", str(xml), "-o", str(out)]) == 0
    model = api.load(out)
    assert [c.name for c in m.children(model.root)] == [
        "ControllerSelector1", "PlannerSelector1", "RateController1", "FollowPath1"]
    assert main(["import", str(xml), "-o", str(xml)]) == 2  # never over the XML
    assert "refusing to overwrite the input" in capsys.readouterr().err


def test_subtrees_with_remapping(tmp_path):
    xml = _xml(tmp_path, '''
  <BehaviorTree ID="Main">
    <Sequence>
      <SubTree ID="Dock" target="{home}"/>
      <SubTree ID="Dock" target="{home}"/>
      <SubTree ID="Dock" target="{charger}" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Dock">
    <Fallback name="dock">
      <IsBatteryCharging/>
      <DockRobot dock_id="{target}"/>
    </Fallback>
  </BehaviorTree>''')
    imp = import_text(xml)
    assert imp.text.count("subtree Dock =") == 1 and imp.text.count("subtree Dock_2 =") == 1
    assert 'dock_id="{home}"' in imp.text and 'dock_id="{charger}"' in imp.text
    model = load_xml(xml)
    ids = [n.id for n in m.walk(model.root)]
    assert ids[:4] == ["Sequence1", "Dock", "IsBatteryCharging1", "DockRobot1"]
    assert "Dock@2" in ids and "Dock_2" in ids


def test_leaves_side_file_by_id_and_by_name(tmp_path):
    xml = _xml(tmp_path, '''
  <BehaviorTree ID="Main">
    <Sequence>
      <IsBatteryLow name="low"/>
      <Spin/>
      <Spin name="spin_twice"/>
    </Sequence>
  </BehaviorTree>''')
    leaves = tmp_path / "leaves.bt"
    leaves.write_text("blackboard { battery: 0..3 = 3 }\n"
                      "check low = battery == 0\n"
                      "action Spin { battery := max(battery - 1, 0); return success }\n"
                      "action spin_twice { leaf_result := any {running, failure}; return leaf_result }\n"
                      "update { battery := any }\n")
    model = load_xml(xml, leaves=str(leaves))
    low, spin, twice = m.children(model.root)
    assert isinstance(low, m.Check) and low.name == "low"
    assert isinstance(spin, m.Action) and spin.name == "Spin1" and len(spin.body) == 2
    assert twice.body[0].var == "spin_twice_result" and set(twice.body[0].values) == {"running", "failure"}
    assert "battery" in model.variables
    assert {s.var for s in model.environment} == {"battery", "spin_twice_result"}  # one update, merged


def test_leaves_file_error_is_located_in_the_leaves_file(tmp_path, capsys):
    xml = _xml(tmp_path, '<BehaviorTree ID="Main"><Spin/></BehaviorTree>')
    leaves = tmp_path / "leaves.bt"
    leaves.write_text("blackboard { n: 0..3 = 0 }\n\naction Spin { n := n + 1; return success }\n")
    line = _error(capsys, ["import", str(xml), "--leaves", str(leaves)])
    assert line.startswith(f"{leaves}:3:") and "0..3" in line


def test_bt_cpp_3_spellings(tmp_path):
    xml = _xml(tmp_path, '''
  <BehaviorTree ID="Main">
    <SequenceStar name="steps">
      <Action ID="Wait" wait_duration="1"/>
      <RetryUntilSuccesful num_attempts="3"><Condition ID="GoalReached"/></RetryUntilSuccesful>
    </SequenceStar>
  </BehaviorTree>''', fmt="3")
    model = load_xml(xml)
    assert model.root.bt == "SequenceWithMemory" and model.root.name == "steps"
    retry = m.children(model.root)[1]
    assert retry.bt == "RetryUntilSuccessful" and retry.port("num_attempts") == 3


def test_groot_tree_nodes_model_declares_custom_leaves(tmp_path):
    xml = _xml(tmp_path, '''
  <BehaviorTree ID="Main"><Fallback><DoorOpen/><OpenDoor/></Fallback></BehaviorTree>
  <TreeNodesModel><Condition ID="DoorOpen"/><Action ID="OpenDoor"/></TreeNodesModel>''')
    text = import_text(xml).text
    assert "action DoorOpen1 { DoorOpen1_result := any {success, failure}; return DoorOpen1_result }" in text
    assert "action OpenDoor1 { OpenDoor1_result := any {success, failure, running}; return OpenDoor1_result }" in text


def test_user_node_library(tmp_path):
    lib = tmp_path / "my_nodes.xml"
    lib.write_text('<root BTCPP_format="4"><TreeNodesModel><Action ID="Beep"/></TreeNodesModel></root>')
    xml = _xml(tmp_path, '<BehaviorTree ID="Main"><Beep/></BehaviorTree>')
    assert isinstance(load_xml(xml, nodes=[str(lib)]).root, m.Action)


BAD = [
    ("not_xml", '<BehaviorTree ID="Main"><Sequence></BehaviorTree>', 2, "not well-formed XML"),
    ("unknown", '<BehaviorTree ID="Main">\n<Sequence>\n  <Frobnicate/>\n</Sequence></BehaviorTree>', 4,
     "unknown node <Frobnicate>: no node library entry"),
    ("no_subtree", '<BehaviorTree ID="Main">\n  <SubTree ID="Nope"/></BehaviorTree>', 3,
     "no BehaviorTree with ID 'Nope'"),
    ("recursive", '<BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree>\n'
                  '<BehaviorTree ID="A">\n<Sequence><Wait/><SubTree ID="A"/></Sequence></BehaviorTree>', 4,
     "SubTree 'A' includes itself (A -> A)"),
    ("missing_port", '<BehaviorTree ID="Main">\n<Repeat><Wait/></Repeat></BehaviorTree>', 3,
     "<Repeat> needs the port 'num_cycles'"),
    ("unknown_port", '<BehaviorTree ID="Main">\n<RecoveryNode retries="2"><Wait/><Spin/></RecoveryNode>'
                     '</BehaviorTree>', 3, "<RecoveryNode> has no port 'retries'"),
    ("bad_int", '<BehaviorTree ID="Main">\n<Repeat num_cycles="three"><Wait/></Repeat></BehaviorTree>', 3,
     "must be an integer"),
    ("two_children", '<BehaviorTree ID="Main">\n<Inverter><Wait/><Spin/></Inverter></BehaviorTree>', 3,
     "has 2 children, needs exactly 1"),
]


@pytest.mark.parametrize("case,body,line,message", BAD, ids=[b[0] for b in BAD])
def test_bad_xml_is_one_located_line(tmp_path, capsys, case, body, line, message):
    xml = _xml(tmp_path, body)
    for argv in (["import", str(xml)], ["check", str(xml)]):
        err = _error(capsys, argv)
        assert err.startswith(f"{xml}:{line}:"), err
        assert message in err and "error:" in err
        assert err.endswith(")"), err  # says what to do


def test_switch_variable_declared_from_its_cases(tmp_path):
    xml = _xml(tmp_path, '''
  <BehaviorTree ID="Main">
    <Switch2 variable="{mode}" case_1="docked" case_2="driving"><Wait/><Spin/><BackUp/></Switch2>
  </BehaviorTree>''')
    model = load_xml(xml)
    assert model.root.bt == "Switch2" and model.root.var.name == "mode"
    assert model.variables["mode"].type.members == ("docked", "driving", "mode_other")  # other = default
    assert dict(model.root.ports)["case_2"] == "driving"
