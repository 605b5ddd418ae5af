"""Interactive runner: one ``-int`` session (pexpect) that builds the model once and
answers many checks.

    with engine.session("model.smv", method="bdd") as s:
        r1 = s.check(Property("safety", "invariant"))
        r2 = s.check(Property("liveness", "ltl"), timeout=60)

The session runs ``NuSMV -int model.smv`` on a pseudo-terminal with TERM=dumb
(so readline prints no escape codes), waits for the engine's prompt
(``NuSMV > `` / ``nuXmv > ``) after every command, and cuts the output between
prompts into the same sections the batch runner reads: both runners return
identical :class:`PropertyResult` objects (output.make_result). A command that
exceeds its timeout, or an engine that dies, ends the session (the process
group is killed) with an :class:`EngineError` naming the property.
"""
from __future__ import annotations

import copy
import os
import re
import signal
import time
from pathlib import Path
from typing import Callable, Iterable, Sequence

import pexpect

from ..errors import EngineError
from . import processes
from .timeouts import resolve_timeout, start_timeout
from .output import build_error, find_error, is_out_of_memory, make_result, memory_limiter
from .results import Property, PropertyResult

class InteractiveSession:
    def __init__(self, engine, smv: Path, methods: Iterable[str], timeout: float | None = None,
                 method: str = "auto", memory_limit: int | None = None):
        self.engine = engine
        self.memory_limit = memory_limit
        self.method = method  # the default of check()
        self.smv = Path(smv)
        self.methods = set(methods)
        self.timeout = resolve_timeout(timeout)
        self.child: pexpect.spawn | None = None
        self.sent: list[str] = []  # every command sent, in order (tests count the builds)
        self._prompt = re.compile(re.escape(engine.prompt))
        self._built: set[str] = set()
        self._done: dict[str, PropertyResult] = {}

    # --- life cycle -------------------------------------------------------------------------

    def __enter__(self) -> "InteractiveSession":
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def pid(self) -> int | None:
        return self.child.pid if self.child else None

    def start(self) -> None:
        if not self.smv.is_file():
            raise EngineError(f"model file {self.smv} does not exist")
        argv = self.engine.interactive_argv(self.smv)
        env = dict(os.environ, TERM="dumb")
        with processes.starting():
            try:
                self.child = pexpect.spawn(argv[0], argv[1:], env=env, encoding="utf-8",
                                           codec_errors="replace", dimensions=(50, 4000),
                                           maxread=65536, searchwindowsize=4096, echo=False,
                                           preexec_fn=memory_limiter(self.memory_limit))
                self.child.delaybeforesend = None
            except pexpect.ExceptionPexpect as exc:
                raise EngineError(f"cannot run {self.engine.path}: {exc}") from None
            processes.started(self.child.pid, f"{self.engine.name} session")  # pty: own group
        self._expect_prompt(start_timeout(self.timeout), "starting the engine")
        self.build(self.methods)

    def build(self, methods: Iterable[str]) -> None:
        """Build what `methods` need (once: later calls only add what is missing)."""
        want = set(methods) - self._built
        if not want:
            return
        for cmd in self.engine.build_commands(want | self._built):
            if cmd in self.sent:  # e.g. `go` already ran; `go_bmc` then adds the boolean model
                continue
            text = self.command(cmd, "building the model", self.timeout)
            err = find_error(text)
            if err:
                self.kill()
                raise EngineError(build_error(self.engine, self.smv, err))
        self._built |= want

    def close(self, clean: bool = False) -> None:
        """End the session. By default the engine is killed at once (NuSMV spends a long
        time freeing BDDs on `quit`); ``clean=True`` sends `quit` and waits a little."""
        if self.child is None:
            return
        if clean and self.child.isalive():
            try:
                self.child.sendline("quit")
                self.sent.append("quit")
                self.child.expect(pexpect.EOF, timeout=10)
            except (pexpect.TIMEOUT, pexpect.EOF, OSError):
                pass
        self.kill()

    def kill(self) -> None:
        """SIGKILL the engine's process group and reap it."""
        if self.child is None:
            return
        processes.kill_group(self.child.pid)
        try:
            self.child.close(force=True)
        except Exception:  # pragma: no cover - already gone
            pass
        processes.ended(self.child.pid)
        self.child = None

    # --- commands ---------------------------------------------------------------------------

    def command(self, cmd: str, what: str, timeout: float | None,
                partial: list | None = None) -> str:
        """Send one command; return its output (up to the next prompt)."""
        if self.child is None:
            raise EngineError(f"the {self.engine.name} session is closed")
        self.sent.append(cmd)
        self.child.sendline(cmd)
        text = self._expect_prompt(timeout, what, partial)
        lines = text.split("\n")
        if lines and lines[0].strip() == cmd.strip():  # readline's echo of the command
            lines = lines[1:]
        return "\n".join(lines)

    def check(self, prop: Property, method: str | None = None, bound: int | None = None,
              timeout: float | None = None, partial: list | None = None) -> PropertyResult:
        """Check one property by name; returns the same result object as the batch runner."""
        m = self.engine.resolve_method(method or self.method, prop.kind)
        k = self.engine.effective_bound(m, bound)
        if prop.name in self._done:
            # NuSMV keeps a property's status and prints nothing when asked again
            prev = self._done[prop.name]
            if (prev.method, prev.bound) == (m, k):
                return copy.copy(prev)
            raise EngineError(f"property {prop.name} was already checked in this session "
                              f"(method {prev.method}); {self.engine.name} does not check it "
                              "again: use a new session", partial=partial)
        self.build({m})
        cmd = self.engine.check_command(prop, m, k)
        t0 = time.monotonic()
        text = self.command(cmd, f"checking property {prop.name}",
                            self.timeout if timeout is None else timeout, partial)
        seconds = time.monotonic() - t0
        try:
            result = make_result(self.engine, prop, m, k, text, seconds)
            self._done[prop.name] = result
            return result
        except EngineError as exc:
            raise EngineError(f"{self.engine.name} failed checking property {prop.name}: "
                              f"{exc.message}", partial=partial) from None

    def xml_trace(self, number: int, timeout: float | None = None):
        """The engine's trace `number` re-read through its XML dump (`show_traces -p 4`)."""
        import tempfile
        from .trace import parse_xml_trace
        with tempfile.TemporaryDirectory(prefix="btmv-") as tmp:
            out = Path(tmp) / "trace.xml"
            text = self.command(f"show_traces -p 4 -o {out} {int(number)}", "writing a trace",
                                self.timeout if timeout is None else timeout)
            if not out.is_file():
                raise EngineError(f"{self.engine.name} wrote no XML trace {number}: "
                                  f"{find_error(text) or text.strip()[:160]}")
            return parse_xml_trace(out.read_text())

    def _expect_prompt(self, timeout: float | None, what: str, partial: list | None = None) -> str:
        assert self.child is not None
        try:
            self.child.expect(self._prompt, timeout=timeout if timeout is not None else None)
        except pexpect.TIMEOUT:
            self.kill()
            raise EngineError(f"timeout: {self.engine.name} took longer than {timeout:g} s "
                              f"{what}; process killed", partial=partial) from None
        except pexpect.EOF:
            text = _clean(self.child.before or "")
            child = self.child
            processes.kill_group(child.pid)  # what the engine left behind
            try:
                child.close(force=True)
            except Exception:  # pragma: no cover
                pass
            processes.ended(child.pid)
            sig, status = child.signalstatus, child.exitstatus
            self.child = None
            err = find_error(text)
            if sig is not None:
                name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else sig
                extra = " (out of memory?)" if sig == signal.SIGKILL else ""
                msg = f"{self.engine.name} crashed with signal {name}{extra} while {what}"
            elif is_out_of_memory(err):
                msg = f"{self.engine.name} ran out of memory while {what}"
                err = err.strip("# ")
            else:
                msg = f"{self.engine.name} exited (status {status}) while {what}"
            raise EngineError(msg + (f": {err}" if err else ""), partial=partial) from None
        return _clean(self.child.before or "")


def _clean(text: str) -> str:
    return text.replace("\r\n", "\n").replace("\r", "")


def run_interactive(engine, smv: Path, props: Sequence[Property], method: str = "auto",
                    bound: int | None = None, timeout: float | None = None,
                    on_progress: Callable[[PropertyResult], None] | None = None,
                    memory_limit: int | None = None) -> list[PropertyResult]:
    """All `props` through one interactive session (the model is built once)."""
    methods = {engine.resolve_method(method, p.kind) for p in props}
    results: list[PropertyResult] = []
    session = InteractiveSession(engine, smv, methods, timeout=timeout, method=method,
                                 memory_limit=memory_limit)
    try:
        session.start()
        for p in props:
            r = session.check(p, method, bound, partial=results)
            results.append(r)
            if on_progress:
                on_progress(r)
    except EngineError as exc:
        exc.partial = list(results)
        raise
    finally:
        session.close()
    return results
