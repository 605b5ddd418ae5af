"""Initial constraints and `any {exprs}` (issue 13) on NuSMV against the interpreter.

Random small models (tests/randmodels.py) are rewritten: some variables get
an initial value that is another variable of the same type (`x: T = y`,
an INIT constraint), and some `any {…}` choices become choices among a
constant and variables (`model.ChooseExpr`). NuSMV's verdict on the lowering
must equal the interpreter's exhaustive search for every spec, and every
counterexample must replay through the interpreter (traces.confirm).
"""
from __future__ import annotations

import random
from dataclasses import replace

import pytest

from btm_verify.dsl import model as m
from differential_support import assert_nusmv_agrees_with_interpreter
from randmodels import random_case

pytestmark = pytest.mark.engine

SEEDS = range(30)


def _as(u: m.Variable, t):
    """Variable u read as a value of type t: itself, or clamped into an integer range."""
    if u.type == t or not isinstance(t, m.IntType):
        return m.Var(u.name, u.type)
    a = m.Binary("max", m.Var(u.name, u.type), m.Lit(t.lo, m.IntType(t.lo, t.lo)),
                 m.IntType(max(u.type.lo, t.lo), max(u.type.hi, t.lo)))
    return m.Binary("min", a, m.Lit(t.hi, m.IntType(t.hi, t.hi)), m.IntType(min(a.type.lo, t.hi), min(a.type.hi, t.hi)))


def _fits(u: m.Variable, t) -> bool:
    return u.type == t or (isinstance(t, m.IntType) and isinstance(u.type, m.IntType))


def _stmts(body, rng, model) -> tuple:
    out = []
    for s in body:
        if isinstance(s, m.If):
            s = replace(s, then=_stmts(s.then, rng, model), other=_stmts(s.other, rng, model))
        elif isinstance(s, m.Choose) and rng.random() < 0.7:
            t = model.variables[s.var].type
            same = [v for v in model.variables.values() if _fits(v, t)]
            opts = [m.Lit(s.values[0], t)] + [_as(v, t) for v in rng.sample(same, min(2, len(same)))]
            s = m.ChooseExpr(s.id, s.var, tuple(opts), s.choice, s.loc)
        out.append(s)
    return tuple(out)


def _node(n, rng, model):
    if isinstance(n, m.Action):
        return replace(n, body=_stmts(n.body, rng, model))
    if isinstance(n, m.COMPOSITES):
        return replace(n, children=tuple(_node(c, rng, model) for c in n.children))
    if isinstance(n, m.DECORATORS):
        return replace(n, child=_node(n.child, rng, model))
    return n


def _rewrite(model: m.Model, rng: random.Random) -> m.Model:
    variables = dict(model.variables)
    names = list(variables)
    for i, name in enumerate(names):
        v = variables[name]
        sources = [u for u in names[:i] if _fits(variables[u], v.type) and variables[u].init_expr is None]
        if sources and rng.random() < 0.6:
            u = variables[rng.choice(sources)]
            variables[name] = replace(v, init=None, init_choices=tuple(v.type.values()), init_expr=_as(u, v.type))
    model = replace(model, variables=variables)
    return replace(model, root=_node(model.root, rng, model), environment=_stmts(model.environment, rng, model))


@pytest.mark.parametrize("seed", SEEDS)
def test_init_constraints_and_expression_choices_agree(seed, nusmv, tmp_path):
    case = random_case(seed)
    model = _rewrite(case.model, random.Random(seed))
    monitors = case.monitors("dfa")
    assert_nusmv_agrees_with_interpreter(model, monitors, nusmv, tmp_path, f"seed {seed}")


def test_the_rewrite_uses_both_features():
    used = {"init": 0, "choice": 0}
    for seed in SEEDS:
        model = _rewrite(random_case(seed).model, random.Random(seed))
        used["init"] += sum(v.init_expr is not None for v in model.variables.values())
        used["choice"] += sum(isinstance(s, m.ChooseExpr) for s in model.statements())
    assert used["init"] >= 5 and used["choice"] >= 10, used
