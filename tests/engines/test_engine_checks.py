"""Batch and interactive checks on hand-written models in tests/fixtures/smv (real NuSMV)."""
from __future__ import annotations

import os
import shutil
import signal
import threading
import time
from pathlib import Path

import pytest

from btm_verify.engines import Property, PropertyResult, run_checks
from btm_verify.engines.output import error_location
from btm_verify.errors import BtmError, EngineError

pytestmark = pytest.mark.engine

INV, LTL, CTL = "invariant", "ltl", "ctl"
COUNTER = [Property("low", INV), Property("bounded", INV),
           Property("eventually_high", LTL), Property("can_reach_five", CTL)]


def verdicts(results):
    return {r.name: r.verdict for r in results}


@pytest.mark.parametrize("interactive", [False, True], ids=["batch", "interactive"])
def test_invariant_holds_and_fails(nusmv, smv_dir, interactive):
    rs = nusmv.check(smv_dir / "counter.smv", COUNTER, interactive=interactive)
    assert [r.name for r in rs] == ["low", "bounded", "eventually_high", "can_reach_five"]
    assert verdicts(rs) == {"low": "violated", "bounded": "holds",
                            "eventually_high": "violated", "can_reach_five": "holds"}
    for r in rs:
        assert isinstance(r, PropertyResult)
        assert r.engine == "nusmv" and r.method == "bdd" and r.bound is None
        assert r.seconds >= 0
        assert (r.trace is None) == (r.verdict == "holds")
    low = rs[0]
    assert low.kind == INV and "x < 3" in low.message
    # the shortest counterexample: x steps 0,1,2,3; DEFINE `high` and the input included,
    # every state complete (the engine prints only changed values)
    assert low.trace.states == [
        {"x": 0, "mode": "idle", "high": False},
        {"x": 1, "mode": "busy", "high": False},
        {"x": 2, "mode": "busy", "high": False},
        {"x": 3, "mode": "busy", "high": True},
    ]
    assert low.trace.inputs == [{"step": True}] * 3
    assert low.trace.loop_start is None
    # LTL F high fails by never stepping: a lasso
    ev = rs[2].trace
    assert ev.loop_start is not None and all(s["x"] == 0 for s in ev.states)


def test_ltl_lasso_loop_index(nusmv, smv_dir):
    rs = nusmv.check(smv_dir / "lasso.smv", [Property("back_to_zero", LTL),
                                            Property("never_one_again", LTL)])
    bad, good = rs
    assert good.verdict == "holds"
    assert bad.verdict == "violated"
    t = bad.trace
    assert [s["x"] for s in t.states] == [0, 1, 2, 3, 2]
    assert [s["odd"] for s in t.states] == [False, True, False, True, False]
    assert t.loop_start == 2
    assert t.states[-1] == t.states[t.loop_start]  # NuSMV repeats the loop state
    assert t.inputs == [{}] * 4  # no IVAR in this model


def test_bmc_counterexample_depth(nusmv, smv_dir):
    props = [Property("below5", INV), Property("always_below5", LTL),
             Property("stays_at_most8", LTL)]
    rs = nusmv.check(smv_dir / "deep.smv", props, method="bmc", bound=8)
    inv, ltl, ok = rs
    assert inv.method == "bmc" and inv.bound == 8
    assert inv.verdict == "violated" and [s["y"] for s in inv.trace.states] == [0, 1, 2, 3, 4, 5]
    assert ltl.verdict == "violated" and len(ltl.trace.states) == 6  # depth 5
    assert ltl.trace.states[-1]["y"] == 5
    assert ok.verdict == "unknown" and ok.bound == 8 and ok.trace is None
    assert "bound 8" in ok.message


def test_bmc_bound_too_small_is_unknown(nusmv, smv_dir):
    rs = nusmv.check(smv_dir / "deep.smv", [Property("below5", INV),
                                           Property("always_below5", LTL)], method="bmc", bound=3)
    assert [(r.verdict, r.bound, r.trace) for r in rs] == [("unknown", 3, None)] * 2


