"""The BDD variable order file (smv/order.py): NuSMV's bit names, comparator groups
interleaved first and choices last, honoured by the real NuSMV (`-i`), and the same
verdicts: random models with an order against the interpreter here, the drone's
verdicts and confirmed lassos in tests/drone/test_drone_check.py (which now run with it)."""
from __future__ import annotations

import functools
import subprocess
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


def test_drone_order_interleaves_compared_variables_and_their_stage_vars():
    """The goal choices are the stage VARs goal_x_s1 / goal_y_s1 (smv/fold.py), each bit right
    after the same bit of goal_x / goal_y; no choice left (they were last)."""
    order = variable_order(api.lower(str(DRONE), gf_as_ctl=True).ts)
    assert order[:12] == [f"{v}.{b}" for b in (3, 2, 1, 0) for v in ("x", "goal_x", "goal_x_s1")]
    assert order[12:24] == [f"{v}.{b}" for b in (3, 2, 1, 0) for v in ("y", "goal_y", "goal_y_s1")]
    assert order.index("mon_loop.q.2") > order.index("move_s1.2") > 23
    assert not [b for b in order if b.startswith("ch_")]


def test_drone_goal_choices_become_their_stage_vars():
    """`ch : 0..9; goal_x_s1 := (act ? ch : goal_x); INVAR act | ch = 0` is written as
    `goal_x_s1 : 0..9; INVAR act | goal_x_s1 = goal_x` (the policy reads the stage: dense
    15x15 AG AF liveness 35 -> 6 s CPU); without an order file nothing is folded this way."""
    smv = api.lower(str(DRONE), gf_as_ctl=True).smv
    assert "  goal_x_s1 : 0..9;" in smv and "  goal_y_s1 : 0..9;" in smv
    assert "INVAR (act_new_goal | (goal_x_s1 = goal_x));" in smv
    assert "ch_new_goal" not in smv and "goal_x_s1 :=" not in smv
    from btm_verify.smv.fold import fold_choices
    ts = api.lower(str(DRONE), gf_as_ctl=True).ts
    assert sorted(s.stage for s in fold_choices(ts).stages) == ["goal_x_s1", "goal_y_s1"]
    ts.var_blocks = [("fixed order", [v.name for v in ts.state_vars])]  # an explicit order: no stage fold
    assert fold_choices(ts).stages == []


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


@functools.lru_cache(maxsize=1)
def _ordered_seeds(limit: int = 400) -> tuple[int, ...]:
    """Seeds of tests/randmodels.py whose models get an order file (state variables
    compared for equality; about 2 % of them)."""
    from btm_verify.ir.lower import lower
    from randmodels import random_case

    cases = ((s, random_case(s)) for s in range(limit))
    return tuple(s for s, c in cases if order_text(lower(c.model, c.monitors("dfa"))) is not None)


@pytest.mark.engine
@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_random_models_with_an_order_agree_with_the_interpreter(encoding, nusmv, tmp_path):
    """NuSMV started with the order (`m.ord` next to `m.smv`) = the interpreter's search,
    for invariants and G F p (as AG AF p), every counterexample confirmed."""
    from btm_verify.ir.lower import lower
    from differential_support import assert_nusmv_agrees_with_interpreter
    from randmodels import random_case

    seeds = _ordered_seeds()
    assert len(seeds) >= 5, seeds
    for seed in seeds:
        case = random_case(seed)
        model, monitors = case.model, case.monitors(encoding)
        work = tmp_path / f"s{seed}"
        work.mkdir()
        (work / "m.ord").write_text(order_text(lower(model, monitors)))
        assert nusmv.order_argv(work / "m.smv") == ["-i", str(work / "m.ord")]
        assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, work, f"seed {seed} ({encoding}, ordered)")


