"""Stop signals, engine start-up, timeouts and broken engine output (issue 11 items 3, 6).

Signal tests run the real `btm-verify check` on a model NuSMV needs seconds for
(three nested counters), send the signal while NuSMV runs, and look in /proc for
any process still running whose command line names the test's private TMPDIR
(the engine's argv holds the .smv path inside it). The fault tests use
deliberately broken engines: shell scripts that hang after the banner, or that
run the real NuSMV and cut its counterexample.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from btm_verify.cli import main
from btm_verify.engines import base

pytestmark = pytest.mark.engine

ROOT = Path(__file__).resolve().parents[2]
# three nested counters: NuSMV needs 40^3 = 64000 BDD image steps (about 3 s) to reach the top,
# while the front end has almost nothing to do
SLOW_MODEL_TEXT = """\
model slow_counter
const N = 39
blackboard { a: 0..N = 0
  b: 0..N = 0
  c: 0..N = 0 }
action inc {
  if a < N { a := a + 1 } else {
    a := 0
    if b < N { b := b + 1 } else { b := 0; if c < N { c := c + 1 } else { c := 0 } }
  }
  return success
}
tree inc
spec never_top = invariant not (a == N and b == N and c == N)
"""
SMALL_MODEL = ROOT / "models" / "examples" / "counter.bt"


def _running(needle: str) -> list[int]:
    """Live (non-zombie) processes whose command line contains `needle`."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ")
            state = (d / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            continue
        if needle.encode() in cmd and state != "Z":
            out.append(int(d.name))
    return out


def _alive(pids, grace: float = 2.0) -> list[int]:
    """The pids still running (not gone, not zombies) after up to `grace` seconds: a
    SIGKILLed process needs a moment to die on a loaded machine."""
    pids, deadline = list(pids), time.monotonic() + grace
    while True:
        alive = []
        for pid in pids:
            try:
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except (OSError, IndexError):
                continue
            if state != "Z":
                alive.append(pid)
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.05)


def _ours(tmp: Path) -> list[str]:
    """What btm-verify left in TMPDIR (lark's grammar cache is not ours)."""
    return sorted(p.name for p in tmp.iterdir() if p.name.startswith("btm"))


def _default_signals():
    """In the child: a suite run as a background job inherits an ignored SIGINT, which
    btm-verify rightly keeps ignoring; these tests are about signals that are not."""
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, signal.SIG_DFL)


@pytest.mark.parametrize("sig,interactive", [
    (signal.SIGTERM, False), (signal.SIGHUP, False), (signal.SIGINT, False), (signal.SIGTERM, True)],
    ids=["SIGTERM", "SIGHUP", "SIGINT", "SIGTERM-interactive"])
def test_stop_signal_kills_engine_and_removes_temp_files(nusmv, tmp_path, sig, interactive):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    model = tmp_path / "slow.bt"
    model.write_text(SLOW_MODEL_TEXT)
    argv = [sys.executable, "-m", "btm_verify.cli", "check", str(model), "-q"]
    proc = subprocess.Popen(argv + (["--interactive"] if interactive else []),
                            env=dict(os.environ, TMPDIR=str(tmp)), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_default_signals)
    try:
        deadline = time.monotonic() + 30
        while not _running(str(tmp)) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        engine = _running(str(tmp))
        assert engine, "NuSMV never started"
        time.sleep(0.5)  # NuSMV is now deep in the check (it needs seconds more)
        assert _alive(engine) and proc.poll() is None
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 128 + sig
    assert f"stopped by {signal.Signals(sig).name}" in err and "Traceback" not in err
    assert _alive(engine) == [] and _running(str(tmp)) == []
    assert _ours(tmp) == []


def _script(path: Path, text: str) -> Path:
    path.write_text("#!/bin/sh\n" + text)
    path.chmod(0o755)
    return path


def test_banner_then_hang_is_a_probe_timeout(tmp_path, capsys):
    pids = tmp_path / "pids"
    fake = _script(tmp_path / "NuSMV", f"echo $$ >> {pids}\necho '*** This is NuSMV 2.5.4'\n"
                                       f"sleep 1000 &\necho $! >> {pids}\nwait\n")
    t0 = time.monotonic()
    assert main(["check", str(SMALL_MODEL), "--engine", str(fake), "--timeout", "1"]) == 2
    assert time.monotonic() - t0 < 6  # one probe, capped by --timeout (was 2 x 30 s)
    err = capsys.readouterr().err
    assert "did not answer `help` within 1 s" in err and "NuSMV 2.5.4 banner" in err
    assert "neither" not in err
    assert _alive(int(p) for p in pids.read_text().split()) == []


