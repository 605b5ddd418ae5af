"""The lowering's optimisations change no verdict (the verdicts themselves are
checked against the interpreter in tests/ir/test_differential.py)."""
from __future__ import annotations

import pytest

from randmodels import random_case
from test_smv_support import check_all, lower_render

pytestmark = pytest.mark.engine

@pytest.mark.parametrize("seed", range(0, 40, 4))
def test_without_liveness_pass_same_verdicts(nusmv, seed):
    """Every optimisation off (all variables state, no INVAR sharing, free choices) gives the same verdicts."""
    case = random_case(seed)
    monitors = case.monitors("dfa")
    ts, text = lower_render(case.model, monitors)
    ts2, text2 = lower_render(case.model, monitors, liveness=False, materialize_size=None,
                              pin_unused_choices=False)
    assert check_all(nusmv, text, ts.properties) == check_all(nusmv, text2, ts2.properties)
