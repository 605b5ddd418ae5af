"""An AIGER verification problem: the IR of a model, one .aig per spec, traces back.

`AigerProblem(ts)` bit-blasts the transition system once (blast.py). For an
invariant spec, `write(spec, path)` writes a binary AIGER file with the single
output ``bad`` (cone of influence only); for `G F p` the liveness-to-safety
product of liveness.py. The lemmas `assumptions[spec]` names are constraints of
that file (`Blaster.valid_under`). `decode(spec, witness)` reads the witness ABC wrote,
simulates the AIG from reset with its inputs and returns an engine
:class:`~btm_verify.engines.results.Trace` whose states hold every symbol of
the IR provenance map, exactly like a NuSMV trace. This object is what
engines/abc.py receives (it never sees the IR itself).
"""
from __future__ import annotations

import time

from ..engines.results import Trace
from ..errors import EngineError
from ..ir.ts import TransitionSystem
from .blast import Blaster
from .builder import value
from .witness import parse_witness


def refusal(ts: TransitionSystem) -> str | None:
    """Why the AIGER encoding cannot express `ts`, or None."""
    if ts.inits:
        return ("the AIGER encoding (ABC) has no initial constraints, which `x: T = y` "
                "(an initial value reading a variable) needs; check this model with --engine nusmv")
    return None


class AigerProblem:
    """Raises EngineError(`refusal(ts)`) for a model the AIGER encoding cannot express."""

    def __init__(self, ts: TransitionSystem, smv_path=None):
        t0 = time.monotonic()
        reason = refusal(ts)
        if reason:
            raise EngineError(reason)
        self.ts = ts
        self.smv_path = smv_path  # the same model as .smv (the portfolio's BDD side reads it)
        self.blaster = Blaster(ts)
        self.specs = {p.name: p for p in ts.specs}
        self._outputs: dict[tuple, tuple] = {}  # (spec, assumed) -> (bad literal, loop info or None)
        self._maps: dict[str, object] = {}
        #: spec -> the lemma properties it assumes (proved invariants, constraints of its .aig);
        #: set before the spec is written (api.check's lemma phases)
        self.assumptions: dict[str, tuple[str, ...]] = {}
        self.build_seconds = time.monotonic() - t0

    def supports(self, name: str) -> bool:
        """Invariants, and `G F p` / `AG AF p` (liveness.py)."""
        from .liveness import gf_argument
        p = self.specs.get(name)
        return p is not None and (p.kind == "invariant" or gf_argument(p) is not None)

    def _output(self, name: str):
        assumed = self.assumptions.get(name, ())
        key = (name, assumed)
        if key not in self._outputs:
            p = self.specs[name]
            valid = self.blaster.valid_under(tuple(self.specs[a].expr for a in assumed))
            if p.kind != "invariant":
                from .liveness import liveness_output
                self._outputs[key] = liveness_output(self.blaster, p, valid)
            else:
                self._outputs[key] = (self.blaster.bad(p.expr, valid), None)
        return self._outputs[key]

    def write(self, name: str, path) -> dict:
        """Write the .aig of spec `name`; return its size (inputs, latches, ands)."""
        bad, _ = self._output(name)
        m = self.blaster.g.write_aig(path, [(f"bad_{name}", bad)], comment=f"btm-verify {self.ts.name} {name}")
        self._maps[name] = m
        return {"inputs": len(m.inputs), "latches": len(m.latches), "ands": m.n_ands}

    def decode(self, name: str, witness_text: str, frames: int | None = None) -> Trace:
        """The engine trace of ABC's witness for spec `name` (checked on the AIG)."""
        m = self._maps[name]
        bad, loop = self._output(name)
        frames_in = parse_witness(witness_text, len(m.inputs), len(m.latches), frames)
        inputs = [{m.inputs[i]: bit for i, bit in enumerate(f)} for f in frames_in]
        names = [s for s in self.ts.provenance if s in self.blaster.decls]
        for s in names:  # build every symbol before simulating
            self.blaster.symbol_value(s)
        frames = self.blaster.g.simulate(inputs)
        if not frames or not value(frames[-1], bad):
            raise EngineError(f"ABC's counterexample for {name} does not reach the bad state "
                              f"when replayed on the AIG ({len(frames)} frames)")
        states = [{s: self.blaster.decode(s, f) for s in names} for f in frames]
        loop_start = None
        if loop is not None:
            states, loop_start = loop.cut(frames, states)
        return Trace(states=states, inputs=[{} for _ in states[1:]], loop_start=loop_start,
                     description="ABC counterexample")
