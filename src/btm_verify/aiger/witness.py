"""ABC's counterexample file (``write_cex``): initial latch values, then the inputs of each frame.

ABC writes the bits as one string of 0/1 (``x`` for a don't-care, read as 0),
optionally split over lines, followed by ``# DONE``: first one bit per latch
(always 0 here: every latch resets to 0), then, frame after frame, one bit per
input in the file's input order. The AIGER 1.9 witness layout (a ``1`` line,
``b0`` lines, ``.`` at the end) is accepted too.
"""
from __future__ import annotations

import re

from ..errors import EngineError


def parse_witness(text: str, n_inputs: int, n_latches: int, frames: int | None = None) -> list[list[bool]]:
    """Per-frame input values; `frames` (from ABC's status line) is needed when there are no inputs."""
    lines = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line or line == "." or re.fullmatch(r"[bcj]\d+", line):
            continue
        lines.append(line)
    if lines and lines[0] == "1" and len(lines) > 1 and n_latches != 1:
        lines = lines[1:]  # AIGER witness header: "1" (a property failed)
    bits = "".join(lines)
    if not re.fullmatch(r"[01xX]*", bits):
        raise EngineError(f"cannot read ABC's counterexample: unexpected characters in {bits[:60]!r}")
    body = bits[n_latches:]
    if len(bits) < n_latches or "1" in bits[:n_latches]:
        raise EngineError("cannot read ABC's counterexample: its initial state is not the reset state")
    if n_inputs == 0:
        if frames is None:
            raise EngineError("cannot read ABC's counterexample: no frame count")
        return [[] for _ in range(frames)]
    if not body or len(body) % n_inputs:
        raise EngineError(f"cannot read ABC's counterexample: {len(body)} input bits "
                          f"for {n_inputs} inputs per frame")
    if frames is not None and len(body) // n_inputs != frames:
        raise EngineError(f"ABC's counterexample has {len(body) // n_inputs} frames, "
                          f"its status says {frames}")
    return [[c == "1" for c in body[k:k + n_inputs]] for k in range(0, len(body), n_inputs)]
