"""The engine layer: find a model checker, run checks (batch or interactive), read traces.

    from btm_verify.engines import find_engine, Property
    eng = find_engine()                       # EngineError with the install hint if none
    results = eng.check("model.smv", [Property("safety", "invariant")], method="auto")

Nothing here knows Behavior Trees: input is a .smv file and property names.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Sequence

from ..errors import EngineError
from .base import DEFAULT_BOUND, Engine
from .discovery import candidates, engine_order, find_engine
from .nusmv import NuSMV
from .nuxmv import NuXmv
from .results import KINDS, METHODS, Property, PropertyResult, Trace
from .trace import parse_text_trace, parse_xml_trace

__all__ = [
    "DEFAULT_BOUND", "Engine", "EngineError", "KINDS", "METHODS", "NuSMV", "NuXmv",
    "Property", "PropertyResult", "Trace", "candidates", "engine_order", "find_engine",
    "parse_text_trace", "parse_xml_trace", "run_checks",
]


def run_checks(smv_path: str | Path, properties: Sequence[Property | tuple[str, str]],
               engine: str | Path | Engine | None = None, method: str = "auto",
               bound: int | None = None, timeout: float | None = None,
               interactive: bool = False,
               on_progress: Callable[[PropertyResult], None] | None = None,
               memory_limit: int | None = None) -> list[PropertyResult]:
    """The CLI's entry point: find the engine (`engine` = path, 'nusmv'/'nuxmv', an
    Engine, or None for discovery) and check `properties` of `smv_path` by name."""
    eng = engine if isinstance(engine, Engine) else find_engine(engine)
    return eng.check(smv_path, properties, method=method, bound=bound, timeout=timeout,
                     interactive=interactive, on_progress=on_progress,
                     memory_limit=memory_limit)
