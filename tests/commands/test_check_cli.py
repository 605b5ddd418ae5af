"""`btm-verify check` end to end: exit codes, errors, options, JSON, interactive mode."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
COUNTER = ROOT / "models" / "examples" / "counter.bt"


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "btm_verify.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=300)


pytestmark = pytest.mark.engine


def test_exit_codes(nusmv):
    assert cli("check", COUNTER, "--spec", "bounded").returncode == 0
    run = cli("check", COUNTER, "--spec", "bounded", "--spec", "never_max")
    assert run.returncode == 1
    assert "never_max" in run.stdout and "confirmed" in run.stdout


def test_unknown_spec_is_a_usage_error(nusmv):
    run = cli("check", COUNTER, "--spec", "nope")
    assert run.returncode == 2
    assert "no spec named 'nope'" in run.stderr and "never_max" in run.stderr
    assert "Traceback" not in run.stderr


def test_syntax_error_one_line(tmp_path):
    bad = tmp_path / "bad.bt"
    bad.write_text("model m\nblackboard { n: 0..3 = 0 }\naction a { n := }\ntree a\n")
    run = cli("check", bad)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{bad}:3:"), run.stderr


def test_missing_engine_message(tmp_path):
    run = cli("check", COUNTER, "--engine", tmp_path / "no-such-nusmv")
    assert run.returncode == 2
    assert "btm-verify engine install" in run.stderr and "Traceback" not in run.stderr


def test_emit_smv_never_overwrites_the_model(tmp_path, nusmv):
    model = tmp_path / "counter.bt"
    model.write_text(COUNTER.read_text())
    run = cli("check", model, "--emit-smv", model)
    assert run.returncode == 2 and "refusing to overwrite" in run.stderr
    assert model.read_text() == COUNTER.read_text()
    smv = tmp_path / "counter.smv"
    assert cli("check", model, "--spec", "bounded", "--emit-smv", smv).returncode == 0
    assert "INVARSPEC" in smv.read_text() and "MODULE main" in smv.read_text()


def test_interactive_gives_the_batch_results(tmp_path, nusmv):
    reports = []
    for extra in ([], ["--interactive"]):
        out = tmp_path / f"r{len(reports)}.json"
        assert cli("check", COUNTER, "--json", out, *extra).returncode == 1
        reports.append(json.loads(out.read_text()))
    strip = lambda rep: [(r["spec"], r["verdict"], r["trace"] and r["trace"]["ticks"]) for r in rep["results"]]
    assert strip(reports[0]) == strip(reports[1])


def test_bmc_finds_the_counterexample_and_bounds_the_rest(tmp_path, nusmv):
    out = tmp_path / "bmc.json"
    run = cli("check", COUNTER, "--method", "bmc", "--bound", "8", "--spec", "never_max", "--spec", "bounded", "--spec", "reaches_max",
              "--json", out)
    results = {r["spec"]: r for r in json.loads(out.read_text())["results"]}
    assert results["never_max"]["verdict"] == "violated"
    assert len(results["never_max"]["trace"]["ticks"]) == 5  # n reaches MAX = 5 after five ticks
    assert results["bounded"]["verdict"] == "holds"  # een-sorensson's induction proves it
    assert results["reaches_max"]["verdict"] == "unknown" and results["reaches_max"]["bound"] == 8
    assert run.returncode == 1 and "no cex ≤ 8" in run.stdout


def test_replay_rejects_garbage(tmp_path):
    junk = tmp_path / "junk.json"
    junk.write_text("{not json")
    run = cli("replay", junk)
    assert run.returncode == 2 and f"{junk}:1:2" in run.stderr


def test_json_to_a_full_disk_is_one_line(nusmv):
    run = cli("check", COUNTER, "--spec", "never_max", "--json", "/dev/full", "-q")
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "cannot write /dev/full" in run.stderr


def test_json_report_says_who_wrote_it_and_of_which_model(tmp_path, nusmv):
    out = tmp_path / "r.json"
    assert cli("check", COUNTER, "--spec", "never_max", "--json", out, "-q").returncode == 1
    doc = json.loads(out.read_text())
    assert doc["generator"] == "btm-verify" and len(doc["model_sha256"]) == 64
    # ours, so a second run may replace it; a file of the user's may not be
    assert cli("check", COUNTER, "--spec", "bounded", "--json", out, "-q").returncode == 0
    notes = tmp_path / "notes.json"
    notes.write_text('{"mine": 1}')
    run = cli("check", COUNTER, "--spec", "bounded", "--json", notes, "-q")
    assert run.returncode == 2 and "--force" in run.stderr and notes.read_text() == '{"mine": 1}'


def test_a_model_without_specs_is_a_located_error(tmp_path):
    bare = tmp_path / "bare.bt"
    bare.write_text("model m\nblackboard { n: 0..3 = 0 }\naction a { n := 1; return success }\ntree a\n")
    run = cli("check", bare)
    assert run.returncode == 2
    assert run.stderr.startswith(f"{bare}:1:1: error: the model m has no spec")


def test_option_values_are_checked_before_any_work(tmp_path):
    for argv, what in [(["check", COUNTER, "--method", "bmc", "--bound", "-1"], "--bound"),
                       (["simulate", COUNTER, "--ticks", "-3"], "--ticks"),
                       (["simulate", COUNTER, "--animate", "nan"], "--animate"),
                       (["build", COUNTER, "-o", tmp_path / "p", "--package", "class"], "--package")]:
        run = cli(*argv)
        assert run.returncode == 2 and what in run.stderr and run.stderr.count("\n") == 1, (argv, run.stderr)
    assert not (tmp_path / "p").exists()


def test_a_case_of_thousands_of_arms_is_checked_not_a_traceback(tmp_path):
    """Table-shaped definitions (BehaVerify's drone policy is a case of ~600 arms)
    nest one level per arm; the recursive visitors must not hit Python's default limit."""
    n = 3000
    arms = " ".join(f"x == {i}: {i % 3}," for i in range(n))
    model = tmp_path / "deep.bt"
    model.write_text(f"model deep\nblackboard {{ x: 0..{n} = 0  y: 0..3 = 0 }}\n"
                     f"define d = case {{ {arms} else: 3 }}\n"
                     f"action a {{ y := d; x := any 0..{n}; return success }}\n"
                     "tree sequence { a }\n"
                     "spec s = invariant y <= 2\n")
    proc = subprocess.run([sys.executable, "-m", "btm_verify.cli", "check", str(model)],
                          capture_output=True, text=True, timeout=300)
    assert "Traceback" not in proc.stderr
    assert proc.returncode == 1, proc.stderr  # x == 3000 takes the else arm: y = 3
    assert "violated" in proc.stdout
