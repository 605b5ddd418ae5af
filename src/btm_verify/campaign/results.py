"""What a job hands back: plain, picklable, JSON-able data (no engine objects).

verdict: 'holds' | 'violated' | 'unknown' (a bounded method found no
counterexample up to `bound`, or an engine gave up within a time budget) |
'timeout' (an engine step hit the job's timeout) | 'error' (bad input, engine
fault, or a worker lost too often).
Only 'holds', 'violated' and the 'unknown' of a BMC bound are cached.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

CACHEABLE = ("holds", "violated", "unknown")


def cacheable(result) -> bool:
    """A verdict that a rerun would give again: holds, violated, or unknown up to a
    BMC bound (not the unknown of a time budget, e.g. the portfolio's ABC side)."""
    return result.verdict in ("holds", "violated") or (result.verdict == "unknown" and result.bound is not None)
#: the verdict order of the exit code: any violated -> 1, else any of these -> 2, else 0
FAULTS = ("unknown", "timeout", "error")


@dataclass
class JobResult:
    index: int
    key: str
    verdict: str
    kind: str = ""             # the spec's kind: invariant | ltl | ctl
    method: str = ""           # the method the engine used, e.g. 'bdd, as CTL'
    engine: str = ""           # 'nusmv 2.5.4'
    seconds: float = 0.0       # engine time of the check
    wall: float = 0.0          # the whole job on its worker (load, lower, engine, trace)
    cpu: float = 0.0           # CPU seconds of the job: its thread + the engine processes it ran
    bound: int | None = None
    message: str = ""
    trace: dict | None = None  # the confirmed tick trace of a counterexample (Trace.to_dict)
    ticks: int | None = None
    lasso: bool = False
    worker: str = ""           # where it ran (host:port of the Dask worker)
    cached: bool = False       # taken from the cache, not run
    dimensions: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "JobResult":
        known = {k: v for k, v in data.items() if k in cls.__dataclass_fields__}
        return cls(**known)

    @property
    def shown_verdict(self) -> str:
        if self.verdict == "unknown" and self.bound:
            return f"unknown (no cex <= {self.bound})"
        return self.verdict

    @property
    def where(self) -> str:
        """'1 tick', '7 ticks, lasso' or '' for the summary table."""
        if self.ticks is None:
            return ""
        return f"{self.ticks} tick{'s' if self.ticks != 1 else ''}" + (", lasso" if self.lasso else "")


def exit_code(results) -> int:
    """0 every spec holds, 1 some spec is violated, 2 otherwise (unknown, timeout, error)."""
    verdicts = {r.verdict for r in results}
    if "violated" in verdicts:
        return 1
    return 2 if verdicts & set(FAULTS) else 0
