"""The BDD variable order file (smv/order.py): NuSMV's bit names, comparator groups
interleaved first and choices last, honoured by the real NuSMV (`-i`), and the same
verdicts (liveness holds here; tests/drone/test_drone_check.py finds the confirmed
lasso without the loop monitor, now with the order)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from btm_verify import api
from btm_verify.ir.ts import BoolT, EnumT, IntT
from btm_verify.smv.order import bits, order_text, variable_order

ROOT = Path(__file__).resolve().parents[2]
DRONE = ROOT / "models" / "drone_10x10_dense.bt"


def test_bit_names_follow_nusmv():
    assert bits("x", IntT(0, 9)) == ["x.3", "x.2", "x.1", "x.0"]
    assert bits("q", IntT(0, 5)) == ["q.2", "q.1", "q.0"]
    assert bits("s", IntT(0, 99, sparse=(1, 2, 4))) == ["s.1", "s.0"]
    assert bits("m", EnumT("M", ("a", "b", "c", "d", "e"))) == ["m.2", "m.1", "m.0"]
    assert bits("b", BoolT()) == ["b"]
    assert bits("one", IntT(3, 3)) == []


def test_drone_order_interleaves_compared_variables_then_their_choices():
    order = variable_order(api.lower(str(DRONE), gf_as_ctl=True).ts)
    ch = [f"ch_new_goal_goal_{v}_{i}.{b}" for v, i in (("x", 1), ("y", 2)) for b in (3, 2, 1, 0)]
    assert order[:8] == ["x.3", "goal_x.3", "x.2", "goal_x.2", "x.1", "goal_x.1", "x.0", "goal_x.0"]
    assert order[8:12] == ch[:4]  # goal_x's next value is this choice when a new goal is drawn
    assert order[12:20] == ["y.3", "goal_y.3", "y.2", "goal_y.2", "y.1", "goal_y.1", "y.0", "goal_y.0"]
    assert order[20:24] == ch[4:]
    assert order.index("mon_loop.q.2") > order.index("move_s1.2") > 24


def test_no_order_without_comparisons():
    assert order_text(api.lower(str(ROOT / "models" / "examples" / "counter.bt")).ts) is None


def test_nusmv_uses_the_order(nusmv, tmp_path):
    lowered = api.lower(str(DRONE), gf_as_ctl=True)
    smv = tmp_path / "d.smv"
    smv.write_text(lowered.smv)
    (tmp_path / "d.ord").write_text(order_text(lowered.ts))
    assert nusmv.batch_argv(tmp_path / "s.cmd", smv)[1:3] == ["-i", str(tmp_path / "d.ord")]
    script = tmp_path / "s.cmd"
    script.write_text(f"go\nwrite_order -o {tmp_path / 'got.ord'}\nquit\n")
    subprocess.run(nusmv.batch_argv(script, smv), capture_output=True, timeout=120, check=True)
    got = (tmp_path / "got.ord").read_text().split()
    assert got[:16] == variable_order(lowered.ts)[:16]


@pytest.mark.engine
@pytest.mark.parametrize("without,verdict", [((), "holds")])  # without loop: tests/drone (a lasso)
def test_liveness_verdicts_with_the_order(nusmv, tmp_path, without, verdict):
    out = tmp_path / "r.json"
    cmd = [sys.executable, "-m", "btm_verify.cli", "check", str(DRONE), "--spec", "liveness", "-q",
           "--json", str(out), "--engine", "nusmv", "--timeout", "300"]
    for w in without:
        cmd += ["--without-monitor", w]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == (0 if verdict == "holds" else 1), proc.stderr
    res = {r["spec"]: r for r in json.loads(out.read_text())["results"]}["liveness"]
    assert res["verdict"] == verdict
    if verdict == "violated":
        assert res["trace"]["confirmed"] is True and res["trace"]["loop_start"] is not None
