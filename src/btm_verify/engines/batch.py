"""Batch runner: one engine process for all properties, driven by a command script.

The script (``-source``) builds the model once and checks each property by
name, with ``echo`` markers around every step so that the output can be cut
into sections and every property timed on its own::

    set on_failure_script_quits 1
    echo BTMV-STEP build
    go
    echo BTMV-STEP 0
    check_invar -P safety
    echo BTMV-STEP 1
    check_ltlspec -P liveness
    echo BTMV-STEP done
    quit

The engine runs as ``NuSMV -source script model.smv </dev/null`` in its own
process group, its output line-buffered (``stdbuf -oL``) so markers arrive when
they are printed. `timeout` applies to each step. Once the last result is read
the process is killed: NuSMV frees every BDD on ``quit``, which can take most
of the wall time on big models.

A property whose step times out gets the verdict "timeout" (its `seconds` =
the limit) and the run goes on: the process is killed (NuSMV cannot abandon a
check) and one new process builds the model again for the properties left.
The build step and the start-up still end the run with an EngineError.
"""
from __future__ import annotations

import os
import queue
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Callable, Sequence

from ..errors import EngineError
from . import processes
from .timeouts import resolve_timeout, start_timeout
from .output import build_error, find_error, is_out_of_memory, make_result, memory_limiter
from .results import Property, PropertyResult

MARK = "BTMV-STEP"


def plan_methods(engine, props: Sequence[Property], method: str, bound: int | None):
    """[(property, concrete method, effective bound)] for `props`."""
    out = []
    for p in props:
        m = engine.resolve_method(method, p.kind)
        out.append((p, m, engine.effective_bound(m, bound)))
    return out


def write_script(engine, plan, path: Path, smv: Path | None = None) -> list[str]:
    lines = ["set on_failure_script_quits 1", f"echo {MARK} build"]
    lines += engine.fixpoint_commands(plan, smv)
    lines += engine.build_commands({m for _, m, _ in plan})
    for i, (p, m, k) in enumerate(plan):
        lines += [f"echo {MARK} {i}", engine.check_command(p, m, k)]
    lines += [f"echo {MARK} done", "quit"]
    path.write_text("\n".join(lines) + "\n")
    return lines


def run_batch(engine, smv: Path, props: Sequence[Property], method: str = "auto",
              bound: int | None = None, timeout: float | None = None,
              on_progress: Callable[[PropertyResult], None] | None = None,
              memory_limit: int | None = None) -> list[PropertyResult]:
    plan = plan_methods(engine, props, method, bound)
    timeout = resolve_timeout(timeout)
    if not Path(smv).is_file():
        raise EngineError(f"model file {smv} does not exist")
    results: list[PropertyResult] = []
    while plan:
        try:
            _run_once(engine, Path(smv), plan, timeout, results, on_progress, memory_limit)
            break
        except _StepTimeout as t:  # that property: "timeout"; a new process for the rest
            p, m, k = plan[t.step]
            r = PropertyResult(p.name, p.kind, "timeout", engine.name, m, t.limit, bound=k,
                               message=f"no verdict within {t.limit:g} s (--timeout)")
            results.append(r)
            if on_progress:
                on_progress(r)
            plan = plan[t.step + 1:]
    return results


class _StepTimeout(EngineError):
    """A property's step ran past the timeout (run_batch records it and goes on)."""

    def __init__(self, message: str, step: int, limit: float, partial):
        super().__init__(message, partial=partial)
        self.step, self.limit = step, limit


def _run_once(engine, smv: Path, plan, timeout, results, on_progress, memory_limit) -> None:
    """One engine process checking `plan`; results are appended to `results`."""
    with tempfile.TemporaryDirectory(prefix="btmv-") as tmp:
        script = Path(tmp) / "check.cmd"
        write_script(engine, plan, script, smv)
        argv = engine.batch_argv(script, Path(smv))
        stdbuf = shutil.which("stdbuf")
        if stdbuf:
            argv = [stdbuf, "-oL", "-eL"] + argv
        with processes.starting():
            try:
                proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, start_new_session=True,
                                        env=dict(os.environ, TERM="dumb"),
                                        preexec_fn=memory_limiter(memory_limit))
            except OSError as exc:
                raise EngineError(f"cannot run {engine.path}: {exc.strerror}") from None
            processes.started(proc.pid, f"{engine.name} batch run")
        lines: queue.Queue = queue.Queue()
        reader = threading.Thread(target=_read_lines, args=(proc.stdout, lines), daemon=True)
        reader.start()
        try:
            _drive(engine, proc, lines, plan, timeout, results, on_progress, Path(smv))
        finally:
            _kill(proc)
            reader.join(timeout=5)


