"""Spec stages (issue 13): after(x) and after(x, node) on NuSMV against the interpreter.

Random small models (tests/randmodels.py) get extra specs reading variables
at the end of the tick and right after random nodes; every verdict of NuSMV
on the lowering must equal the interpreter's exhaustive search (which reads
stages from its own event list, interp/stages.py), and every NuSMV
counterexample must replay through the interpreter (traces.confirm).
"""
from __future__ import annotations

import random
from dataclasses import replace

import pytest

from btm_verify.dsl import loads
from btm_verify.dsl import model as m
from btm_verify.engines import Property
from btm_verify.interp import Interpreter, check_invariant
from btm_verify.ir.lower import lower
from btm_verify.ltl import formula as L
from btm_verify.smv.emit import render
from differential_support import assert_nusmv_agrees_with_interpreter
from randmodels import random_case

SEEDS = range(24)


def _eq(a, b):
    return m.Binary("==", a, b, m.BOOL)


def _stage_specs(model: m.Model, rng: random.Random) -> dict:
    """Invariants and LTL specs over after(v) / after(v, n) for random v, n."""
    nodes = [n.id for n in model.nodes()]
    out = {}
    for k in range(4):
        v = rng.choice(list(model.variables.values()))
        n = rng.choice(nodes)
        val = rng.choice(list(v.type.values()))
        pre, end, at = m.Var(v.name, v.type), m.Stage(v.name, v.type, None), m.Stage(v.name, v.type, n)
        lit = m.Lit(val, v.type)
        shapes = [
            _eq(end, pre),
            m.Binary("or", _eq(at, end), m.NodeStatus("active", n), m.BOOL),
            m.Binary("implies", m.NodeStatus(rng.choice(["success", "failure", "running"]), n), _eq(at, lit), m.BOOL),
            m.Unary("not", m.Binary("and", _eq(at, lit), _eq(end, pre), m.BOOL), m.BOOL),
        ]
        e = shapes[k]
        out[f"st_inv{k}"] = m.Spec(f"st_inv{k}", "invariant", expr=e)
        if k % 2:
            f = L.UnOp("G", L.UnOp("F", L.Atom(_eq(at, lit))))
        else:
            f = L.UnOp("G", L.BinOp("implies", L.Atom(_eq(at, lit)), L.UnOp("X", L.Atom(_eq(pre, lit)))))
        out[f"st_ltl{k}"] = m.Spec(f"st_ltl{k}", "ltl", formula=f)
    return out


@pytest.mark.engine
@pytest.mark.parametrize("seed", SEEDS)
def test_stage_specs_nusmv_agrees_with_interpreter(seed, nusmv, tmp_path):
    case = random_case(seed)
    model = case.model
    model = replace(model, specs=_stage_specs(model, random.Random(seed)))
    monitors = case.monitors("dfa")
    assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, tmp_path, f"seed {seed}")


MODEL = """
blackboard { x: 0..3 = 0  y: 0..3 = 0 }
action inc { x := min(x + 1, 3) }
action copy { y := x }
tree sequence { inc; copy }
spec end_of_tick = invariant after(x) == min(x + 1, 3)   # expect: holds
spec primed = invariant y' == x'                          # expect: holds
spec before_copy = invariant after(y, inc) == y           # expect: holds
spec mid_tick = invariant after(x, inc) == x              # expect: violated
spec counted = invariant count(x > 1, y > 1, true) >= 1   # expect: holds
"""


def test_stage_specs_fixed_model_verdicts(nusmv, tmp_path):
    model = loads(MODEL, file="m.bt")
    interp = Interpreter(model, {})
    got = {name: "holds" if check_invariant(interp, s.expr) is None else "violated"
           for name, s in model.specs.items()}
    want = {line.split("spec ")[1].split(" ")[0]: line.split("# expect: ")[1].strip()
            for line in MODEL.splitlines() if "# expect:" in line}
    assert got == want
    ts = lower(model, {})
    smv = tmp_path / "m.smv"
    smv.write_text(render(ts))
    res = {r.name: r.verdict for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
    assert res == want
    assert not ts.state_vars[2:], "a stage spec adds no state (x and y only)"


@pytest.mark.parametrize("text, message", [
    ("action a { x := after(x) }\ntree a", "after(…) can only be used in specs"),
    ("action a { x := 1 }\ntree a\nspec s = invariant after(x, nope) == 1", "undefined node 'nope'"),
    ("action a { x := 1 }\ntree a\nspec s = invariant after(after(x)) == 1", "after(…) inside after(…)"),
    ("action a { x := 1 }\ntree a\nspec s = invariant after(x, 3) == 1", "the second argument of after"),
    ("action a { x := 1 }\ntree a\nspec s = invariant count(x) == 1", "expected a condition"),
])
def test_stage_errors_are_located(text, message):
    from btm_verify.errors import BtmError

    with pytest.raises(BtmError) as exc:
        loads("blackboard { x: 0..3 = 0 }\n" + text, file="m.bt")
    assert message in exc.value.message
    assert exc.value.loc is not None and exc.value.loc.line >= 2