@pytest.mark.parametrize("interactive", [False, True], ids=["batch", "interactive"])
def test_engine_start_up_honours_timeout(nusmv, tmp_path, capsys, interactive):
    pids = tmp_path / "pids"
    # answers the probe (`NuSMV -int`, one argument) as the real NuSMV, then hangs after
    # the banner once it is given a model
    fake = _script(tmp_path / "NuSMV", f'if [ "$#" = 1 ]; then exec "{nusmv.path}" "$@"; fi\n'
                                       f"echo $$ >> {pids}\necho '*** This is NuSMV 2.5.4'\n"
                                       f"sleep 1000 &\necho $! >> {pids}\nwait\n")
    t0 = time.monotonic()
    argv = ["check", str(SMALL_MODEL), "--engine", str(fake), "--timeout", "2"]
    assert main(argv + (["--interactive"] if interactive else [])) == 2
    assert time.monotonic() - t0 < 10  # was 30 s (interactive) or forever (batch)
    assert "took longer than 2 s starting the engine" in capsys.readouterr().err
    assert _alive(int(p) for p in pids.read_text().split()) == []


def test_start_timeout_is_capped_and_follows_the_step_timeout(monkeypatch):
    monkeypatch.delenv(base.TIMEOUT_ENV, raising=False)
    assert base.start_timeout(None) == base.START_TIMEOUT
    assert base.start_timeout(2) == 2 and base.start_timeout(10_000) == base.START_TIMEOUT


