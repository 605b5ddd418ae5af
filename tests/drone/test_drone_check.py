"""Regression tests of the drone scenario through the real pipeline and NuSMV:
`btm-verify check models/drone_10x10*.bt …` with and without the monitors.

Each test runs the command line in a subprocess (exit codes 0 holds / 1
violated), reads the --json report, and checks the verdict and the shape of
the counterexample: a crash ends on an obstacle cell, a loop without the loop
monitor is a lasso in which the drone flies back and forth. Every
counterexample must have been confirmed by the interpreter's replay.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
REVERSE = {"left": "right", "right": "left", "up": "down", "down": "up"}

pytestmark = pytest.mark.engine


def obstacles(model: str) -> frozenset:
    from btm_verify.dsl import load

    return frozenset(load(MODELS / f"{model}.bt").views["grid"]["obstacles"])


def check(nusmv, tmp_path, model: str, spec: str, *without: str, extra=()):
    """Run `btm-verify check`; returns (exit code, the spec's JSON result, stdout)."""
    out = tmp_path / f"{model}-{spec}.json"
    cmd = [sys.executable, "-m", "btm_verify.cli", "check", str(MODELS / f"{model}.bt"), "--spec", spec,
           "--engine", str(nusmv.path), "--json", str(out), *extra]
    for m in without:
        cmd += ["--without-monitor", m]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode in (0, 1), proc.stderr
    data = json.loads(out.read_text())
    assert data["without_monitors"] == list(without)
    (result,) = [r for r in data["results"] if r["spec"] == spec]
    return proc.returncode, result, proc.stdout


@pytest.mark.parametrize("model", ["drone_10x10", "drone_10x10_sparse"])
def test_safety_holds_with_both_monitors(nusmv, tmp_path, model):
    code, result, _ = check(nusmv, tmp_path, model, "safety")
    assert code == 0
    assert result["verdict"] == "holds" and result["trace"] is None


def test_without_collision_monitor_the_drone_crashes(nusmv, tmp_path):
    code, result, stdout = check(nusmv, tmp_path, "drone_10x10", "safety", "collision")
    assert code == 1
    assert result["verdict"] == "violated"
    trace = result["trace"]
    assert trace["confirmed"] is True
    assert trace["loop_start"] is None
    final = trace["final_state"]
    assert (final["x"], final["y"]) in obstacles("drone_10x10")
    # every earlier state is safe: the crash is the last step
    for tick in trace["ticks"]:
        assert (tick["state"]["x"], tick["state"]["y"]) not in obstacles("drone_10x10")
    # the crash trace and its picture are printed
    assert "VIOLATED" in stdout and "ON AN OBSTACLE" in stdout


def test_liveness_holds_on_the_sparse_grid(nusmv, tmp_path):
    code, result, _ = check(nusmv, tmp_path, "drone_10x10_sparse", "liveness")
    assert code == 0 and result["verdict"] == "holds"


def _loop_moves(trace) -> tuple[list, list]:
    """The positions and moves of the lasso's loop part."""
    ticks = trace["ticks"][trace["loop_start"]:]
    states = [t["state"] for t in ticks] + [trace["final_state"]]
    moves = []
    for t in ticks:
        writes = [w for w in t["writes"] if w["var"] == "move"]
        # a tick that does not write `move` to a new value keeps the previous one
        moves.append(writes[-1]["new"] if writes else None)
    return [(s["x"], s["y"]) for s in states], moves


@pytest.mark.parametrize("spec", ["liveness", "liveness_ctl"])
def test_without_loop_monitor_the_drone_flies_back_and_forth(nusmv, tmp_path, spec):
    code, result, _ = check(nusmv, tmp_path, "drone_10x10_sparse", spec, "loop")
    assert code == 1 and result["verdict"] == "violated"
    trace = result["trace"]
    assert trace["confirmed"] is True
    assert trace["loop_start"] is not None
    loop = trace["ticks"][trace["loop_start"]:]
    # the lasso closes: the state after the last tick is the loop's first state
    first, final = loop[0]["state"], trace["final_state"]
    assert all(final[v] == first[v] for v in ("x", "y", "goal_x", "goal_y"))
    # never at the goal in the loop, the goal is a free cell
    obs = obstacles("drone_10x10_sparse")
    for t in loop:
        s = t["state"]
        assert (s["x"], s["y"]) != (s["goal_x"], s["goal_y"])
        assert (s["goal_x"], s["goal_y"]) not in obs
    # back and forth: the moves in the loop are a direction and its reverse, alternating
    states = [t["state"] for t in loop] + [final]
    cells = {(s["x"], s["y"]) for s in states}
    assert len(cells) == 2
    moves = []
    for a, b in zip(states, states[1:]):
        dx, dy = b["x"] - a["x"], b["y"] - a["y"]
        moves.append({(2, 0): "right", (-2, 0): "left", (0, 2): "up", (0, -2): "down"}[(dx, dy)])
    assert all(REVERSE[m] == n for m, n in zip(moves, moves[1:] + moves[:1]))


def test_headline_exit_codes(nusmv):
    """The README's two commands, as a user types them."""
    base = [sys.executable, "-m", "btm_verify.cli", "check", "models/drone_10x10.bt", "--spec", "safety",
            "--engine", str(nusmv.path)]
    ok = subprocess.run(base, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert ok.returncode == 0, ok.stderr
    assert "holds" in ok.stdout
    bad = subprocess.run(base + ["--without-monitor", "collision"], capture_output=True, text=True,
                         timeout=600, cwd=ROOT)
    assert bad.returncode == 1, bad.stderr
    assert "tick 0" in bad.stdout and "fly" in bad.stdout
