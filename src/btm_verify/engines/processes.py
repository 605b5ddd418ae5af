"""Engine child processes, and what a signal does to them.

Every engine process (probe, batch run, interactive session) is started in a
process group of its own (``start_new_session``), so that a Ctrl-C typed at the
terminal reaches btm-verify only, and btm-verify decides what to stop. The
runners register each group here while it runs (`started` / `ended`), and
start it inside `starting()`, so that no signal falls between the start and
the registration.

The command line wraps a command in `unwind_on_signals()`: SIGINT, SIGTERM and
SIGHUP then raise :class:`Interrupted` in the main thread, so every ``finally``
and ``with`` on the way up runs: the runner kills its engine's process group
(SIGKILL) and temporary directories are removed. `interrupted()` then kills any
group still registered (a signal that arrived between starting a process and
entering its ``try``) and gives the exit status, 128 + the signal number (130
for SIGINT, 143 for SIGTERM, 129 for SIGHUP), what a shell reports for a
process the signal ended. Further signals during that cleanup are ignored.
"""
from __future__ import annotations

import os
import signal
import sys
import threading
from contextlib import contextmanager

#: the signals that stop a command (Ctrl-C, `kill` / `timeout` / CI cancel, closed terminal)
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)

_live: dict[int, str] = {}  # process group id -> what runs in it
_owner: dict[int, int] = {}  # process group id -> ident of the thread that started it
_lock = threading.Lock()
_deferred: list[int] = []  # > 0 entries: inside `starting()`, signals wait
_pending: list[int] = []  # a stop signal that arrived inside `starting()`


class Interrupted(KeyboardInterrupt):
    """A stop signal arrived; `signum` says which (SIGINT too, hence a KeyboardInterrupt)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def started(pgid: int, what: str = "engine") -> None:
    """Record an engine process group (its leader's pid) until `ended`."""
    with _lock:
        _live[pgid] = what
        _owner[pgid] = threading.get_ident()


def ended(pgid: int) -> None:
    with _lock:
        _live.pop(pgid, None)
        _owner.pop(pgid, None)


def groups_of(thread_ident: int) -> list[int]:
    """The registered groups a thread started (the portfolio kills its losing side's)."""
    with _lock:
        return [g for g, t in _owner.items() if t == thread_ident]


def live() -> dict[int, str]:
    """The registered process groups (tests and `kill_all`)."""
    with _lock:
        return dict(_live)


@contextmanager
def starting():
    """Start a process and register it in here: a stop signal that arrives inside
    waits until the block is done (so the new group is registered and gets killed).
    Signals are handled in the main thread only, so only there is anything deferred."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _deferred.append(1)
    try:
        yield
    finally:
        _deferred.pop()
        if not _deferred and _pending:
            raise Interrupted(_pending.pop())


def kill_group(pgid: int) -> None:
    """SIGKILL the process group `pgid` (gone already: nothing to do)."""
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def kill_all() -> None:
    """SIGKILL every registered process group."""
    for pgid in live():
        kill_group(pgid)
        ended(pgid)


@contextmanager
def unwind_on_signals(signals=STOP_SIGNALS):
    """Within the block, the first stop signal raises :class:`Interrupted` (later ones are
    ignored while the stack unwinds). Signals already ignored stay ignored. Only in the
    main thread; elsewhere a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    fired: list[int] = []

    def handler(signum, _frame):
        if fired:
            return
        fired.append(signum)
        if _deferred:  # a process is being started: `starting()` raises when it is registered
            _pending.append(signum)
            return
        raise Interrupted(signum)

    # a signal ignored by whoever started us stays ignored (`nohup` ignores SIGHUP; a
    # shell's background job, SIGINT)
    previous = {s: signal.signal(s, handler) for s in signals
                if signal.getsignal(s) is not signal.SIG_IGN}
    try:
        yield
    except BaseException as exc:
        if fired and not isinstance(exc, Interrupted):
            # a cleanup on the way up failed (e.g. writing to the terminal SIGHUP closed):
            # the stop signal is still why the command ends
            raise Interrupted(fired[0]) from exc
        raise
    finally:
        if fired:  # the stack has unwound: kill what a `finally` could not reach
            kill_all()
        _pending.clear()
        for s, h in previous.items():
            signal.signal(s, h)


def interrupted(exc: BaseException) -> int:
    """After :class:`Interrupted` (or a plain KeyboardInterrupt) reached the top: kill what
    is left, say so on stderr, and return the exit status 128 + signal number."""
    signum = getattr(exc, "signum", signal.SIGINT)
    kill_all()
    try:
        print(f"btm-verify: stopped by {signal.Signals(signum).name}; engine processes "
              "killed, temporary files removed", file=sys.stderr)
    except (OSError, ValueError):  # the terminal is gone (SIGHUP)
        pass
    return 128 + int(signum)
