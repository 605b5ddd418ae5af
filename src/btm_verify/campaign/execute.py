"""Run a campaign's jobs: from the cache, serially here, or on Dask distributed.

Dask: an embedded `LocalCluster` (one single-threaded worker process per core,
so one engine process per job per core) or an existing cluster at
`scheduler` (``tcp://HOST:PORT``). Each job is one `client.submit` of
`worker.run_job` carrying its model files; the scheduler reruns a job whose
worker dies elsewhere (Dask's ``distributed.scheduler.allowed-failures``,
default 3; a job that loses more workers is an error). Jobs announce their
start on a Dask event topic, which drives the live "running" count.

Ctrl-C or SIGTERM (which the CLI's `engines.processes.unwind_on_signals` turns
into a KeyboardInterrupt) cancels: every pending job is cancelled, and every
worker kills the engine process groups of this campaign
(`worker.kill_engines`) before the client disconnects. The embedded cluster's
workers ignore SIGINT, so a Ctrl-C at the terminal reaches only the client.
"""
from __future__ import annotations

import contextlib
import logging
import os
import signal
import threading
import uuid
from dataclasses import replace

from .. import __version__
from ..errors import BtmError
from .cache import Cache
from .results import JobResult
from .worker import engine_identity, kill_engines, run_job, topic

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"


def run_campaign(jobs, cache: Cache, progress, scheduler: str | None = None,
                 workers: int | None = None, serial: bool = False) -> list[JobResult]:
    """One result per job, in job order; `progress` sees every start and landing."""
    campaign = uuid.uuid4().hex[:12]
    results: dict[int, JobResult] = {}
    with contextlib.ExitStack() as stack:
        client = None
        if scheduler and not serial:
            client = stack.enter_context(_connect(scheduler, None))
        if client is not None and not client.scheduler_info().get("workers"):
            progress.note(f"waiting for a worker to join {scheduler} …")
        ids = _engine_ids(jobs, client)
        keys = {j.index: j.key(ids[j.engine, j.method], __version__) for j in jobs}
        pending = []
        for job in jobs:
            hit = cache.get(keys[job.index])
            if hit is not None:
                results[job.index] = _as_cached(hit, job)
                progress.landed(job, results[job.index])
            else:
                pending.append(job)
        if pending and serial:
            for job in pending:
                progress.started(job.index, "local")
                results[job.index] = _land(run_job(job, campaign, keys[job.index]), job, cache, progress)
        elif pending:
            if client is None:
                client = stack.enter_context(_connect(None, workers))
            _run_on_dask(client, pending, keys, campaign, cache, progress, results)
    return [results[j.index] for j in jobs]


def _engine_ids(jobs, client) -> dict:
    """Engine name + version per (engine, method) setting (the method can choose the
    engine, as in `check --method pdr`), as the workers (or this machine) see it."""
    out = {}
    for engine, method in dict.fromkeys((j.engine, j.method) for j in jobs):
        if client is not None:
            ident, problem, hint = client.submit(engine_identity, engine, method, pure=False).result()
        else:
            ident, problem, hint = engine_identity(engine, method)
        if problem:
            where = "on the cluster's workers: " if client is not None else ""
            raise BtmError(where + problem, hint=hint)
        out[engine, method] = ident
    return out


def _as_cached(hit: JobResult, job) -> JobResult:
    return replace(hit, index=job.index, dimensions=job.dimensions(), cached=True)


def _land(result: JobResult, job, cache: Cache, progress) -> JobResult:
    cache.put(result)
    progress.landed(job, result)
    return result


def _run_on_dask(client, pending, keys, campaign, cache, progress, results) -> None:
    from distributed import as_completed

    by_key = {}
    client.subscribe_topic(topic(campaign), lambda event: progress.started(event[1]["index"],
                                                                            event[1]["worker"]))
    futures = []
    for job in pending:
        fut = client.submit(run_job, job, campaign, keys[job.index], priority=_size(job),
                            key=f"btm-verify-{campaign}-{job.index}", pure=False)
        by_key[fut.key] = job
        futures.append(fut)
    try:
        for fut in as_completed(futures):
            job = by_key[fut.key]
            results[job.index] = _land(_outcome(fut, job, keys), job, cache, progress)
    except BaseException:  # Ctrl-C / SIGTERM (the CLI turns both into KeyboardInterrupt)
        _cancel(client, futures, campaign)
        raise
    finally:
        with contextlib.suppress(Exception):
            client.unsubscribe_topic(topic(campaign))


def _size(job) -> int:
    """Dask priority: bigger models first (they take longest), for a shorter campaign."""
    return len(job.files.data) + sum(len(d) for _, d in job.files.includes)


def _outcome(fut, job, keys) -> JobResult:
    """The job's result, or an error result for a job Dask gave up on."""
    try:
        return fut.result()
    except Exception as exc:  # KilledWorker (lost too many workers), CancelledError, …
        return JobResult(index=job.index, key=keys[job.index], verdict="error",
                         message=f"error: the job did not finish on the cluster: {type(exc).__name__}: {exc}",
                         dimensions=job.dimensions())


def _cancel(client, futures, campaign: str) -> None:
    client.cancel(futures, force=True)
    with contextlib.suppress(Exception):
        client.run(kill_engines, campaign)


@contextlib.contextmanager
def _connect(scheduler: str | None, workers: int | None):
    """A Dask client of the cluster at `scheduler`, or of an embedded LocalCluster."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise BtmError(f"cannot reach the Dask scheduler at {scheduler}: {exc}",
                           hint=f"start one with `dask scheduler`, or drop --scheduler/{SCHEDULER_ENV}") from None
        with client:
            yield client
        return
    from ..engines.portfolio import JOB_CORES_ENV

    machine = len(os.sched_getaffinity(0))
    n = workers or machine
    share = {JOB_CORES_ENV: str(max(1, machine // n))}  # a portfolio job races only on a core of its own
    with _workers_ignore_sigint():
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, env=share,
                               dashboard_address=None, silence_logs=logging.ERROR)
    with cluster, Client(cluster) as client:
        yield client


@contextlib.contextmanager
def _workers_ignore_sigint():
    """Worker processes started in here ignore SIGINT (a terminal's Ctrl-C goes to
    the whole process group): the client cancels and kills their engines first."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def scheduler_address(option: str | None) -> str | None:
    """--scheduler, else $DASK_SCHEDULER_ADDRESS, else None (embedded cluster)."""
    return option or os.environ.get(SCHEDULER_ENV) or None