def test_bmc_proves_invariant_by_induction(nusmv, smv_dir):
    (r,) = nusmv.check(smv_dir / "counter.smv", [Property("bounded", INV)], method="bmc", bound=4)
    assert r.verdict == "holds" and r.method == "bmc"


def test_ctl_needs_bdd(nusmv, smv_dir):
    with pytest.raises(BtmError, match="cannot check CTL"):
        nusmv.check(smv_dir / "counter.smv", [Property("can_reach_five", CTL)], method="bmc")
    with pytest.raises(BtmError, match="cannot use method ic3"):
        nusmv.check(smv_dir / "counter.smv", [Property("low", INV)], method="ic3")


def test_mixed_methods_in_one_session(nusmv, smv_dir):
    with nusmv.session(smv_dir / "deep.smv", method="bdd") as s:
        a = s.check(Property("below5", INV))
        b = s.check(Property("always_below5", LTL), method="bmc", bound=10)
        assert s.sent.count("go") == 1 and s.sent.count("go_bmc") == 1
    assert a.method == "bdd" and b.method == "bmc" and len(b.trace.states) == 6


def test_three_properties_one_session_one_build(nusmv, smv_dir):
    props = [Property("low", INV), Property("bounded", INV), Property("eventually_high", LTL)]
    with nusmv.session(smv_dir / "counter.smv") as s:
        rs = [s.check(p) for p in props]
        assert s.sent.count("go") == 1
        assert [c.split()[0] for c in s.sent] == ["go", "check_invar", "check_invar",
                                                  "check_ltlspec"]
        # asking again answers from the session (NuSMV itself would print nothing)
        again = s.check(props[0])
        assert again == rs[0] and len(s.sent) == 4
        with pytest.raises(EngineError, match="already checked"):
            s.check(props[0], method="bmc")
    assert verdicts(rs) == {"low": "violated", "bounded": "holds", "eventually_high": "violated"}


def _comparable(r: PropertyResult):
    return (r.name, r.kind, r.verdict, r.engine, r.method, r.bound, r.trace, r.message)


@pytest.mark.parametrize("model,props,method,bound", [
    ("counter.smv", COUNTER, "auto", None),
    ("lasso.smv", [Property("back_to_zero", LTL), Property("never_one_again", LTL)], "bdd", None),
    ("deep.smv", [Property("below5", INV), Property("always_below5", LTL)], "bmc", 7),
])
def test_batch_and_interactive_agree(nusmv, smv_dir, model, props, method, bound):
    batch = nusmv.check(smv_dir / model, props, method=method, bound=bound)
    inter = nusmv.check(smv_dir / model, props, method=method, bound=bound, interactive=True)
    assert [_comparable(r) for r in batch] == [_comparable(r) for r in inter]
    assert any(r.trace for r in batch)


def test_duplicate_property_checked_once(nusmv, smv_dir):
    rs = nusmv.check(smv_dir / "counter.smv", [Property("low", INV), Property("low", INV)])
    assert [r.verdict for r in rs] == ["violated", "violated"] and rs[0] is not rs[1]


def test_run_checks_entry_point(nusmv, smv_dir):
    seen = []
    rs = run_checks(smv_dir / "counter.smv", [("low", INV), ("bounded", INV)],
                    engine=str(nusmv.path), on_progress=seen.append)
    assert seen == rs and verdicts(rs) == {"low": "violated", "bounded": "holds"}


# --- faults -----------------------------------------------------------------------------------

@pytest.mark.parametrize("interactive", [False, True], ids=["batch", "interactive"])
def test_syntax_error_with_line(nusmv, smv_dir, interactive):
    with pytest.raises(EngineError) as info:
        nusmv.check(smv_dir / "syntax_error.smv", [Property("p", INV)], interactive=interactive)
    msg = info.value.one_line()
    assert "syntax error" in msg and "\n" not in msg
    assert error_location(msg) == (str(smv_dir / "syntax_error.smv"), 6)


def test_type_error_with_line(nusmv, smv_dir):
    with pytest.raises(EngineError) as info:
        nusmv.check(smv_dir / "type_error.smv", [Property("p", INV)])
    msg = info.value.message
    assert "illegal operand types" in msg and "line 7" in msg


