"""Per-spec --timeout with real NuSMV: the slow spec reports "timeout", the others are still checked.

tests/fixtures/timeouts/slow_spec.bt has one spec whose BDD (a 10-bit product
compared with a square) NuSMV cannot build in seconds and three instant ones,
one violated. Exit code: 1 when a spec is violated, else 2 when a spec timed
out. On a non-terminal stderr, check prints one line per spec started and
finished, with elapsed times.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "tests" / "fixtures" / "timeouts" / "slow_spec.bt"
BTMV = ROOT / ".venv" / "bin" / "btm-verify"


def verdicts(stdout: str) -> dict:
    return dict(re.findall(r"^(\w+)\s+│\s+\w+\s+│\s+(\w+)", stdout, re.M))


def test_timeout_is_per_spec_and_the_run_goes_on():
    r = subprocess.run([str(BTMV), "check", str(MODEL), "--engine", "nusmv", "-q", "--timeout", "4"],
                       capture_output=True, text=True, timeout=300)
    assert verdicts(r.stdout) == {"fast_first": "holds", "slow_mult": "timeout", "fast_last": "holds",
                                  "broken": "violated"}, r.stdout + r.stderr
    assert r.returncode == 1  # a violation wins over a timeout
    # progress on a non-terminal: a spec still checking after 2 s is announced, and its end;
    # the quick ones stay silent
    events = re.findall(r"^\[\s*[\d.]+ s\] (checking|finished) (\w+)", r.stderr, re.M)
    assert events == [("checking", "slow_mult"), ("finished", "slow_mult")], r.stderr
    slow = re.search(r"finished slow_mult in ([\d.]+) s", r.stderr)
    assert 4.0 <= float(slow.group(1)) < 30


def test_timeout_without_violation_exits_2(tmp_path):
    out = tmp_path / "r.json"
    r = subprocess.run([str(BTMV), "check", str(MODEL), "--engine", "nusmv", "-q", "--timeout", "2", "--spec", "slow_mult",
                        "--spec", "fast_last", "--json", str(out), "--junit", str(tmp_path / "j.xml")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 2, r.stdout + r.stderr
    assert verdicts(r.stdout) == {"slow_mult": "timeout", "fast_last": "holds"}
    assert '"verdict": "timeout"' in out.read_text()
    assert 'type="timeout"' in (tmp_path / "j.xml").read_text()
