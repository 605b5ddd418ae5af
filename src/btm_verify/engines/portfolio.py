"""The portfolio: a BDD engine and ABC race on each property; the first verdict wins.

`Portfolio(bdd_engine, abc)` is an Engine that takes the same AIGER problem as
ABC (which also carries the .smv path, `problem.smv_path`). For each property
both sides start at once, each in a thread of its own that runs its engine
in a process group of its own: the BDD engine with `bdd`, ABC with its best
method for the kind (`ABC.auto_method`: `kind` for invariants, `bmc-pdr` on
the liveness-to-safety product of `G F p`). The first *verdict* (holds or
violated) wins; an `unknown` or a fault on one side leaves the race to the
other. The losing side's process groups are killed (SIGKILL) and its thread
joined before the next property starts, so no process and no temporary file
outlives the race. The result's `engine` is the winner and its `method` reads
e.g. ``kind (abc won)`` or ``bdd (nusmv won)``.

ABC finds liveness counterexamples (lassos) in seconds but proves no drone
liveness, so on `G F p` its side stops after `LIVENESS_BUDGET` seconds (an
`unknown` that leaves the core to the BDD engine). Properties ABC cannot encode
(CTL other than AG AF p, LTL other than G F p) go to the BDD engine alone.

On a single core (`cores()`: the CPU affinity, capped by `BTM_VERIFY_JOB_CORES`,
which a campaign's LocalCluster sets to its workers' share) the portfolio does
not race but runs the two in turn: ABC first, for at most `SEQUENTIAL_BUDGET`
seconds of its kind (and half the step's limit), then the BDD engine for what is
left of the limit if ABC gave no verdict.

`auto_engine()` is what `check --method auto` uses: the portfolio when a BDD
engine and ABC are both found and there are 2+ cores, else the one engine found.
"""
from __future__ import annotations

import os
import queue
import threading
import time
from dataclasses import replace
from typing import ClassVar, Sequence

from ..errors import EngineError
from . import processes
from .base import Engine, resolve_timeout
from .results import Property, PropertyResult


#: seconds ABC may spend on a liveness property (G F p, AG AF p) in a race
LIVENESS_BUDGET = 60.0
#: on one core, seconds ABC goes first with (invariants: k-induction; liveness: lassos;
#: 15 s left the 9-tick lasso of sparse 45x45 without the collision monitor, 4.9 s of
#: bmc3 alone, to NuSMV's BDDs for more than 10 minutes)
SEQUENTIAL_BUDGET = {"invariant": 120.0, "liveness": 30.0}
#: the cores one job may use (a campaign worker's share of its machine)
JOB_CORES_ENV = "BTM_VERIFY_JOB_CORES"


def cores() -> int:
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover (not Linux)
        n = os.cpu_count() or 1
    share = os.environ.get(JOB_CORES_ENV, "")
    return max(1, min(n, int(share))) if share.isdigit() else n


