"""`btm-verify import MODEL.tree` / `check MODEL.tree`: BehaVerify models, verdicts vs BehaVerify's own .smv.

For each BehaVerify model available on this machine, BehaVerify 1.0.0 (installed
on first use into its own venv, as scripts/bench_behaverify.py does) writes its
.smv with its own command line (`behaverify nuxmv TREE DIR --generate`), NuSMV
2.5.4 checks it, and `btm-verify check` of the import must give the same verdict
for every spec. BehaVerify's own examples (issue 13) are not copied into the
repository: scripts/compare_behaverify.py compares them where they have been
fetched (docs/migrating-from-behaverify.md). The models checked here are the
fixtures in tests/fixtures/behaverify, written for these tests to exercise the
constructs those examples use (robot.tree, gate.tree, rover.tree), and the
paper drone models of ../shared/data/fmas_models that BehaVerify 1.0.0 accepts
(opt-in with BTMV_BEHAVERIFY_FMAS=1: minutes per model).
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from btm_verify.errors import BtmError

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures" / "behaverify"
sys.path.insert(0, str(ROOT / "scripts"))
import bench_behaverify as bench  # noqa: E402  (its venv installer and max/min rewrite, read-only use)
import compare_behaverify as compare  # noqa: E402  (spec naming and check commands)

@pytest.fixture(scope="module")
def behaverify():
    """BehaVerify's console script, installed into its own venv on first use."""
    return bench.ensure_behaverify()


def nusmv() -> str:
    from btm_verify.engines import find_engine

    return str(find_engine("nusmv").path)


def behaverify_verdicts(exe, tree: Path, work: Path, invariants_only: bool = False, only=None) -> list:
    """[(kind, 'holds'|'violated')] per spec of `tree`, in file order, from BehaVerify's .smv on NuSMV
    (only the INVARSPECs with `invariants_only`; only the k-th specs for k in `only`). Each spec is
    named spec_k and checked by name, one command per spec in file order (NuSMV answers a plain
    check_ctlspec in an order of its own)."""
    r = subprocess.run([str(exe), "nuxmv", str(tree), str(work), "--generate", "--overwrite"],
                       capture_output=True, text=True)
    raw = work / "nuxmv" / (tree.stem + ".smv")
    assert r.returncode == 0 and raw.exists(), r.stderr[-2000:]
    text, _ = bench.nusmv_compat(raw.read_text())
    text, kinds = compare.name_specs(text)
    smv = work / "bv.smv"
    smv.write_text(text)
    wanted = [k for k, kind in enumerate(kinds, 1)
              if (kind == "invariant" or not invariants_only) and (only is None or k in only)]
    script = work / "cmds"
    script.write_text("set on_failure_script_quits 1\ngo\n" + "".join(
        f"{compare.COMMAND[kinds[k - 1]]} -P spec_{k}\n" for k in wanted) + "quit\n")
    out = subprocess.run([nusmv(), "-source", str(script), str(smv)], capture_output=True, text=True,
                         timeout=600).stdout
    found = re.findall(r"^-- (specification|invariant) .* is (true|false)$", out, re.M)
    assert len(found) == len(wanted), out[-2000:]
    return [(kinds[k - 1], "holds" if val == "true" else "violated") for k, (_w, val) in zip(wanted, found)]


def our_verdicts(tree: Path, work: Path, specs=()) -> list:
    """[(kind, verdict)] per spec (all, or `specs`), in order, from `btm-verify check TREE --json` (the CLI)."""
    out = work / "ours.json"
    which = [a for s in specs for a in ("--spec", s)] or ["--all"]
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "check", str(tree), *which, "-q",
                        "--json", str(out)], capture_output=True, text=True, timeout=900)
    assert r.returncode in (0, 1), r.stderr[-2000:]
    results = json.loads(out.read_text())["results"]
    by_name = {x["spec"]: (x["kind"], x["verdict"]) for x in results}
    return [by_name[k] for k in sorted(by_name, key=lambda n: int(n.split("_")[1]))]