def test_nusmv_skips_reachability_for_ctl_ltl_runs_with_an_order(nusmv, tmp_path):
    """A batch of CTL/LTL BDD checks on a model with an order file starts with `unset
    forward_search` (-df: drone AG AF liveness 2-3x less CPU); invariants, BMC and models
    without an order keep NuSMV's reachable states."""
    from btm_verify.engines import Property
    from btm_verify.engines.batch import plan_methods, write_script

    smv = tmp_path / "d.smv"
    smv.write_text(api.lower(str(DRONE), gf_as_ctl=True).smv)
    script = tmp_path / "s.cmd"
    live, inv = Property("liveness", "ctl"), Property("safety", "invariant")

    def lines(props, method="bdd"):
        return write_script(nusmv, plan_methods(nusmv, props, method, None), script, smv)

    assert "unset forward_search" not in lines([live])  # no order file yet
    (tmp_path / "d.ord").write_text(order_text(api.lower(str(DRONE), gf_as_ctl=True).ts))
    got = lines([live])
    assert got.index("unset forward_search") < got.index("go")
    assert "unset forward_search" not in lines([live, inv])
    assert "unset forward_search" not in lines([Property("liveness", "ltl")], "bmc")


def test_a_lasso_reads_the_folded_goal_choice_from_its_stage(tmp_path):
    """Dense 10x10 without the loop monitor: NuSMV's lasso has no ch_new_goal_* (stage folds);
    tick 0's new_goal choices are the stage values, i.e. the goal of tick 1, and confirmed."""
    import json
    import sys

    out = tmp_path / "r.json"
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(DRONE), "--spec", "liveness",
                           "--engine", "nusmv", "--without-monitor", "loop", "--json", str(out), "-q"],
                          capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == 1, proc.stderr
    (res,) = [r for r in json.loads(out.read_text())["results"] if r["spec"] == "liveness"]
    trace = res["trace"]
    assert trace["confirmed"] is True and trace["loop_start"] is not None
    tick0, tick1 = trace["ticks"][0], trace["ticks"][1]
    assert tick0["choices"] == {"new_goal.goal_x#1": tick1["state"]["goal_x"],
                                "new_goal.goal_y#2": tick1["state"]["goal_y"]}


def test_stage_bits_follow_their_variable_least_significant_bits_aligned():
    from btm_verify.smv.order import _with_stages

    group = ["x.3", "g.3", "x.2", "g.2", "x.1", "g.1", "x.0", "g.0"]
    assert _with_stages(group, {"g": [["s.3", "s.2", "s.1", "s.0"]]}) == [
        "x.3", "g.3", "s.3", "x.2", "g.2", "s.2", "x.1", "g.1", "s.1", "x.0", "g.0", "s.0"]
    assert _with_stages(group, {"g": [["s.1", "s.0"]]})[-5:] == ["g.1", "s.1", "x.0", "g.0", "s.0"]
    assert _with_stages(["g.0"], {"g": [["s.1", "s.0"]]}) == ["s.1", "g.0", "s.0"]


FIRST_READ = """
model first_read
blackboard {
  c: bool = false
  b: bool = false
  a: bool = false
}
action second { b := any {true, false}; return if b then success else failure }
action first { c := a; return success }
action third { a := not c; return success }
tree sequence { first; second; third }
spec some = invariant not (a and b and c)
"""


def test_without_an_order_file_vars_are_declared_in_first_read_order(tmp_path):
    """No comparisons, so no order file (smv/order.py) and NuSMV's BDD order is the declaration
    order: state VARs in the order the tick first reads them (`first` reads a, `second`'s choice
    counts for b, its variable, and comes right after it; c, overwritten before any read, follows
    in declaration order), not the blackboard's order c, b, a."""
    m = tmp_path / "first_read.bt"
    m.write_text(FIRST_READ)
    low = api.lower(api.load(m))
    assert variable_order(low.ts) is None and not low.ts.var_blocks
    decl = [ln.split(":")[0].strip() for ln in low.smv.split("DEFINE")[0].splitlines()
            if ln.startswith("  ") and " : " in ln]
    choice = [n for n in decl if n.startswith("ch_")]
    assert len(choice) == 1, decl
    assert decl == ["a", "b", choice[0], "c"], decl
