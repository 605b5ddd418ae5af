"""The one place a campaign job calls the verification pipeline.

`check_spec` is `btm-verify check FILE --spec NAME` as a function, through the
public API (`btm_verify.api.check`: load, remove monitors, build the automata,
lower, run the engine, and replay every counterexample through the
interpreter). It returns plain, picklable data; errors are raised as
BtmError / EngineError / InternalError, as the CLI would report them.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Outcome:
    kind: str
    verdict: str
    method: str
    engine: str  # 'nusmv 2.5.4'
    seconds: float
    bound: int | None
    message: str
    trace: dict | None
    ticks: int | None
    lasso: bool


def check_spec(path: str, spec: str, without=(), encoding="dfa", engine=None, method="auto",
               bound=None, timeout=None, translator="builtin") -> Outcome:
    """Check one spec of the model at `path` (see the module docstring)."""
    from .. import api

    done = api.check(path, specs=[spec], without_monitors=list(without), encoding=encoding,
                     translator=translator, engine=engine, method=method, bound=bound,
                     timeout=timeout)
    if not done.reports:
        raise done.fault
    res, trace = done.reports[0].result, done.reports[0].trace
    return Outcome(
        kind=res.kind, verdict=res.verdict, method=res.method,
        engine=f"{done.engine.name} {done.engine.version}", seconds=res.seconds, bound=res.bound,
        message=res.message, trace=trace.to_dict() if trace is not None else None,
        ticks=len(trace.ticks) if trace is not None else None,
        lasso=trace is not None and trace.loop_start is not None)


def engine_identity(engine=None) -> str:
    """'nusmv 2.5.4' for the engine `engine` names here (part of every cache key)."""
    from ..engines import find_engine

    eng = find_engine(engine)
    return f"{eng.name} {eng.version}"
