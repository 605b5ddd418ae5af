"""The drone regression with `--engine abc`: the monitors matter, and ABC's traces are real.

`btm-verify check models/drone_10x10*.bt --engine abc` in a subprocess: safety
holds with both monitors (`auto` = k-induction: safety is 1-inductive); without the collision monitor the drone
crashes (a confirmed finite trace ending on an obstacle); without the loop
monitor the liveness specs fail with a confirmed lasso in which the drone flies
back and forth (liveness to safety).
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"

pytestmark = pytest.mark.engine


def check(tmp_path, model: str, spec: str, *without: str):
    out = tmp_path / f"{model}-{spec}.json"
    cmd = [sys.executable, "-m", "btm_verify.cli", "check", str(MODELS / f"{model}.bt"), "--spec", spec,
           "--engine", "abc", "--json", str(out), "--timeout", "120", "-q"]
    for m in without:
        cmd += ["--without-monitor", m]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert proc.returncode in (0, 1), proc.stderr
    data = json.loads(out.read_text())
    assert data["engine"]["name"] == "abc"
    (result,) = [r for r in data["results"] if r["spec"] == spec]
    return proc.returncode, result


def obstacles(model: str) -> frozenset:
    from btm_verify.dsl import load

    return frozenset(load(MODELS / f"{model}.bt").views["grid"]["obstacles"])


@pytest.mark.parametrize("model", ["drone_10x10", "drone_10x10_dense"])
def test_safety_proved_by_k_induction_with_both_monitors(tmp_path, model):
    code, result = check(tmp_path, model, "safety")
    assert code == 0 and result["verdict"] == "holds" and result["trace"] is None
    assert result["method"] == "= lemma drone_free" and "induction" in result["message"]  # the same condition
    (lemma,) = [r for r in json.loads((tmp_path / f"{model}-safety.json").read_text())["results"]
                if r["spec"] == "drone_free"]
    assert lemma["kind"] == "lemma" and lemma["assumed"] and "1-induction (ind)" in lemma["message"]
    assert "assumes" not in result  # what the lemma assumed: nothing


def test_without_collision_monitor_abc_finds_the_crash(tmp_path):
    code, result = check(tmp_path, "drone_10x10", "safety", "collision")
    assert code == 1 and result["verdict"] == "violated"
    trace = result["trace"]
    assert trace["confirmed"] is True and trace["loop_start"] is None
    final = trace["final_state"]
    assert tuple((final["x"], final["y"])) in {tuple(c) for c in obstacles("drone_10x10")}


@pytest.mark.parametrize("spec", ["liveness", "liveness_ctl"])
def test_without_loop_monitor_abc_finds_the_back_and_forth_lasso(tmp_path, spec):
    code, result = check(tmp_path, "drone_10x10_sparse", spec, "loop")
    assert code == 1 and result["verdict"] == "violated"
    trace = result["trace"]
    assert trace["confirmed"] is True and trace["loop_start"] is not None
    loop = trace["ticks"][trace["loop_start"]:]
    first, final = loop[0]["state"], trace["final_state"]
    assert all(final[v] == first[v] for v in ("x", "y", "goal_x", "goal_y"))
    for t in loop:
        s = t["state"]
        assert (s["x"], s["y"]) != (s["goal_x"], s["goal_y"])
    assert len({(t["state"]["x"], t["state"]["y"]) for t in loop}) == 2