def fmas_models() -> list:
    shared = ROOT.parent / "shared" / "data" / "fmas_models"
    return sorted(p for p in shared.glob("*.tree") if "template" not in p.name) if shared.exists() else []


@pytest.mark.parametrize("tree", sorted(FIXTURES.glob("*.tree")), ids=lambda p: p.stem)
def test_fixture_verdicts_equal_behaverify(behaverify, tree, tmp_path):
    ours = our_verdicts(tree, tmp_path)
    theirs = behaverify_verdicts(behaverify, tree, tmp_path)
    assert ours == theirs
    assert {v for _k, v in ours} == {"holds", "violated"}  # both verdicts occur: the comparison can fail


# The VMCAI 2024 BlueROV (74 nodes, 19 specs) as a BehaVerify 1.0.0 .tree of our own, rebuilt from the
# facts of BehaVerify's blueROV_mod.smv (docs/migrating-from-behaverify.md, "BlueROV"). In a directory of
# its own so that test_fixture_verdicts_equal_behaverify (every spec) does not take it: BehaVerify's .smv
# gives spec 19 no verdict in 600 s, and specs 17-18 (AG EF, AG EX) take it about 8 s CPU each.
BLUEROV = FIXTURES / "bluerov" / "blueROV.tree"
BLUEROV_SPECS = range(1, 17)  # 12 invariants that hold, one that is violated, AG AX, the LTL G


@pytest.mark.timeout(240)
def test_bluerov_verdicts_equal_behaverify(behaverify, tmp_path):
    ours = our_verdicts(BLUEROV, tmp_path, [f"spec_{k}" for k in BLUEROV_SPECS])
    theirs = behaverify_verdicts(behaverify, BLUEROV, tmp_path, only=set(BLUEROV_SPECS))
    assert ours == theirs
    assert [k for k, _v in ours].count("invariant") == 14 and {"ctl", "ltl"} <= {k for k, _v in ours}
    assert {v for _k, v in ours} == {"holds", "violated"}  # both verdicts occur: the comparison can fail


def test_import_writes_readable_bt(behaverify, tmp_path):
    out = tmp_path / "robot.bt"
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "import", str(FIXTURES / "robot.tree"),
                        "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert "forward = move(1)" in text and "repeat twice 2 {" in text
    assert "parallel both success_on_one {" in text and "enum Mode { idle, busy, done }" in text
    assert "after(pos, forward) == min(hi, (pos + (1 * step)))" in text  # `pos at 1`, `pos at 0`
    from btm_verify.dsl import load

    assert len(load(str(out)).specs) == 12
    # the output policy: never over the .tree (refused before BehaVerify runs)
    src = tmp_path / "copy.tree"
    src.write_text((FIXTURES / "robot.tree").read_text())
    bad = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "import", str(src), "-o", str(src)],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and src.read_text().startswith("#{")


def test_no_counterpart_is_a_located_error(behaverify, tmp_path):
    from btm_verify.behaverify import import_text

    base = (FIXTURES / "robot.tree").read_text()
    tree = tmp_path / "past.tree"
    tree.write_text(base.replace("LTLSPEC { (globally, (finally, (eq, light, 'on'))) }",
                                 "LTLSPEC { (globally, (once, (eq, light, 'on'))) }"))
    with pytest.raises(BtmError) as e:
        import_text(tree)
    line = e.value.one_line()
    assert line.startswith(f"{tree}:") and "`once` (past-time LTL) has no counterpart in .bt" in line
    assert int(line.split(":")[1]) == base.splitlines().index(
        "    LTLSPEC { (globally, (finally, (eq, light, 'on'))) }") + 1
    bad = tmp_path / "bad.tree"
    bad.write_text(base.replace("'idle', 'busy', 'done', 'on', 'off'", "'idle', 'busy'"))
    with pytest.raises(BtmError) as e:
        import_text(bad)
    assert "BehaVerify rejects the model" in e.value.one_line()