@pytest.mark.parametrize("value", ["0", "-5", "nan", "inf", "-inf", "soon"])
def test_timeout_must_be_positive_and_finite(value, capsys):
    with pytest.raises(SystemExit) as info:
        main(["check", str(SMALL_MODEL), f"--timeout={value}"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "--timeout" in err and err.count("\n") == 1


def test_default_timeout_is_shown_and_can_be_changed(nusmv, monkeypatch, capsys):
    from btm_verify.cli import build_parser

    monkeypatch.delenv(base.TIMEOUT_ENV, raising=False)
    assert "default 3600 s" in " ".join(build_parser()._subparsers._group_actions[0]
                                        .choices["check"].format_help().split())
    assert main(["engine", "status"]) == 0
    assert "step timeout: 3600 s" in capsys.readouterr().out
    monkeypatch.setenv(base.TIMEOUT_ENV, "90")
    assert base.default_timeout() == 90
    assert main(["engine", "status"]) == 0
    assert "step timeout: 90 s" in capsys.readouterr().out
    monkeypatch.setenv(base.TIMEOUT_ENV, "0")
    assert main(["engine", "status"]) == 2
    err = capsys.readouterr().err
    assert base.TIMEOUT_ENV in err and err.count("\n") == 1


# awk programs that cut the counterexample of the real NuSMV but keep everything else
CUTS = {
    # the first state loses its values: the trace is cut right after its first line
    "empty_first_state": "/-> State: 1.1/ {print; cut=1; next} /BTMV|^-- / {cut=0} !cut {print}",
    # every state keeps only its first value
    "incomplete_first_state": "/-> State:/ {print; k=1; next} k==1 && / = / {print; k=2; next} "
                              "k==2 && / = / {next} {k=0; print}",
}


LOOPLESS = "\"{nusmv}\" \"$@\" | grep -v 'Loop starts here'\n"  # drops the lasso's loop mark
ONE_SHOT = ROOT / "models" / "examples" / "one_shot.bt"  # work_forever = G F …: violated


def test_lasso_without_its_loop_is_an_engine_output_error(nusmv, tmp_path, capsys):
    fake = _script(tmp_path / "NuSMV", LOOPLESS.format(nusmv=nusmv.path))
    assert main(["check", str(ONE_SHOT), "--engine", str(fake), "--spec", "work_forever", "-q"]) == 2
    err = capsys.readouterr().err  # G F p was checked as AG AF p: the trace builder sees it
    assert "lost its loop" in err and "internal error" not in err and err.count("\n") == 1


def test_ltl_bdd_counterexample_without_loop_is_refused_by_the_engine_layer(nusmv, tmp_path):
    from btm_verify import api
    from btm_verify.engines import Property
    from btm_verify.errors import EngineError

    lowered = api.lower(ONE_SHOT, gf_as_ctl=False)  # keep G F p an LTLSPEC
    smv = tmp_path / "m.smv"
    smv.write_text(lowered.smv)
    prop = Property(next(p.name for p in lowered.ts.specs if p.spec == "work_forever"), "ltl")
    assert nusmv.check(smv, [prop])[0].trace.loop_start is not None  # the real output is a lasso
    fake = _script(tmp_path / "NuSMV", LOOPLESS.format(nusmv=nusmv.path))
    liar = type(nusmv)(fake, nusmv.version, nusmv.capabilities, nusmv.commands)
    with pytest.raises(EngineError, match="without its loop"):
        liar.check(smv, [prop], method="bdd")


def test_cut_trace_keeps_the_other_specs_results(nusmv, tmp_path, capsys):
    fake = _script(tmp_path / "NuSMV", f"\"{nusmv.path}\" \"$@\" | awk '{CUTS['incomplete_first_state']}'\n")
    assert main(["check", str(SMALL_MODEL), "--engine", str(fake), "-q"]) == 2
    out, err = capsys.readouterr()
    assert "bounded" in out and "reaches_max" in out and "holds" in out  # partial results shown
    assert "never_max is incomplete" in err and err.count("\n") == 1


@pytest.mark.parametrize("cut", sorted(CUTS) + ["output_ends_mid_trace"])
def test_cut_trace_is_an_engine_output_error(nusmv, tmp_path, capsys, cut):
    awk = CUTS.get(cut, "/-> State: 1.3/ {exit} {print}")  # the last: the stream just stops
    fake = _script(tmp_path / "NuSMV", f"\"{nusmv.path}\" \"$@\" | awk '{awk}'\n")
    assert main(["check", str(SMALL_MODEL), "--engine", str(fake), "--spec", "never_max", "-q"]) == 2
    err = capsys.readouterr().err
    assert "internal error" not in err and "bug in btm-verify" not in err and err.count("\n") == 1
    if cut in CUTS:
        assert ("trace" in err or "counterexample" in err) and ("cut" in err or "garbled" in err)
    else:
        assert "stopped" in err and "checking property never_max" in err


def test_signal_while_an_engine_starts_waits_for_its_registration():
    from btm_verify.engines import processes

    seen = []
    with pytest.raises(processes.Interrupted) as info:
        with processes.unwind_on_signals():
            with processes.starting():  # e.g. between Popen() and processes.started()
                os.kill(os.getpid(), signal.SIGTERM)
                seen.append("still starting")
            seen.append("not reached")
    assert seen == ["still starting"] and info.value.signum == signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL  # handlers restored


@pytest.mark.parametrize("interactive", [False, True], ids=["batch", "interactive"])
def test_engine_that_crashes_at_start_is_reported_plainly(nusmv, tmp_path, capsys, interactive):
    # answers the probe as the real NuSMV, then dies of SIGSEGV once given a model
    fake = _script(tmp_path / "NuSMV", f'if [ "$#" = 1 ]; then exec "{nusmv.path}" "$@"; fi\n'
                                       "echo '*** This is NuSMV 2.5.4'\nkill -SEGV $$\n")
    argv = ["check", str(SMALL_MODEL), "--engine", str(fake), "--timeout", "20"]
    assert main(argv + (["--interactive"] if interactive else [])) == 2
    err = capsys.readouterr().err
    assert "crashed with signal SIGSEGV" in err and err.count("\n") == 1


def test_stop_signal_wins_over_a_failing_cleanup():
    from btm_verify.engines import processes

    old = signal.signal(signal.SIGHUP, signal.SIG_DFL)  # as on a terminal (not under nohup)
    try:
        with pytest.raises(processes.Interrupted) as info:
            with processes.unwind_on_signals():
                try:
                    os.kill(os.getpid(), signal.SIGHUP)
                finally:  # e.g. a status line written to the terminal that SIGHUP closed
                    raise OSError(5, "Input/output error")
    finally:
        signal.signal(signal.SIGHUP, old)
    assert info.value.signum == signal.SIGHUP
    assert processes.interrupted(info.value) == 128 + signal.SIGHUP


def test_ignored_signals_stay_ignored():
    """`nohup btm-verify …` ignores SIGHUP; btm-verify must not start catching it."""
    from btm_verify.engines import processes

    old = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with processes.unwind_on_signals():
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL  # caught
            os.kill(os.getpid(), signal.SIGHUP)  # nothing happens
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, old)
