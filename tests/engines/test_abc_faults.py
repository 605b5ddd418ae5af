"""ABC faults: missing, crashing, hanging, printing garbage. Each is exit 2 with one line.

The broken engines are shell scripts that answer the probe like ABC (banner and
command list) and then misbehave on the real check; they are the only fake
engines in the test suite, and only test fault handling.
"""
from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "models" / "drone_10x10.bt"

PROBE = """#!/bin/sh
if [ "$1" = "-int" ]; then echo "usage: abc [-c cmd] [-q cmd] [-C cmd] [-Q cmd] [-f script]"; exit 1; fi
if [ "$2" = "version; help" ]; then echo "UC Berkeley, ABC 1.01 (broken test double)"; echo " pdr int bmc3 dprove"; exit 0; fi
"""

BROKEN = {
    "crash": 'kill -SEGV $$\n',
    "hang": 'sleep 300\n',
    "garbage": 'echo "frobnicated 42 widgets"\n',
    "bad-cex": 'echo "Status = 0  Frames = 0   CEX: Po =   0  Frame =   2  FF = 3  PI = 2"\n'
               'f=$(echo "$2" | sed "s/.*write_cex //"); echo "2x1# DONE" > "$f"\n',
}


def fake_abc(tmp_path, mode: str) -> Path:
    p = tmp_path / f"abc-{mode}"
    p.write_text(PROBE + BROKEN[mode])
    p.chmod(0o755)
    return p


def run_check(engine: str, timeout: float = 20):
    cmd = [sys.executable, "-m", "btm_verify.cli", "check", str(MODEL), "--spec", "safety",
           "--engine", engine, "--timeout", str(timeout), "-q"]
    t0 = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=ROOT)
    return proc, time.monotonic() - t0


def one_line_error(proc) -> str:
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    errors = [ln for ln in lines if "error:" in ln]
    assert len(errors) == 1, proc.stderr
    return errors[0]


@pytest.mark.parametrize("mode,words", [("crash", "signal SIGSEGV"), ("garbage", "no verdict"),
                                        ("bad-cex", "counterexample")])
def test_broken_abc_is_an_engine_error(tmp_path, mode, words):
    proc, _ = run_check(str(fake_abc(tmp_path, mode)))
    assert words in one_line_error(proc)


def test_hanging_abc_is_killed_at_the_timeout(tmp_path):
    """A per-spec timeout is that spec's verdict (the run goes on): the lemma drone_free and
    safety (its same condition) both report "timeout", exit 2."""
    proc, seconds = run_check(str(fake_abc(tmp_path, "hang")), timeout=3)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stdout + proc.stderr
    rows = re.findall(r"^(\w+)\s+│\s+\w+\s+│\s+(\w+)", proc.stdout, re.M)
    assert rows == [("drone_free", "timeout"), ("safety", "timeout")], proc.stdout
    assert seconds < 30


def test_missing_abc(tmp_path):
    proc, _ = run_check(str(tmp_path / "no-such-abc"))
    assert "does not exist" in one_line_error(proc)