def test_missing_behaverify_is_one_line(tmp_path):
    env = dict(os.environ, BTM_VERIFY_BEHAVERIFY_PYTHON=str(tmp_path / "no-python"))
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "import", str(FIXTURES / "robot.tree")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "behaverify" in r.stderr


def small_drone(dest: Path) -> Path:
    """The paper's drone template (fmas_models/behaverify_template_design_time.tree) on a 4x4 grid with
    two one-cell obstacles and a straight-to-the-goal policy (obstacles ignored, so safety fails)."""
    template = ROOT.parent / "shared" / "data" / "fmas_models" / "behaverify_template_design_time.tree"
    text = template.read_text()
    fill = {
        "REPLACE_CONSTANTS": "min_val := 0, max_val := 3, number_of_obstacles := 2, max_obstacle_size := 0",
        "REPLACE_FAKE_NETWORK": ("case{(lt, drone_x, destination_x)} result{'right'} "
                                 "case{(gt, drone_x, destination_x)} result{'left'} "
                                 "case{(lt, drone_y, destination_y)} result{'up'} "
                                 "case{(gt, drone_y, destination_y)} result{'down'} result{'no_action'}"),
        "REPLACE_OBSTACLES": " ".join(f"condition {{(eq, index_var, {i})}} assign{{result{{{v}}}}}"
                                      for i, v in enumerate((1, 2, 3, 0))),
        "REPLACE_OBSTACLE_SIZES": " ".join(f"condition {{(eq, index_var, {i})}} assign{{result{{0}}}}"
                                           for i in range(2)),
    }
    for key, value in fill.items():
        assert text.count(key) == 1
        text = text.replace(key, value)
    dest.write_text(text)
    return dest


@pytest.mark.skipif(not (ROOT.parent / "shared" / "data" / "fmas_models").exists(),
                    reason="the FMAS drone models are not on this machine")  # they are here and in CI
def test_paper_drone_template_verdicts_equal_behaverify(behaverify, tmp_path):
    tree = small_drone(tmp_path / "drone_4x4.tree")
    ours = our_verdicts(tree, tmp_path)
    assert ours == behaverify_verdicts(behaverify, tree, tmp_path)
    assert [k for k, _v in ours] == ["invariant", "ltl"]


# Opt-in: the paper's 10x10 drones take 4-5 minutes each on this
# 2-core machine (BehaVerify writes their .smv in ~20 s, NuSMV builds two models of
# 10^4-10^5 states), over the 90 s budget of these tests and the 15-minute suite.
# BTMV_BEHAVERIFY_FMAS=1 runs them (measured results: docs/migrating-from-behaverify.md).
@pytest.mark.slow
@pytest.mark.timeout(1800)
@pytest.mark.skipif(not os.environ.get("BTMV_BEHAVERIFY_FMAS"), reason="set BTMV_BEHAVERIFY_FMAS=1 (minutes per model)")
@pytest.mark.parametrize("tree", fmas_models(), ids=lambda p: p.stem)
def test_fmas_verdicts_equal_behaverify(behaverify, tree, tmp_path):
    from btm_verify.behaverify.parse import parse_tree

    try:
        parse_tree(tree)
    except BtmError as exc:  # BehaVerify 1.0.0 itself rejects the runtime-monitor variant
        assert "BehaVerify rejects the model" in exc.message
        return
    # the safety spec (their INVARSPEC, spec_1); the liveness LTLSPEC takes NuSMV minutes on a
    # loaded 2-core machine, so it is compared by hand (docs/migrating-from-behaverify.md)
    theirs = behaverify_verdicts(behaverify, tree, tmp_path, invariants_only=True)
    assert our_verdicts(tree, tmp_path, ["spec_1"]) == theirs


