"""The one place a campaign job calls the verification pipeline.

`check_spec` is `btm-verify check FILE --spec NAME --engine E --method M` as a
function, through the public API (`btm_verify.api.check`: load, remove
monitors, build the automata, lower, run the engine, and replay every
counterexample through the interpreter). The engine is chosen as `check`
chooses it (`engines.abc.choose_engine`: `portfolio`, `abc`, ABC's own methods
such as `pdr` or `kind`, else discovery). It returns plain, picklable data;
errors are raised as BtmError / EngineError / InternalError, as the CLI would
report them.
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

    eng = _engine(engine, method, timeout)
    done = api.check(path, specs=[spec], without_monitors=list(without), encoding=encoding,
                     translator=translator, engine=eng, method=method, bound=bound,
                     timeout=timeout)
    # the model's lemmas are reported before the spec (lemmas.py): take the spec's own report
    mine = [r for r in done.reports if r.result.name == spec]
    if not mine:
        raise done.fault
    res, trace = mine[0].result, mine[0].trace
    return Outcome(
        kind=res.kind, verdict=res.verdict, method=res.method,
        engine=f"{done.engine.name} {done.engine.version}", seconds=res.seconds, bound=res.bound,
        message=res.message, trace=trace.to_dict() if trace is not None else None,
        ticks=len(trace.ticks) if trace is not None else None,
        lasso=trace is not None and trace.loop_start is not None)


_ENGINES: dict = {}  # (engine, method) -> Engine: probed once per worker process


def _engine(engine, method, timeout=None):
    from ..engines.abc import choose_engine

    if (engine, method) not in _ENGINES:
        _ENGINES[engine, method] = choose_engine(engine, method, timeout=timeout)
    return _ENGINES[engine, method]


def engine_identity(engine=None, method="auto") -> str:
    """'nusmv 2.5.4' for the engine `engine` and `method` choose here (part of every cache key)."""
    from ..engines.abc import choose_engine

    eng = choose_engine(engine, method)
    return f"{eng.name} {eng.version}"