class Portfolio(Engine):
    name = "portfolio"
    input_format: ClassVar[str] = "aiger"

    def __init__(self, bdd: Engine, abc: Engine):
        super().__init__(abc.path, f"{bdd.name} {bdd.version} + abc {abc.version}",
                         frozenset(bdd.capabilities | abc.capabilities))
        self.bdd, self.abc = bdd, abc

    def resolve_method(self, method: str, kind: str) -> str:
        return "auto"

    def check(self, problem, properties: Sequence[Property], method: str = "auto",
              bound: int | None = None, timeout: float | None = None,
              interactive: bool = False, on_progress=None,
              memory_limit: int | None = None) -> list[PropertyResult]:
        limit = resolve_timeout(timeout)
        results: list[PropertyResult] = []
        for prop in properties:
            prop = prop if isinstance(prop, Property) else Property(*prop)
            try:
                if not problem.supports(prop.name):
                    r = self.bdd.check(problem.smv_path, [prop], method="auto", timeout=limit,
                                       memory_limit=memory_limit)[0]
                elif cores() < 2:
                    r = self.in_turn(problem, prop, limit, memory_limit)
                else:
                    r = self.race(problem, prop, limit, memory_limit)
            except EngineError as exc:
                raise EngineError(exc.message, partial=results, hint=exc.hint) from None
            results.append(r)
            if on_progress:
                on_progress(r)
        return results

    def abc_within(self, problem, prop: Property, budget: float, timeout: float,
                   memory_limit: int | None) -> PropertyResult:
        """ABC's best method on `prop` for at most `budget` seconds: running out of a
        budget shorter than the step's `timeout` is `unknown`, not a timeout."""
        method = self.abc.auto_method(prop.kind)
        try:
            return self.abc.check_one(problem, prop, method, self.abc.effective_bound(method, None),
                                      budget, memory_limit)
        except EngineError as exc:
            if budget < timeout and exc.message.startswith("timeout:"):  # its budget, not the step's
                return PropertyResult(name=prop.name, kind=prop.kind, verdict="unknown",
                                      engine=self.abc.name, method=method, seconds=budget,
                                      message=f"no verdict within ABC's {budget:g} s budget")
            raise

    def bdd_side(self, problem, prop: Property, timeout: float, memory_limit: int | None) -> PropertyResult:
        return self.bdd.check(problem.smv_path, [prop], method="bdd", timeout=timeout,
                              memory_limit=memory_limit)[0]

    def in_turn(self, problem, prop: Property, timeout: float, memory_limit: int | None) -> PropertyResult:
        """One core: ABC within its sequential budget, then (no verdict) the BDD engine
        for the rest of `timeout`."""
        budget = min(SEQUENTIAL_BUDGET["invariant" if prop.kind == "invariant" else "liveness"], timeout / 2)
        started = time.monotonic()
        try:
            first = self.abc_within(problem, prop, budget, timeout, memory_limit)
            if first.verdict in ("holds", "violated"):
                return replace(first, method=f"{first.method} (abc, in turn)")
        except EngineError:  # ABC's fault leaves the property to the BDD engine
            pass
        res = self.bdd_side(problem, prop, max(1.0, timeout - (time.monotonic() - started)), memory_limit)
        return replace(res, method=f"{res.method} ({res.engine}, in turn)")

    def race(self, problem, prop: Property, timeout: float, memory_limit: int | None) -> PropertyResult:
        """Both engines on `prop`; the first verdict, the loser killed."""
        done: queue.Queue = queue.Queue()
        budget = timeout if prop.kind == "invariant" else min(timeout, LIVENESS_BUDGET)
        sides = {
            "bdd": lambda: self.bdd_side(problem, prop, timeout, memory_limit),
            "abc": lambda: self.abc_within(problem, prop, budget, timeout, memory_limit),
        }
        if prop.kind != "invariant":
            problem.write(prop.name, os.devnull)  # build the liveness product before the race
        threads = {}
        for side, fn in sides.items():
            t = threading.Thread(target=_run_side, args=(side, fn, done), daemon=True)
            threads[side] = t
            t.start()
        winner, faults, unknown = None, {}, None
        try:
            for _ in sides:
                side, res, exc = done.get()
                if exc is not None:
                    faults[side] = exc
                elif res.verdict == "unknown":
                    unknown = unknown or res
                else:
                    winner = res
                    break
        finally:
            for side, t in threads.items():
                _stop(t)
        if winner is None:  # the BDD engine's fault (a timeout) says more than ABC's budget ran out
            if "bdd" in faults or unknown is None:
                raise faults.get("bdd") or faults["abc"]
            return unknown
        return replace(winner, method=f"{winner.method} ({winner.engine} won)")


def auto_engine(timeout: float | None = None) -> Engine:
    """`--method auto`: the first engine found (`find_engine`), raced against ABC in a
    Portfolio when it is a BDD engine, ABC is found too and there are 2+ cores."""
    from .abc import ABC, find_abc
    from .discovery import find_engine

    engine = find_engine(None, timeout=timeout)
    if isinstance(engine, ABC) or cores() < 2:
        return engine
    try:
        abc = find_abc(None, timeout)
    except EngineError:  # no ABC: the BDD engine alone
        return engine
    return Portfolio(engine, abc)


def _run_side(side: str, fn, done: queue.Queue) -> None:
    try:
        done.put((side, fn(), None))
    except EngineError as exc:
        done.put((side, None, exc))
    except Exception as exc:  # a bug on one side must not hang the race
        done.put((side, None, EngineError(f"{side} side failed: {exc}")))


def _stop(t: threading.Thread) -> None:
    """Kill the thread's engine process groups until the thread has returned."""
    while t.is_alive():
        for g in processes.groups_of(t.ident):
            processes.kill_group(g)
        t.join(0.05)