def test_choice_that_only_picks_a_next_value_is_not_state(behaverify, tmp_path):
    """gate.tree's gust: an environment choice nothing reads in its tick is a set in next(), not a VAR
    (smv/fold.py), so `AG EX gust = 3` holds, as in BehaVerify's .smv; its counterexamples still replay."""
    smv = tmp_path / "gate.smv"
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "check", str(FIXTURES / "gate.tree"),
                        "--spec", "spec_11", "--emit-smv", str(smv)], capture_output=True, text=True)
    assert r.returncode == 1 and "confirmed" in r.stdout, r.stdout + r.stderr  # AG AX gust < 3: violated
    text = smv.read_text()
    assert "next(gust) := 0..3;" in text and "ch_environment_gust" not in text.split("ASSIGN")[0]
    assert "ch_environment_lane" in text  # a choice a spec reads (after(lane)) stays state


def test_delayed_environment_write_read_later_is_a_located_error(behaverify, tmp_path):
    base = (FIXTURES / "rover.tree").read_text()
    tree = tmp_path / "late_read.tree"
    text = (base.replace("environment_checks {}", "environment_checks {\n    environment_check { "
                         "moved arguments {} read_variables {} condition {(gt, x, 0)} }\n}")
            .replace("children { short {} ahead {} }", "children { short {} ahead {} moved {} }"))
    tree.write_text(text)
    from btm_verify.behaverify import import_text

    with pytest.raises(BtmError) as e:
        import_text(tree)
    line = e.value.one_line()
    assert "a delayed write_environment of 'x'" in line and "'moved'" in line
    assert int(line.split(":")[1]) == next(i for i, ln in enumerate(text.splitlines(), 1)
                                           if "add, x, 1" in ln)


@pytest.mark.parametrize("old, new, what", [
    ("constants { cap := 2 }", "constants { 'cap' := 2 }", "a quoted name before `:=`"),
    ("(eq, side at 2, 'north')", "(equal, side at 2, 'north')", "an operator of the older spelling"),
    ("(eq, side at 2, 'north')", "(eq, side -1, 'north')", "a stage written `VAR -k`"),
    ("configuration {}\n", "", "a file that does not start with `configuration {}`"),
])
def test_older_behaverify_syntax_is_named_where_it_is(behaverify, tmp_path, old, new, what):
    base = (FIXTURES / "gate.tree").read_text()
    assert base.count(old) == 1
    text = base.replace(old, new)
    tree = tmp_path / "old.tree"
    tree.write_text(text)
    from btm_verify.behaverify import import_text

    with pytest.raises(BtmError) as e:
        import_text(tree)
    line = e.value.one_line()
    assert f"older BehaVerify syntax, {what}" in line and "BehaVerify 1.0.0 rejects the model" in line
    at = text.index(new) if new else text.index("enumerations")
    assert line.startswith(f"{tree}:{text.count(chr(10), 0, at) + 1}:")


def test_compare_script_agrees_on_a_fixture(behaverify, tmp_path):
    out = tmp_path / "cmp.csv"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "compare_behaverify.py"),
                        str(FIXTURES / "rover.tree"), "--csv", str(out), "--timeout", "120"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    import csv

    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 10 and {x["agree"] for x in rows} == {"yes"}
    assert {x["ours"] for x in rows} == {"holds", "violated"}


def test_older_behave_dump_is_explained(behaverify, tmp_path):
    """An older BehaVerify's .behave file (its intermediate dump of nodes with SMV modules, e.g. the 2022
    BlueROV's) is no model: the import says so at its first character and says what to write instead."""
    dump = tmp_path / "rov.behave"
    dump.write_text("\n{   'nodes': {   'Root': {   'category': 'composite',\n"
                    "                    'children': ['probe'], 'type': 'sequence_without_memory'}}}\n")
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "btm-verify"), "import", str(dump)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert r.stderr.startswith(f"{dump}:2:1: error: older BehaVerify syntax, a `.behave` dump")
    assert "write the model as a 1.0.0 .tree" in r.stderr and "composite { NAME sequence" in r.stderr
