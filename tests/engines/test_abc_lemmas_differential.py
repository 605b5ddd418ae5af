"""Lemmas on random models: NuSMV and ABC agree with the interpreter.

In each random model of tests/randmodels.py the first half of the invariants
become lemmas (declared first). Assuming proved lemmas must not change any
verdict: every lemma's and every spec's verdict, from NuSMV (all specs, LTL
ones under the lemmas' INVARs) and from ABC (k-induction/pdr under the lemmas
as AIGER constraints), equals the interpreter's exhaustive search on the model
without assumptions, and every counterexample is confirmed by the interpreter.
ABC's spec rows list exactly the lemmas that hold.
"""
from __future__ import annotations

from dataclasses import replace

import pytest

from btm_verify import api
from btm_verify.interp import Interpreter, check_invariant, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.pipeline import Lowered
from btm_verify.smv.emit import render
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(12)



def _with_lemmas(model):
    inv = [s for s in model.specs.values() if s.kind == "invariant"]
    lemmas = [replace(s, lemma=True) for s in inv[:max(1, len(inv) // 2)]]
    specs = {s.name: s for s in lemmas}
    specs.update({n: s for n, s in model.specs.items() if n not in specs})
    return replace(model, specs=specs), [s.name for s in lemmas]


def _expected(model, monitors) -> dict:
    interp = Interpreter(model, monitors)
    return {s.name: "holds" if (check_invariant(interp, s.expr) if s.kind == "invariant"
                                else check_ltl(interp, s.formula)) is None else "violated"
            for s in model.specs.values()}


@pytest.mark.parametrize("seed", SEEDS)
def test_lemma_verdicts_agree(seed, nusmv, abc):
    case = random_case(seed)
    model, lemma_names = _with_lemmas(case.model)
    monitors = case.monitors("dfa")
    ts = lower(model, monitors)
    lowered = Lowered(model, monitors, ts, render(ts))
    expected = _expected(model, monitors)
    proved = [n for n in lemma_names if expected[n] == "holds"]
    invariants = [s.name for s in model.specs.values() if s.kind == "invariant" and not s.lemma]
    for engine, specs, method in ((nusmv, None, "auto"), (abc, invariants or lemma_names[:1], "kind")):
        result = api.check(lowered, specs=specs, engine=engine, method=method, timeout=60)
        assert result.fault is None, result.fault
        rows = {rep.result.name: rep for rep in result.reports}
        for rep in result.reports:
            name = rep.result.name
            assert rep.result.verdict == expected[name], \
                f"seed {seed} {engine.name} {name}: {rep.result.verdict}, interpreter {expected[name]}"
            assert rep.result.kind == ("lemma" if name in lemma_names else model.specs[name].kind)
            if rep.result.verdict == "violated":
                assert rep.trace is not None and rep.trace.confirmed
            restated = rep.result.method.removeprefix("= lemma ")  # the same condition as that lemma
            if restated != rep.result.method:
                assert model.specs[restated].lemma and rep.assumes == rows[restated].assumes
            elif engine is abc and name not in lemma_names:
                assert list(rep.assumes) == proved, f"seed {seed} {name}"
            if name in lemma_names:
                assert rep.assumed == (expected[name] == "holds")
