"""Differential tests: the SMV lowering on NuSMV against the independent interpreter.

On random small models (tests/randmodels.py) every invariant's verdict from
NuSMV must equal the interpreter's exhaustive search, and so must the LTL
spec's; every NuSMV counterexample must become a tick trace that the
interpreter confirms (traces.confirm raises on any difference).
"""
from __future__ import annotations

import pytest

from differential_support import assert_nusmv_agrees_with_interpreter
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(120)


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("seed", SEEDS)
def test_nusmv_agrees_with_interpreter(seed, encoding, nusmv, tmp_path):
    case = random_case(seed)
    model, monitors = case.model, case.monitors(encoding)
    assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, tmp_path, f"seed {seed} ({encoding})")
