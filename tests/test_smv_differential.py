"""Differential test: the lowering + NuSMV against the independent interpreter.

For random small models (tests/randmodels.py: every node type, memory
variant, decorator, monitor statement, prerequisite, tables), every invariant
and LTL spec gets the same verdict from NuSMV on the emitted .smv as from the
interpreter's explicit-state search, for both monitor encodings.
"""
from __future__ import annotations

import pytest

from btm_verify.interp import Interpreter
from btm_verify.interp.explore import check_invariant, check_ltl
from randmodels import random_case
from test_smv_support import check_all, lower_render

pytestmark = pytest.mark.engine

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_models_agree_with_interpreter(nusmv, seed):
    case = random_case(seed)
    for encoding in ("dfa", "subset"):
        monitors = case.monitors(encoding)
        ts, text = lower_render(case.model, monitors)
        got = check_all(nusmv, text, ts.properties)
        it = Interpreter(case.model, monitors)
        for spec in case.model.specs.values():
            if spec.kind == "invariant":
                expected = check_invariant(it, spec.expr) is None
            elif spec.kind == "ltl":
                expected = check_ltl(it, spec.formula) is None
            else:
                continue
            assert got[spec.name] == expected, (seed, encoding, spec.name, text)


@pytest.mark.parametrize("seed", range(0, 40, 4))
def test_without_liveness_pass_same_verdicts(nusmv, seed):
    """Every optimisation off (all variables state, no INVAR sharing, free choices) gives the same verdicts."""
    case = random_case(seed)
    monitors = case.monitors("dfa")
    ts, text = lower_render(case.model, monitors)
    ts2, text2 = lower_render(case.model, monitors, liveness=False, materialize_size=None,
                              pin_unused_choices=False)
    assert check_all(nusmv, text, ts.properties) == check_all(nusmv, text2, ts2.properties)
