"""Find a model checker: an explicit path, else the candidates in `BTM_VERIFY_ENGINE` order.

- ``find_engine("/opt/nuXmv/bin/nuXmv")``: that binary, whatever the order says;
  which engine it is comes from its banner.
- ``find_engine()``: the candidates named in ``BTM_VERIFY_ENGINE`` (comma
  separated, default ``nuxmv,nusmv``): nuXmv from ``$NUXMV`` or PATH; NuSMV
  from PATH or the cache build of ``btm-verify engine install``.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import EngineError
from .base import Engine, probe_binary, start_timeout
from .abc import ABC
from .nusmv import NuSMV
from .nuxmv import NuXmv

ENGINES: dict[str, type[Engine]] = {"nuxmv": NuXmv, "nusmv": NuSMV, "abc": ABC}
DEFAULT_ORDER = ("nuxmv", "nusmv", "abc")  # ABC (invariants, G F p) only when neither is found
ORDER_ENV = "BTM_VERIFY_ENGINE"

MISSING_HINT = ("run `btm-verify engine install` to build NuSMV 2.5.4, or install nuXmv "
                "and set NUXMV=/path/to/nuXmv (and BTM_VERIFY_ENGINE=nuxmv)")


def engine_order() -> list[str]:
    """Engine names to try, from ``BTM_VERIFY_ENGINE`` (e.g. ``nuxmv,nusmv``)."""
    raw = os.environ.get(ORDER_ENV, "").strip()
    if not raw:
        return list(DEFAULT_ORDER)
    names = [n.strip().lower() for n in raw.split(",") if n.strip()]
    bad = [n for n in names if n not in ENGINES]
    if bad:
        raise EngineError(f"{ORDER_ENV}={raw!r} names unknown engine(s) {', '.join(bad)}",
                          hint="known: " + ", ".join(ENGINES))
    return names


@dataclass
class Candidate:
    """One place an engine could be, and what probing it found (for `engine status`)."""

    name: str
    path: Path | None
    engine: Engine | None = None
    problem: str = ""
    sources: list[str] = field(default_factory=list)


def candidates(timeout: float | None = None) -> list[Candidate]:
    """Every candidate in order, probed (unusable ones carry a `problem`); each probe
    takes at most `base.start_timeout(timeout)` seconds."""
    out: list[Candidate] = []
    for name in engine_order():
        out += candidates_for(name, timeout) or [Candidate(name, None, problem="not found")]
    return out


def probe_path(path: str | os.PathLike, timeout: float | None = None) -> Engine:
    """The engine at an explicit path; its kind is read from the banner of one probe."""
    p = Path(path).expanduser()
    if p.is_dir():
        for cls in ENGINES.values():
            for b in cls.binary_names:
                if (p / b).is_file():
                    return probe_path(p / b, timeout)
    if not p.is_file():
        raise EngineError(f"engine {path} does not exist", hint=MISSING_HINT)
    if not os.access(p, os.X_OK):
        raise EngineError(f"engine {path} is not executable")
    banner, commands = probe_binary(str(p.resolve()), start_timeout(timeout))  # EngineError on a hang
    for cls in ENGINES.values():
        engine = cls.from_banner(p, banner, commands)
        if engine is not None:
            return engine
    if ABC.looks_like(banner):  # ABC has no -int: its usage text answered the probe
        return ABC.probe(p, timeout)
    raise EngineError(f"{path} is neither NuSMV nor nuXmv (its banner names neither)")


def find_engine(explicit: str | os.PathLike | None = None, timeout: float | None = None) -> Engine:
    """The engine to use: `explicit` (a path, or an engine name) wins, else the first
    working candidate. Raises :class:`EngineError` with the install hint. `timeout`: the
    step timeout, which also caps each probe (see `base.start_timeout`)."""
    if explicit:
        key = str(explicit).lower()
        if key in ENGINES and not Path(explicit).exists():
            for c in candidates_for(key, timeout):
                if c.engine:
                    return c.engine
            raise EngineError(f"no {key} engine found", hint=MISSING_HINT)
        return probe_path(explicit, timeout)
    for c in candidates(timeout):
        if c.engine:
            return c.engine
    raise EngineError("no model checker found", hint=MISSING_HINT)


def candidates_for(name: str, timeout: float | None = None) -> list[Candidate]:
    cls = ENGINES[name]
    out = []
    for p in cls.default_paths():
        try:
            out.append(Candidate(name, p, cls.probe(p, timeout)))
        except EngineError as exc:
            out.append(Candidate(name, p, problem=exc.message))
    return out
