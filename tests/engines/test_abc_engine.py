"""Finding ABC: `engine status`, --engine by name and by path, --method ic3 without nuXmv."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from btm_verify.engines.abc import ABC, choose_engine, find_abc
from btm_verify.engines.discovery import find_engine
from btm_verify.errors import BtmError

ROOT = Path(__file__).resolve().parents[2]


def test_engine_status_lists_abc_with_its_methods():
    out = subprocess.run([sys.executable, "-m", "btm_verify.cli", "engine", "status"], capture_output=True,
                         text=True, timeout=60, cwd=ROOT).stdout
    (line,) = [ln for ln in out.splitlines() if ln.strip().startswith("abc") or " abc " in ln[:10]]
    assert "found" in line and "pdr" in line and "bmc3" in line
    (default,) = [ln for ln in out.splitlines() if ln.startswith("check without --engine/--method:")]
    if len(os.sched_getaffinity(0)) >= 2:  # what check runs: the race of NuSMV and ABC
        assert "portfolio nusmv 2.5.4 + abc" in default and "racing on" in default
    named = subprocess.run([sys.executable, "-m", "btm_verify.cli", "engine", "status"], capture_output=True,
                           text=True, timeout=60, cwd=ROOT, env=dict(os.environ, BTM_VERIFY_ENGINE="nusmv")).stdout
    assert "check without --engine/--method: nusmv 2.5.4" in named


def test_abc_by_name_and_by_path():
    by_name = find_engine("abc")
    assert isinstance(by_name, ABC) and by_name.version.startswith("1.")
    path = shutil.which("berkeley-abc") or shutil.which("abc")
    by_path = find_engine(path)
    assert isinstance(by_path, ABC) and by_path.capabilities == by_name.capabilities


def test_ic3_without_nuxmv_means_abc_pdr(monkeypatch):
    monkeypatch.delenv("BTM_VERIFY_ENGINE", raising=False)
    monkeypatch.delenv("NUXMV", raising=False)
    engine = choose_engine(None, "ic3")
    if "ic3" in find_engine(None).capabilities:  # a nuXmv with IC3 is installed: it is used
        assert engine.name == "nuxmv"
    else:
        assert isinstance(engine, ABC) and engine.resolve_method("ic3", "invariant") == "pdr"


def test_abc_refuses_smv_files_and_bdds(tmp_path):
    abc = find_abc()
    with pytest.raises(BtmError, match="AIGER"):
        abc.check(tmp_path / "m.smv", [("safety", "invariant")])
    with pytest.raises(BtmError, match="no method 'bdd'"):
        abc.resolve_method("bdd", "invariant")


@pytest.fixture(scope="module")
def crashing_drone():
    from btm_verify import api
    return api.lower(str(ROOT / "models" / "drone_10x10.bt"), without_monitors=["collision"])


@pytest.mark.parametrize("method", ["pdr", "int", "bmc3", "dprove", "kind"])
def test_every_abc_method_finds_the_confirmed_crash(crashing_drone, method):
    from btm_verify import api
    result = api.check(crashing_drone, ["safety"], engine=find_abc(), method=method, timeout=120)
    lemma, rep = result.reports  # the lemma drone_free states safety's condition: safety takes its result
    assert result.fault is None and lemma.result.verdict == "violated" and lemma.result.method == method
    assert rep.result.verdict == "violated" and rep.result.method == "= lemma drone_free"
    assert rep.trace is not None and rep.trace.confirmed and rep.trace.spec == "safety"


def test_bmc3_within_too_small_a_bound_is_unknown():
    from btm_verify import api
    result = api.check(str(ROOT / "models" / "drone_10x10.bt"), ["safety"], engine=find_abc(),
                       method="bmc3", bound=3, timeout=120)
    rep = next(r for r in result.reports if r.result.name == "safety")  # after the lemma drone_free
    assert rep.result.verdict == "unknown" and rep.result.bound == 3 and result.exit_code == 2
