"""`btm-verify smv`: writes the .smv (and the provenance map), never the input file."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from btm_verify.cli import main
from test_smv_support import check_all

EXAMPLES = Path(__file__).parents[2] / "models" / "examples"


def test_smv_command_writes_model_and_provenance(tmp_path, capsys):
    src = tmp_path / "monitors.bt"
    shutil.copy(EXAMPLES / "monitors.bt", src)
    out, prov = tmp_path / "m.smv", tmp_path / "p.json"
    assert main(["smv", str(src), "-o", str(out), "--provenance", str(prov)]) == 0
    text = out.read_text()
    assert "MODULE main" in text and "INVARSPEC NAME test_sees_3 :=" in text
    doc = json.loads(prov.read_text())
    assert doc["generator"] == "btm-verify"
    pmap = doc["symbols"]
    assert pmap["x"] == {"kind": "var", "var": "x"}
    assert any(p["kind"] == "verdict" and p.get("detail") == "step" for p in pmap.values())
    # stdout mode and the subset encoding
    assert main(["smv", str(src), "--encoding", "subset"]) == 0
    assert "MODULE not3_step(q_" in capsys.readouterr().out


@pytest.mark.engine
def test_smv_command_without_monitor(tmp_path, capsys, nusmv):
    src = EXAMPLES / "monitors.bt"
    assert main(["smv", str(src), "--without-monitor", "not3"]) == 0
    text = capsys.readouterr().out
    assert "not3_step" not in text and "not3_test_step" in text
    got = check_all(nusmv, text, [("rof_never_unsafe", "invariant"), ("test_sees_3", "invariant")])
    assert got == {"rof_never_unsafe": True, "test_sees_3": True}


def test_smv_command_refuses_to_overwrite_input(tmp_path, capsys):
    src = tmp_path / "counter.bt"
    shutil.copy(EXAMPLES / "counter.bt", src)
    before = src.read_text()
    assert main(["smv", str(src), "-o", str(src)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err
    assert src.read_text() == before


def test_smv_command_unknown_monitor(capsys):
    assert main(["smv", str(EXAMPLES / "monitors.bt"), "--without-monitor", "nope"]) == 2
    assert "no monitor named" in capsys.readouterr().err
