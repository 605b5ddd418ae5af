"""The live progress of a campaign: jobs done / running / queued, and each
verdict as it lands.

On a terminal a status line (rich Live) stays at the bottom and one line per
finished job is printed above it; otherwise (a pipe, a CI log) only the plain
per-job lines are printed. `started` may be called from Dask's event thread.
"""
from __future__ import annotations

import threading
import time

from rich.live import Live
from rich.text import Text

STYLE = {"holds": "green", "violated": "bold red", "unknown": "yellow", "timeout": "yellow",
         "error": "bold yellow"}


class Progress:
    def __init__(self, jobs, console, live: bool | None = None):
        self.console = console
        self.total = len(jobs)
        self.jobs = {j.index: j for j in jobs}
        self.running: dict[int, str] = {}   # job index -> worker
        self.done: set[int] = set()
        self.starts: dict[int, int] = {}    # job index -> times started
        self.since = time.monotonic()
        self._lock = threading.Lock()
        self._live = Live(self, console=console, transient=True, refresh_per_second=4) \
            if (console.is_terminal if live is None else live) else None

    def __enter__(self):
        if self._live is not None:
            self._live.start()
        return self

    def __exit__(self, *exc):
        if self._live is not None:
            self._live.stop()

    def counts(self) -> tuple[int, int, int]:
        with self._lock:
            done, running = len(self.done), len(self.running)
        return done, running, self.total - done - running

    def started(self, index: int, worker: str) -> None:
        with self._lock:
            if index in self.done:
                return
            self.starts[index] = self.starts.get(index, 0) + 1
            again = self.starts[index] > 1
            self.running[index] = worker
        if again:
            self._print(Text(f"rerun: {self.jobs[index].label} on {worker} (its worker was lost)",
                             style="yellow"))

    def landed(self, job, result) -> None:
        with self._lock:
            self.running.pop(job.index, None)
            self.done.add(job.index)
            n = len(self.done)
        line = Text(f"[{n}/{self.total}] {job.label}: ")
        line.append(result.shown_verdict, style=STYLE.get(result.verdict, ""))
        how = "cached" if result.cached else f"{result.wall:.1f} s on {result.worker.removeprefix('tcp://')}"
        line.append(f"  ({how})", style="dim")
        if result.verdict in ("error", "timeout") and result.message:
            line.append(f"\n    {result.message}", style="dim")
        self._print(line)

    def note(self, text: str) -> None:
        """A line about the campaign itself (e.g. waiting for workers)."""
        self._print(Text(text, style="dim"))

    def _print(self, text: Text) -> None:
        self.console.print(text, soft_wrap=True)

    def __rich__(self):
        done, running, queued = self.counts()
        return Text(f"{done}/{self.total} done · {running} running · {queued} queued · "
                    f"{time.monotonic() - self.since:.0f} s", style="bold")
