"""Read what the engine printed for one step (a build or one check), batch and interactive alike.

The runners cut the engine's output into sections, one per command, and hand
each section here; this module is the only place that knows the verdict and
error texts of NuSMV 2.5.4 and nuXmv.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..errors import EngineError
from .results import Trace
from .trace import parse_text_trace

# `file m.smv: line 4: at token ";": syntax error` (NuSMV 2.5.4)
# `"m.smv", line 4: ...` (nuXmv and some NuSMV messages)
_LOC = re.compile(r'(?:file\s+(?P<f1>[^\s:]+):\s*line\s+(?P<l1>\d+)'
                  r'|"(?P<f2>[^"]+)",\s*line\s+(?P<l2>\d+))')

#: engine error texts worth recognising (first match wins; each names the cause)
ERROR_PATTERNS: tuple[tuple[str, str], ...] = (
    (r"(?i)out of memory|memory exhausted|std::bad_alloc|Unable to allocate", "out of memory"),
    (r"syntax error", "syntax error"),
    (r"illegal operand types", "type error"),
    (r"not well typed", "type error"),
    (r"Type System Violation detected", "type error"),
    (r"Nested next operator", "nested next operator"),
    (r"The boolean model must be built before", "the boolean model was not built"),
    (r"A model must be built before", "the model was not built"),
    (r"No property named", "no such property"),
    (r"is undefined", "undefined symbol"),
    (r"multiply defined", "symbol defined twice"),
    (r"circular (?:dependency|definition)", "circular definition"),
    (r"Case conditions are not exhaustive", "case conditions are not exhaustive"),
    (r"cannot open (?:input )?file|No such file or directory", "cannot open the model"),
    (r"^ERROR|^Error|\bERROR:", "engine error"),
)

_VERDICT = re.compile(r"^-- (specification|invariant)\b(?P<formula>.*?)\bis (?P<v>true|false)\s*$",
                      re.M | re.S)
_CANNOT_PROVE = re.compile(r"^-- cannot prove the .* is true or false", re.M)
_NO_CEX = re.compile(r"^-- no counterexample found with bound (\d+)", re.M)
_NO_PROOF = re.compile(r"^-- no proof or counterexample found with bound (\d+)", re.M)
_SPURIOUS = re.compile(r"Trace could not be completed|Counterexample is SPURIOUS|spurious", re.I)


@dataclass
class CheckOutcome:
    verdict: str  # 'holds' | 'violated' | 'unknown'
    trace: Trace | None
    message: str
    bound: int | None = None


def find_error(text: str) -> str | None:
    """A one-line description of an engine error in `text`, or None.

    Keeps the engine's own words and its `file: line N` location.
    """
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for pattern, _kind in ERROR_PATTERNS:
        rx = re.compile(pattern, re.M)
        for i, line in enumerate(lines):
            if rx.search(line):
                return _with_location(line, lines, i)
    return None


def _with_location(line: str, lines: list[str], i: int) -> str:
    msg = re.sub(r"^TYPE ERROR\s+", "type error: ", line)
    if _LOC.search(msg):
        return msg
    # the location is often on a neighbouring line (NuSMV prints the type error first)
    for j in (i - 1, i - 2, i + 1):
        if 0 <= j < len(lines):
            m = _LOC.search(lines[j])
            if m:
                return f"{lines[j]} -- {msg}" if lines[j] != msg else msg
    return msg


def error_location(message: str) -> tuple[str, int] | None:
    """(file, line) named in an engine error message, if any."""
    m = _LOC.search(message)
    if not m:
        return None
    return (m.group("f1") or m.group("f2"), int(m.group("l1") or m.group("l2")))


def parse_check(text: str, kind: str, method: str, bound: int | None) -> CheckOutcome:
    """The verdict (and counterexample) in the output of one check command.

    Raises :class:`EngineError` when the output holds an engine error or no verdict.
    """
    err = find_error(text)
    verdicts = list(_VERDICT.finditer(text))
    if err and not verdicts:
        raise EngineError(err)
    if _CANNOT_PROVE.search(text) and not verdicts:
        # 1-step induction failed: the printed trace is not a counterexample
        return CheckOutcome("unknown", None, _CANNOT_PROVE.search(text).group(0)[3:], bound)
    if verdicts:
        m = verdicts[-1]  # nuXmv may print spurious attempts before the real verdict
        line = " ".join(m.group(0).split())[3:]
        if m.group("v") == "true":
            return CheckOutcome("holds", None, line, None)
        rest = text[m.end():]
        trace = None
        # a trace the engine could not complete (nuXmv's abstraction engines) is no
        # counterexample: keep the verdict, drop the trace
        if "-> State:" in rest and not _SPURIOUS.search(rest):
            trace = parse_text_trace(rest)
            if kind == "ltl" and method == "bdd" and trace.loop_start is None:
                # the BDD LTL algorithm only ever finds fair lassos: the loop was cut off
                raise EngineError("cannot read the engine's trace: an LTL counterexample without "
                                  "its loop (the output was cut)")
        return CheckOutcome("violated", trace, line, None)
    bounds = [int(b) for b in _NO_CEX.findall(text)] + [int(b) for b in _NO_PROOF.findall(text)]
    if bounds:
        k = max(bounds)
        return CheckOutcome("unknown", None, f"no counterexample found with bound {k}", k)
    last = next((ln.strip() for ln in reversed(text.splitlines()) if ln.strip()), "")
    raise EngineError("no verdict in the engine's output"
                      + (f" (last line: {last[:160]!r})" if last else " (it printed nothing)"))


def make_result(engine, prop, method: str, bound: int | None, text: str, seconds: float):
    """One :class:`PropertyResult` from the output of one check (shared by both runners)."""
    from .results import PropertyResult
    out = parse_check(text, prop.kind, method, bound)
    return PropertyResult(name=prop.name, kind=prop.kind, verdict=out.verdict, engine=engine.name,
                          method=method, seconds=round(seconds, 4),
                          bound=out.bound if out.bound is not None else bound,
                          trace=out.trace, message=out.message)


def is_out_of_memory(err: str | None) -> bool:
    return bool(err) and bool(re.search(r"(?i)out of memory|memory exhausted|bad_alloc|"
                                        r"unable to allocate", err))


def build_error(engine, smv, err: str) -> str:
    """The one-line message for an error while the engine reads/builds the model."""
    if is_out_of_memory(err):
        return f"{engine.name} ran out of memory building the model {smv}: {err.strip('# ')}"
    return f"{engine.name} rejected {smv}: {err}"


def memory_limiter(memory_limit_mb: int | None):
    """A preexec function that caps the engine's address space (None: no cap)."""
    if not memory_limit_mb:
        return None
    import resource
    limit = int(memory_limit_mb) * 1024 * 1024

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return apply
