"""Plain data the engine layer hands to the layers above (no engine objects inside)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

Value = Union[bool, int, str]

KINDS = ("invariant", "ltl", "ctl")
METHODS = ("auto", "bdd", "bmc", "ic3")
VERDICTS = ("holds", "violated", "unknown", "timeout")  # timeout: no verdict within --timeout


@dataclass(frozen=True)
class Property:
    """A property named in the .smv (`INVARSPEC NAME safety := …`), checked by that name."""

    name: str
    kind: str  # 'invariant' | 'ltl' | 'ctl'

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"property kind must be one of {KINDS}, not {self.kind!r}")


@dataclass
class Trace:
    """A counterexample as printed by the engine.

    - ``states[i]``: every variable and DEFINE of SMV state i (1-based ``State: k.(i+1)``),
      complete: values the engine did not reprint are forward-filled.
    - ``inputs[i]``: the input variables (IVAR) of the transition ``states[i] -> states[i+1]``
      (the engine's ``Input: k.(i+2)`` block), forward-filled; ``len(inputs) ==
      max(len(states) - 1, 0)``; empty dicts if the model has no IVAR.
    - ``loop_start``: for a lasso, the index of the state ``-- Loop starts here`` marks;
      NuSMV prints that state again at the end, so ``states[-1] == states[loop_start]``
      (up to values the engine prints differently). ``None`` for a finite trace.

    Values: TRUE/FALSE -> bool, integers -> int, everything else (enum symbols,
    words) -> str.
    """

    states: list[dict[str, Value]] = field(default_factory=list)
    inputs: list[dict[str, Value]] = field(default_factory=list)
    loop_start: int | None = None
    description: str = ""  # the engine's "Trace Description:" line, e.g. 'LTL Counterexample'
    number: int | None = None  # the engine's trace number (k in `State: k.n`), for show_traces

    def __len__(self) -> int:
        return len(self.states)


@dataclass
class PropertyResult:
    """The answer for one property.

    verdict: 'holds' | 'violated' | 'unknown' ('unknown' with `bound` set: a bounded
    method found no counterexample up to `bound` steps) | 'timeout' (no verdict
    within the per-property timeout; the other properties were still checked).
    """

    name: str
    kind: str
    verdict: str
    engine: str  # 'nusmv' | 'nuxmv'
    method: str  # the method actually used: 'bdd' | 'bmc' | 'ic3'
    seconds: float
    bound: int | None = None
    trace: Trace | None = None
    message: str = ""

    @property
    def holds(self) -> bool:
        return self.verdict == "holds"

    @property
    def violated(self) -> bool:
        return self.verdict == "violated"