def _read_lines(stream, q: queue.Queue) -> None:
    try:
        for raw in iter(stream.readline, b""):
            q.put((time.monotonic(), raw.decode("utf-8", "replace").rstrip("\r\n")))
    finally:
        q.put((time.monotonic(), None))


def _kill(proc: subprocess.Popen) -> None:
    """SIGKILL the engine's whole process group (stdbuf, a wrapper script's children)."""
    processes.kill_group(proc.pid)
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:  # pragma: no cover
        pass
    processes.ended(proc.pid)
    if proc.stdout:
        proc.stdout.close()


def _step_name(plan, step) -> str:
    if step == "build":
        return "building the model"
    if step is None:
        return "starting the engine"
    p = plan[step][0]
    return f"checking property {p.name}"


def _drive(engine, proc, lines: queue.Queue, plan, timeout, results, on_progress, smv: Path):
    step: str | int | None = None  # None: banner; 'build'; i: property index
    buf: list[str] = []
    t_step = time.monotonic()

    def finish_step(now: float) -> None:
        text = "\n".join(buf)
        if step == "build":
            err = find_error(text)
            if err:
                raise EngineError(build_error(engine, smv, err), partial=results)
        elif isinstance(step, int):
            p, m, k = plan[step]
            try:
                r = make_result(engine, p, m, k, text, now - t_step)
            except EngineError as exc:
                raise EngineError(f"{engine.name} failed checking property {p.name}: {exc.message}",
                                  partial=results) from None
            results.append(r)
            if on_progress:
                on_progress(r)

    while True:
        limit = start_timeout(timeout) if step is None else timeout
        wait = max(0.0, t_step + limit - time.monotonic())
        try:
            now, line = lines.get(timeout=wait)
        except queue.Empty:
            _kill(proc)
            msg = f"timeout: {engine.name} took longer than {limit:g} s {_step_name(plan, step)}; process killed"
            if isinstance(step, int):
                raise _StepTimeout(msg, step, limit, results) from None
            raise EngineError(msg, partial=results) from None
        if line is None:
            break
        if MARK in line:
            head, _, rest = line.partition(MARK)
            if head.strip():  # a line the engine left unterminated
                buf.append(head)
            line = MARK + rest
            finish_step(now)
            tag = line[len(MARK):].strip()
            if tag == "done":
                return  # every result read: no need to wait for the BDD cleanup
            step = "build" if tag == "build" else int(tag)
            buf = []
            t_step = now
            continue
        buf.append(line)
    # the engine ended before the last step
    rc = proc.wait()
    text = "\n".join(buf)
    what = _step_name(plan, step)
    err = find_error(text)
    if rc < 0:
        sig = signal.Signals(-rc).name if -rc in signal.Signals._value2member_map_ else str(-rc)
        extra = " (out of memory?)" if -rc == signal.SIGKILL else ""
        raise EngineError(f"{engine.name} crashed with signal {sig}{extra} while {what}"
                          + (f": {err}" if err else ""), partial=results)
    if err:
        if step == "build" or step is None:
            raise EngineError(build_error(engine, smv, err), partial=results)
        if is_out_of_memory(err):
            raise EngineError(f"{engine.name} ran out of memory {what}: {err.strip('# ')}",
                              partial=results)
        raise EngineError(f"{engine.name} failed {what}: {err}", partial=results)
    last = next((ln.strip() for ln in reversed(buf) if ln.strip()), "")
    raise EngineError(f"{engine.name} stopped (exit {rc}) while {what}"
                      + (f"; last output: {last[:160]!r}" if last else ", printing nothing"),
                      partial=results)
