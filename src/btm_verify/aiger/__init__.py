"""IR → AIGER: the bit-level model that ABC checks (see docs/engines-abc.md).

- builder.py: hash-consed AND-inverter graph with constant folding; binary AIGER writer;
- bitvec.py: signed bit-vectors sized from value intervals;
- blast.py: the transition system (ir/ts.py) as latches, inputs and constraints;
- liveness.py: `G F p` as a safety output (liveness-to-safety, Biere/Artho/Schuppan);
- witness.py: ABC's counterexample files;
- problem.py: `AigerProblem`, what engines/abc.py is given: .aig per spec, traces back.
"""
from .problem import AigerProblem

__all__ = ["AigerProblem"]
