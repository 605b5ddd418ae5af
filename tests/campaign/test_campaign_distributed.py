"""A campaign on a real Dask cluster of separate processes: `dask scheduler` and two
`dask worker` processes started here on 127.0.0.1 (random free ports), the
campaign sent with --scheduler. Ctrl-C leaves no engine process on any
worker; a worker killed mid-job has its job rerun on the other one, and every
job is reported once with the verdicts of a serial run. Real NuSMV.

Every process started here is ended by its PID (and so are the engine
processes a killed worker leaves behind).
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from btm_verify.cli import main

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
DASK = Path(sys.executable).with_name("dask")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(predicate, timeout: float, what: str, interval: float = 0.02):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        got = predicate()
        if got:
            return got
        time.sleep(interval)
    raise AssertionError(f"timed out waiting for {what}")


def engines_under(proc: psutil.Process, batch_only: bool = True) -> list[psutil.Process]:
    """The NuSMV processes below `proc` (batch runs `-source`, not the version probe)."""
    out = []
    try:
        for child in proc.children(recursive=True):
            try:
                cmd = child.cmdline()
            except (psutil.NoSuchProcess, psutil.AccessDenied):
                continue
            if cmd and "NuSMV" in Path(cmd[0]).name and (not batch_only or "-source" in cmd):
                out.append(child)
    except psutil.NoSuchProcess:
        pass
    return out


def end(pids) -> None:
    """SIGKILL these PIDs (their own process groups for session leaders) and reap ours."""
    for pid in pids:
        try:
            os.killpg(pid, signal.SIGKILL) if os.getsid(pid) == pid else os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """{'address', 'workers': [psutil.Process, …]}: a scheduler and two single-threaded
    workers without nannies (killing a worker's PID kills the worker)."""
    tmp = tmp_path_factory.mktemp("dask")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    started: list[subprocess.Popen] = []

    def spawn(argv, log):
        p = subprocess.Popen(argv, stdout=open(tmp / log, "w"), stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True, cwd=tmp)
        started.append(p)
        return p

    try:
        spawn([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
              "scheduler.log")
        wait_for(lambda: _accepts(port), 30, "the scheduler")
        workers = [spawn([str(DASK), "worker", address, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
                          "--no-dashboard", "--name", f"w{i}", "--local-directory", str(tmp / f"w{i}")],
                         f"worker{i}.log") for i in (1, 2)]
        from distributed import Client

        with Client(address, timeout="20s") as client:
            client.wait_for_workers(2, timeout=60)
        yield {"address": address, "workers": [psutil.Process(w.pid) for w in workers]}
    finally:
        leftovers = [e.pid for p in started if p.poll() is None
                     for e in engines_under(psutil.Process(p.pid), batch_only=False)]
        # the workers first, while their scheduler still answers (a worker whose
        # scheduler is gone waits for it before closing), then the scheduler
        for group in (started[1:], started[:1]):
            for p in group:
                if p.poll() is None:
                    p.terminate()
            for p in group:
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    end([p.pid])
                    p.wait(timeout=5)
        end(leftovers)


def _accepts(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def start_campaign(plan: Path, address: str, report: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    return subprocess.Popen([sys.executable, "-m", "btm_verify.cli", "matrix", str(plan), "--scheduler", address,
                             "--no-cache", "--json", str(report)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            start_new_session=True, preexec_fn=_sigint_default)


def _sigint_default():
    """A Ctrl-C reaches the client even when the suite runs as a shell's background job
    (which starts with SIGINT ignored, and the client keeps an ignored signal ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_cancels_and_leaves_no_engine_on_any_worker(nusmv, cluster, tmp_path):
    slow = (ROOT / "tests" / "fixtures" / "timeouts" / "slow_spec.bt").read_text()
    for name in ("a", "b"):  # slow_mult: NuSMV needs minutes for its BDD, still running when cancelled
        (tmp_path / f"{name}.bt").write_text(slow)
    plan = tmp_path / "long.toml"
    plan.write_text('models = ["a.bt", "b.bt"]\nspecs = ["slow_mult"]\n')
    client = start_campaign(plan, cluster["address"], tmp_path / "r.json")
    try:
        workers = cluster["workers"]
        wait_for(lambda: all(engines_under(w) for w in workers), 90, "an engine on every worker")
        client.send_signal(signal.SIGINT)
        _, err = client.communicate(timeout=60)
        assert client.returncode == 130, err
        assert "stopped by SIGINT" in err
        wait_for(lambda: not any(engines_under(w, batch_only=False) for w in workers), 10,
                 "the workers' engines to be killed")
    finally:
        if client.poll() is None:
            end([client.pid])
            client.wait(timeout=10)


def test_a_worker_killed_mid_job_has_its_job_rerun_elsewhere(nusmv, cluster, tmp_path, capsys):
    plan = tmp_path / "plan.toml"  # jobs of about a second each
    plan.write_text(f"""
models = ["{MODELS}/drone_10x10_dense.bt", "{MODELS}/drone_10x10_sparse.bt"]
specs = ["safety"]
without_monitor = ["none", "each"]
""")
    reference = tmp_path / "serial.json"
    main(["matrix", str(plan), "--serial", "--no-cache", "--json", str(reference)])
    capsys.readouterr()
    want = {j["label"]: j["verdict"] for j in json.loads(reference.read_text())["jobs"]}

    victim, survivor = cluster["workers"]
    report = tmp_path / "r.json"
    client = start_campaign(plan, cluster["address"], report)
    try:
        orphans = wait_for(lambda: engines_under(victim), 90, "a job's engine on the first worker")
        victim.kill()  # SIGKILL, mid-job: its engine is running
        victim.wait(timeout=10)
        end([e.pid for e in orphans])  # the engine the dead worker leaves behind
        out, err = client.communicate(timeout=120)
    finally:
        if client.poll() is None:
            end([client.pid])
            client.wait(timeout=10)
    jobs = json.loads(report.read_text())["jobs"]
    assert sorted(j["index"] for j in jobs) == list(range(len(want)))  # each job once
    assert {j["label"]: j["verdict"] for j in jobs} == want
    assert client.returncode == 1  # the -collision runs are violated
    reruns = [line for line in err.splitlines() if line.startswith("rerun: ")]
    assert reruns, err
    rerun_label = reruns[0].removeprefix("rerun: ").split(" on ")[0]
    by_label = {j["label"]: j for j in jobs}
    assert by_label[rerun_label]["worker"] == survivor_address(survivor, jobs)


def survivor_address(survivor: psutil.Process, jobs) -> str:
    """The address (tcp://host:port) the surviving worker process listens on."""
    ports = {c.laddr.port for c in survivor.net_connections(kind="tcp") if c.status == psutil.CONN_LISTEN}
    return next(j["worker"] for j in jobs if int(j["worker"].rsplit(":", 1)[1]) in ports)