def test_unknown_property_name(nusmv, smv_dir):
    with pytest.raises(EngineError) as info:
        nusmv.check(smv_dir / "counter.smv", [Property("bounded", INV), Property("nope", INV)])
    assert "nope" in info.value.message and 'No property named "nope"' in info.value.message
    assert [r.name for r in info.value.partial] == ["bounded"]


def test_missing_model_file(nusmv, tmp_path):
    with pytest.raises(EngineError, match="does not exist"):
        nusmv.check(tmp_path / "nothing.smv", [Property("p", INV)])


def _engine_pids(model: Path) -> list[int]:
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().split(b"\0")
            state = next(l for l in (d / "status").read_text().splitlines() if l.startswith("State"))
        except (OSError, StopIteration):
            continue
        if str(model).encode() in cmd and "zombie" not in state:
            pids.append(int(d.name))
    return pids


@pytest.fixture
def slow_model(smv_dir, tmp_path):
    model = tmp_path / "slow.smv"  # a private path, so that its processes can be found
    shutil.copy(smv_dir / "slow.smv", model)
    return model


def test_timeout_kills_the_check_and_the_batch_goes_on(nusmv, slow_model):
    """Batch mode: a property over its step timeout is reported as 'timeout' and the
    others are still checked (issue 13); no engine process is left."""
    t0 = time.monotonic()
    results = nusmv.check(slow_model, [Property("never_max", INV), Property("quick", INV)], timeout=1.0)
    assert time.monotonic() - t0 < 15
    assert [(r.name, r.verdict) for r in results] == [("never_max", "timeout"), ("quick", "holds")]
    assert _engine_pids(slow_model) == []


def test_timeout_kills_the_interactive_check(nusmv, slow_model):
    t0 = time.monotonic()
    with pytest.raises(EngineError) as info:
        nusmv.check(slow_model, [Property("quick", INV), Property("never_max", INV)],
                    timeout=1.0, interactive=True)
    assert time.monotonic() - t0 < 8
    err = info.value
    assert "timeout" in err.message and "never_max" in err.message
    assert [(r.name, r.verdict) for r in err.partial] == [("quick", "holds")]
    assert _engine_pids(slow_model) == []


def test_crash_by_signal_names_the_property(nusmv, slow_model):
    def shoot():
        for _ in range(100):
            time.sleep(0.1)
            pids = [p for p in _engine_pids(slow_model)
                    if b"NuSMV" in Path(f"/proc/{p}/cmdline").read_bytes().split(b"\0")[0]]
            if pids:
                time.sleep(0.5)
                os.kill(pids[0], signal.SIGSEGV)
                return
    t = threading.Thread(target=shoot)
    t.start()
    with pytest.raises(EngineError) as info:
        nusmv.check(slow_model, [Property("quick", INV), Property("never_max", INV)], timeout=30)
    t.join()
    assert "signal SIGSEGV" in info.value.message and "never_max" in info.value.message
    assert [r.name for r in info.value.partial] == ["quick"]


def test_session_is_killed_after_the_last_result(nusmv, slow_model):
    with nusmv.session(slow_model) as s:
        pid = s.pid
        assert s.check(Property("quick", INV)).verdict == "holds"
    assert not Path(f"/proc/{pid}").exists() or _engine_pids(slow_model) == []


def test_temp_files_removed(nusmv, smv_dir, tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", None)
    nusmv.check(smv_dir / "counter.smv", [Property("low", INV)])
    with pytest.raises(EngineError):
        nusmv.check(smv_dir / "syntax_error.smv", [Property("p", INV)])
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("interactive", [False, True], ids=["batch", "interactive"])
def test_out_of_memory_is_reported(nusmv, smv_dir, interactive):
    # a 20 MiB address-space cap: CUDD cannot allocate its tables for wide.smv
    with pytest.raises(EngineError) as info:
        nusmv.check(smv_dir / "wide.smv", [Property("deep", INV)], interactive=interactive,
                    memory_limit=20)
    assert "ran out of memory" in info.value.message
    assert "\n" not in info.value.one_line()
