"""Engine timeouts: one number per engine step, checked, with a default the user can see.

A *step* is the model build or one check; each gets the whole timeout on its
own. Without one, `default_timeout()` applies: DEFAULT_TIMEOUT (one hour), or
``$BTM_VERIFY_TIMEOUT``. Starting an engine (the `help` probe, the first prompt)
gets at most START_TIMEOUT, less if the step timeout is less. A timeout is a
positive finite number of seconds: 0, negative numbers, nan and inf are refused.
"""
from __future__ import annotations

import math
import os

from ..errors import BtmError

#: seconds each engine step (the model build, every single check) may take when the
#: caller gives no timeout; `BTM_VERIFY_TIMEOUT` changes it, `--timeout` overrides it
DEFAULT_TIMEOUT = 3600.0
TIMEOUT_ENV = "BTM_VERIFY_TIMEOUT"
#: at most this many seconds for an engine to start (print its banner and prompt) and
#: to answer the `help` probe; a smaller step timeout lowers it
START_TIMEOUT = 15.0


def parse_timeout(text) -> float:
    """A timeout in seconds: a positive finite number (ValueError otherwise: 0, -5,
    nan and inf are refused)."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{text!r} is not a positive finite number of seconds")
    return value


def default_timeout() -> float:
    """The step timeout used when none is given: `$BTM_VERIFY_TIMEOUT`, else DEFAULT_TIMEOUT."""
    raw = os.environ.get(TIMEOUT_ENV, "").strip()
    if not raw:
        return DEFAULT_TIMEOUT
    try:
        return parse_timeout(raw)
    except ValueError as exc:
        raise BtmError(f"{TIMEOUT_ENV}: {exc}", hint="unset it or give seconds, e.g. 600") from None


def resolve_timeout(timeout: float | None) -> float:
    """`timeout` checked (positive, finite), or the default step timeout for None."""
    if timeout is None:
        return default_timeout()
    try:
        return parse_timeout(timeout)
    except ValueError as exc:
        raise BtmError(f"timeout: {exc}") from None


def timeout_arg(text: str) -> float:
    """argparse `type=` for --timeout: a usage error (exit 2) unless positive and finite."""
    import argparse
    try:
        return parse_timeout(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def timeout_help() -> str:
    """The --timeout help text, naming the default in force."""
    try:
        value = f"{default_timeout():g} s"
    except BtmError:
        value = f"{DEFAULT_TIMEOUT:g} s; ${TIMEOUT_ENV} is invalid"
    return (f"seconds each engine step may take: the model build and every single check "
            f"(default {value}; set {TIMEOUT_ENV} to change it)")


def start_timeout(timeout: float | None) -> float:
    """Seconds allowed for start-up: START_TIMEOUT, or less if the step timeout is less."""
    return min(START_TIMEOUT, resolve_timeout(timeout))
