"""`check` (`--method auto`, the default): NuSMV's BDDs race ABC per spec on 2+ cores (engines/portfolio.py).

Each side wins once: on tests/fixtures/portfolio/product.bt NuSMV needs minutes to
build the relation while ABC's k-induction proves both invariants in about a
second, so NuSMV is killed mid-build; on the sparse 10x10 drone NuSMV proves
liveness in seconds while ABC (pdr on the liveness-to-safety product) cannot, so
ABC is killed. After every run no process whose command line names the run's
temporary folder is alive (read from /proc through psutil) and the folder is
empty. With one engine named (`--method bdd`, `--engine nusmv`, BTM_VERIFY_ENGINE),
with one core, without ABC, or for a CTL spec ABC cannot encode there is no race:
the BDD engine answers alone.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import psutil
import pytest

ROOT = Path(__file__).resolve().parents[2]
PRODUCT = ROOT / "tests" / "fixtures" / "portfolio" / "product.bt"
DRONE = ROOT / "models" / "drone_10x10_sparse.bt"
CTL = ROOT / "models" / "examples" / "ctl.bt"

# ABC is a set-up dependency (the bootstrap installs berkeley-abc): a missing one fails.
pytestmark = pytest.mark.engine
# the race itself needs 2 cores; what 1 core does is test_on_one_core_there_is_no_race
two_cores = pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="the race needs 2+ cores")


def engine_processes(folder: Path) -> list[str]:
    """Command lines of live processes that name `folder` (the run's TMPDIR)."""
    out = []
    for p in psutil.process_iter(["cmdline"]):
        cmd = " ".join(p.info["cmdline"] or [])
        if str(folder) in cmd:
            out.append(cmd)
    return out


def run(tmp_path, model, *extra, env=None, prefix=()):
    work = tmp_path / "tmp"
    work.mkdir()
    out = tmp_path / "r.json"
    cmd = [*prefix, sys.executable, "-m", "btm_verify.cli", "check", str(model), "--json", str(out),
           "--timeout", "120", "-q", *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=ROOT,
                          env=dict(env or os.environ, TMPDIR=str(work)))
    assert engine_processes(work) == [], "engine processes left running"
    # the .bt parser (lark) keeps its grammar cache in TMPDIR on purpose: not an engine file
    assert [p.name for p in work.iterdir() if not p.name.startswith(".lark_cache")] == [], \
        "temporary files left behind"
    assert out.is_file(), proc.stderr
    report = json.loads(out.read_text())
    return proc, report, {r["spec"]: r for r in report["results"]}


@two_cores
def test_abc_wins_where_the_bdds_are_slow(tmp_path):
    proc, report, res = run(tmp_path, PRODUCT, "--method", "auto")
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "portfolio"
    for spec in ("bounded", "square_free"):
        assert res[spec]["verdict"] == "holds"
        assert res[spec]["method"] == "kind (abc won)"


@two_cores
def test_nusmv_wins_liveness_abc_cannot_prove(tmp_path):
    proc, _, res = run(tmp_path, DRONE, "--method", "auto", "--spec", "liveness")
    assert proc.returncode == 0, proc.stderr
    assert res["liveness"]["verdict"] == "holds"
    assert res["liveness"]["method"].startswith("bdd (nusmv won)")


@two_cores
def test_a_crashing_abc_leaves_the_race_to_nusmv(tmp_path):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "berkeley-abc"  # answers the probe like ABC, then dies on every check
    fake.write_text('#!/bin/sh\nif [ "$2" = "version; help" ]; then echo "UC Berkeley, ABC 1.01 (crashing double)";'
                    ' echo " pdr int bmc3 dprove ind"; exit 0; fi\nkill -SEGV $$\n')
    fake.chmod(0o755)
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")
    proc, report, res = run(tmp_path, DRONE, "--method", "auto", "--spec", "safety", env=env)
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "portfolio"
    assert res["drone_free"]["method"] == "bdd (nusmv won)"  # safety states the lemma drone_free
    assert res["safety"]["verdict"] == "holds" and res["safety"]["method"] == "= lemma drone_free"


@two_cores
def test_without_method_the_engines_race(tmp_path):
    proc, report, res = run(tmp_path, DRONE, "--spec", "safety")
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "portfolio"
    assert res["drone_free"]["method"].endswith(" won)")


@pytest.mark.parametrize("how", [("--method", "bdd"), ("--engine", "nusmv"), ("BTM_VERIFY_ENGINE=nusmv",)])
def test_one_engine_named_answers_alone(tmp_path, how):
    env = dict(os.environ, BTM_VERIFY_ENGINE="nusmv") if how[0].startswith("BTM") else None
    proc, report, res = run(tmp_path, DRONE, "--spec", "safety", *(how if env is None else ()), env=env)
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "nusmv"
    assert res["drone_free"]["method"] == "bdd"


def test_on_one_core_there_is_no_race(tmp_path):
    proc, report, res = run(tmp_path, DRONE, "--method", "auto", "--spec", "safety",
                            prefix=("taskset", "-c", "0"))
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "nusmv"
    assert res["drone_free"]["method"] == "bdd"


def test_without_abc_nusmv_answers_alone(tmp_path):
    bin_dir = tmp_path / "bin"  # a PATH with the tools the engines need, and no ABC
    bin_dir.mkdir()
    for tool in ("stdbuf", "sh"):
        if shutil.which(tool):
            (bin_dir / tool).symlink_to(shutil.which(tool))
    env = dict(os.environ, PATH=str(bin_dir))
    proc, report, res = run(tmp_path, DRONE, "--method", "auto", "--spec", "safety", env=env)
    assert proc.returncode == 0, proc.stderr
    assert report["engine"]["name"] == "nusmv"
    assert res["drone_free"]["method"] == "bdd"


@two_cores
def test_ctl_abc_cannot_encode_goes_to_nusmv_alone(tmp_path):
    proc, _, res = run(tmp_path, CTL, "--method", "auto", "--spec", "can_return", "--spec", "always_safe")
    assert proc.returncode == 0, proc.stderr
    assert res["can_return"]["verdict"] == "holds" and res["can_return"]["method"] == "bdd"
    assert "won" in res["always_safe"]["method"]
