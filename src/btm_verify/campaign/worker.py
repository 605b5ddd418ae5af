"""What runs on a Dask worker: one job, the engine probe, and the cancel kill.

`run_job` writes the job's model files into a private temporary folder, calls
`verify.check_spec` and turns every outcome, including faults, into a
:class:`JobResult` (a job never raises, so one bad model does not stop the
campaign). The engine runs in its own process group (engines/batch.py);
`kill_engines` kills those groups on cancel.
"""
from __future__ import annotations

import os
import resource
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

from ..errors import BtmError, EngineError, InternalError
from .results import JobResult

_ACTIVE: Counter = Counter()   # campaign id -> jobs of it running in this process
_CANCELLED: set[str] = set()   # campaigns cancelled here: their late jobs do nothing
_LOCK = threading.Lock()


def topic(campaign: str) -> str:
    """The Dask event topic on which jobs of `campaign` announce their start."""
    return f"btm-verify-campaign-{campaign}"


def run_job(job, campaign: str, key: str) -> JobResult:
    """Run `job` of `campaign` (`key`: its cache key) and return its result."""
    where = _worker_address()
    base = dict(index=job.index, key=key, worker=where, dimensions=job.dimensions())
    with _LOCK:
        if campaign in _CANCELLED:
            return JobResult(verdict="error", message="campaign cancelled", **base)
        _ACTIVE[campaign] += 1
    _announce(campaign, {"index": job.index, "worker": where})
    started, cpu0 = time.monotonic(), _cpu()
    try:
        with tempfile.TemporaryDirectory(prefix="btm-verify-campaign-") as tmp:
            path = job.files.write(Path(tmp))
            try:
                res = _checked(job, path, base, started)
            except Exception as exc:  # every fault is a result, never a lost job
                verdict, message = _fault(exc)
                message = message.replace(str(path.parent) + os.sep, _shown_dir(job.model))
                res = JobResult(verdict=verdict, message=message, wall=time.monotonic() - started, **base)
        res.cpu = round(_cpu() - cpu0, 3)
        return res
    finally:
        with _LOCK:
            _ACTIVE[campaign] -= 1


def _checked(job, path: Path, base: dict, started: float) -> JobResult:
    from .verify import check_spec

    out = check_spec(str(path), job.spec, job.without, job.encoding, job.engine, job.method,
                     job.bound, job.timeout, job.translator)
    if out.trace is not None:
        out.trace["file"] = job.model  # not the worker's temporary copy
    return JobResult(verdict=out.verdict, kind=out.kind, method=out.method, engine=out.engine,
                     seconds=out.seconds, bound=out.bound, message=out.message, trace=out.trace,
                     ticks=out.ticks, lasso=out.lasso, wall=time.monotonic() - started, **base)


def _cpu() -> float:
    """CPU seconds of this process and its finished children (the engines: a job's
    engine processes end, and are waited for, before it returns). Exact per job on
    single-threaded workers (the default); on a worker running several jobs at once
    their CPU is mixed."""
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


def _fault(exc: Exception) -> tuple[str, str]:
    if isinstance(exc, EngineError):
        return ("timeout" if exc.message.startswith("timeout") else "error"), exc.one_line()
    if isinstance(exc, BtmError):
        return "error", exc.one_line()
    if isinstance(exc, InternalError):
        return "error", f"internal error (a bug in btm-verify, please report it): {exc}"
    return "error", f"internal error (a bug in btm-verify, please report it): {type(exc).__name__}: {exc}"


def _shown_dir(model: str) -> str:
    parent = str(Path(model).parent)
    return "" if parent == "." else parent + os.sep


def engine_identity(engine, method: str = "auto") -> tuple[str, str | None, str | None]:
    """('nusmv 2.5.4', None, None), or ('', message, hint) if this process has no such engine."""
    from .verify import engine_identity as identity

    try:
        return identity(engine, method), None, None
    except BtmError as exc:
        return "", exc.message, exc.hint


def kill_engines(campaign: str) -> int:
    """Mark `campaign` cancelled in this process and, if one of its jobs is running
    here, SIGKILL the engine process groups this process has running
    (engines/processes.py registers each one). Returns how many were killed."""
    from ..engines import processes

    with _LOCK:
        _CANCELLED.add(campaign)
        if not _ACTIVE[campaign]:
            return 0
    groups = processes.live()
    for pgid in groups:
        processes.kill_group(pgid)
    return len(groups)


def _worker_address() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):  # run outside Dask (serial mode)
        return "local"


def _announce(campaign: str, msg: dict) -> None:
    try:
        from distributed import get_worker

        get_worker().log_event(topic(campaign), msg)
    except (ImportError, ValueError):
        pass
