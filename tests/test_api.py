"""The public Python API (btm_verify.load/lower/check/simulate): the example in
docs/python-api.md runs as written and prints what the page says; plain parameters."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import btm_verify
from btm_verify.errors import BtmError

ROOT = Path(__file__).resolve().parents[1]
COUNTER = ROOT / "models" / "examples" / "counter.bt"


def _doc_blocks():
    text = (ROOT / "docs" / "python-api.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    printed = re.search(r"It prints:\n\n```\n(.*?)```", text, re.S).group(1)
    return code, printed


@pytest.mark.engine
def test_docs_example_runs_and_prints_what_the_page_says(nusmv):
    code, printed = _doc_blocks()
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout == printed


@pytest.mark.engine
def test_check_takes_plain_parameters(nusmv):
    result = btm_verify.check(str(COUNTER), specs=["never_max"], without_monitors=(), method="bmc", bound=10)
    (rep,) = result.reports
    assert rep.result.verdict == "violated" and rep.trace.confirmed
    assert result.exit_code == 1 and result.fault is None


def test_errors_are_btm_errors():
    model = btm_verify.load(COUNTER)
    with pytest.raises(BtmError, match="no spec named"):
        btm_verify.api.select_specs(model, ["nope"])
    with pytest.raises(BtmError, match="no monitor named"):
        btm_verify.load(COUNTER, without_monitors=["nope"])
    with pytest.raises(BtmError):
        btm_verify.simulate(model, ticks=-1)


def test_simulate_is_deterministic_per_seed():
    model = btm_verify.load(ROOT / "models" / "examples" / "monitors.bt")
    a, b = btm_verify.simulate(model, ticks=15, seed=3), btm_verify.simulate(model, ticks=15, seed=3)
    assert a.states == b.states and len(a.states) == 16
