"""scripts/_bootstrap.sh's engine step: NuSMV is built exactly when no BDD engine is found.

ABC alone (Debian's berkeley-abc, which the bootstrap itself installs) checks only
invariants and G F p, so it must not count as "an engine is there". The installer is
replaced by a script that records its call; the probe is the real one.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]


def run_engine_step(tmp_path: Path, cache: Path, path: str | None = None) -> str:
    venv = tmp_path / "venv" / "bin"
    venv.mkdir(parents=True)
    (venv / "python").write_text(f'#!/bin/sh\nexec {sys.executable} "$@"\n')
    (venv / "btm-verify").write_text('#!/bin/sh\necho "install called: $*"\n')
    for f in venv.iterdir():
        f.chmod(0o755)
    script = f'. {ROOT}/scripts/_bootstrap.sh; BTMV_VENV={tmp_path}/venv; btmv_engine'
    env = dict(os.environ, XDG_CACHE_HOME=str(cache), BTM_VERIFY_ENGINE="", PATH=path or os.environ["PATH"])
    env.pop("NUXMV", None)
    done = subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_abc_alone_still_builds_nusmv(tmp_path):
    empty_cache = tmp_path / "cache"
    empty_cache.mkdir()
    assert shutil.which("berkeley-abc"), "the bootstrap installs Debian's berkeley-abc"
    no_bdd = os.pathsep.join(d for d in os.environ["PATH"].split(os.pathsep)  # only ABC is found
                             if not any((Path(d) / b).exists() for b in ("NuSMV", "nuXmv")))
    assert run_engine_step(tmp_path, empty_cache, no_bdd).strip() == "install called: engine install"


def test_cached_nusmv_is_not_rebuilt(tmp_path):
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    assert (cache / "btm-verify" / "nusmv-2.5.4" / "bin" / "NuSMV").exists()
    assert run_engine_step(tmp_path, cache) == ""
