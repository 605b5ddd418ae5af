"""The differential test (tests/ir/test_differential.py) on random models with the
BehaviorTree.CPP / Nav2 kinds (tests/randmodels.py `random_case(btcpp=True)`):
every spec's NuSMV verdict equals the interpreter's exhaustive search, and
every counterexample (node choices of gates, Delay and Timeout included) is
replayed and confirmed by the interpreter."""
from __future__ import annotations

import pytest
from differential_support import assert_nusmv_agrees_with_interpreter
from randmodels import random_case

from btm_verify.dsl import model as m

pytestmark = pytest.mark.engine

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_nusmv_agrees_with_interpreter_on_btcpp_kinds(seed, nusmv, tmp_path):
    case = random_case(seed, btcpp=True)
    model, monitors = case.model, case.monitors("dfa")
    assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, tmp_path, f"seed {seed}")


def test_the_random_models_cover_every_kind():
    kinds = {n.bt for s in SEEDS for n in random_case(s, btcpp=True).model.nodes() if isinstance(n, m.BtNode)}
    assert len(kinds) >= 30, kinds
