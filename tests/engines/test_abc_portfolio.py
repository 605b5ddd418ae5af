"""The portfolio (`--engine portfolio`): NuSMV BDDs and ABC PDR race; the report names the winner.

On drone_10x10_sparse, safety is settled by ABC's pdr first while liveness
(which PDR on the liveness-to-safety product cannot prove quickly) is won by
NuSMV's BDDs, so ABC must be killed. On one core (BTM_VERIFY_JOB_CORES=1, a
campaign worker's share) the two run in turn, ABC first. Afterwards no engine
process whose command line names the run's temporary folder is alive, and that
folder is empty.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "models" / "drone_10x10_sparse.bt"

pytestmark = pytest.mark.engine


def run(tmp_path, *extra, env=None):
    work = tmp_path / "tmp"
    work.mkdir()
    out = tmp_path / "r.json"
    cmd = [sys.executable, "-m", "btm_verify.cli", "check", str(MODEL), "--engine", "portfolio",
           "--json", str(out), "--timeout", "120", "-q", *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=ROOT,
                          env=dict(os.environ, **(env or {}), TMPDIR=str(work)))
    leftovers = subprocess.run(["pgrep", "-f", str(work)], capture_output=True, text=True).stdout
    assert leftovers == "", f"engine processes left running: {leftovers}"
    # the .bt parser (lark) keeps its grammar cache in TMPDIR on purpose: not an engine file
    left = [p for p in work.iterdir() if not p.name.startswith(".lark_cache")]
    assert left == [], "temporary files left behind"
    return proc, {r["spec"]: r for r in json.loads(out.read_text())["results"]}


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="the portfolio races only on 2+ cores")
def test_each_spec_answered_by_the_first_engine_with_a_verdict(tmp_path):
    proc, res = run(tmp_path, "--spec", "safety", "--spec", "liveness")
    assert proc.returncode == 0, proc.stderr
    assert res["drone_free"]["verdict"] == "holds" and "won" in res["drone_free"]["method"]
    assert res["safety"]["verdict"] == "holds" and res["safety"]["method"] == "= lemma drone_free"
    assert res["liveness"]["verdict"] == "holds"
    assert res["liveness"]["method"].startswith("bdd (nusmv won)")


def test_portfolio_counterexamples_are_confirmed(tmp_path):
    proc, res = run(tmp_path, "--spec", "safety", "--spec", "liveness", "--without-monitor", "loop")
    assert proc.returncode == 1, proc.stderr
    live = res["liveness"]
    assert live["verdict"] == "violated" and "won" in live["method"]
    assert live["trace"]["confirmed"] is True and live["trace"]["loop_start"] is not None


ONE_CORE = {"BTM_VERIFY_JOB_CORES": "1"}


def test_on_one_core_abc_goes_first_and_answers_safety(tmp_path):
    proc, res = run(tmp_path, "--spec", "safety", "--spec", "liveness", "--without-monitor", "loop", env=ONE_CORE)
    assert proc.returncode == 1, proc.stderr
    assert res["drone_free"]["method"] == "kind (abc, in turn)" and res["drone_free"]["verdict"] == "holds"
    live = res["liveness"]  # ABC finds the lasso well within its 30 s turn
    assert live["verdict"] == "violated" and live["method"].endswith("(abc, in turn)")
    assert live["trace"]["confirmed"] is True and live["trace"]["loop_start"] is not None


def test_on_one_core_a_spec_abc_cannot_prove_goes_to_nusmv_after_its_turn(tmp_path):
    """liveness holds: ABC (pdr on the liveness-to-safety product) has no verdict within its
    turn (here 5 s: half the step limit, --timeout 10), then NuSMV proves it (about 1 s)."""
    proc, res = run(tmp_path, "--spec", "liveness", "--timeout", "10", env=ONE_CORE)
    assert proc.returncode == 0, proc.stderr
    assert res["liveness"]["verdict"] == "holds" and res["liveness"]["method"] == "bdd (nusmv, in turn), as CTL"
