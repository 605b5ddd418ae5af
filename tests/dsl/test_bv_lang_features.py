"""The BehaVerify language features of issue 13 (besides stage specs, see
test_bv_lang_stages.py): leaf templates and instances, named decorators,
names in subtree bodies, enum members scoped per enum, integer set domains,
initial values that read variables, count(…) and `any {…}` over expressions.

The example models/examples/behaverify_features.bt is checked on NuSMV by
test_check_examples.py; here its expectations are also met by the
interpreter alone, and each feature's structure and located errors are tested.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from btm_verify.dsl import load, loads
from btm_verify.dsl import model as m
from btm_verify.errors import BtmError, EngineError
from btm_verify.interp import Interpreter, check_invariant, check_ltl
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render

EXAMPLE = Path(__file__).parents[2] / "models" / "examples" / "behaverify_features.bt"


def _error(text: str) -> BtmError:
    with pytest.raises(BtmError) as exc:
        loads(text, file="m.bt")
    assert exc.value.loc is not None
    return exc.value


def test_example_expectations_hold_in_the_interpreter():
    model = load(EXAMPLE)
    want = dict(re.findall(r"^spec\s+(\w+)\s*=.*#\s*expect:\s*(holds|violated)", EXAMPLE.read_text(), re.M))
    interp = Interpreter(model, {})
    got = {}
    for name, s in model.specs.items():
        cex = check_invariant(interp, s.expr) if s.kind == "invariant" else check_ltl(interp, s.formula)
        got[name] = "holds" if cex is None else "violated"
    assert got == want and "violated" in want.values()


def test_instances_are_nodes_of_their_own():
    model = load(EXAMPLE)
    ids = [n.id for n in model.nodes()]
    assert {"right", "left", "low", "stepper", "inv", "twice", "pick_side"} <= set(ids)
    right = model.node("right")
    assert isinstance(right, m.Action) and [s.id for s in right.body] == ["right#1", "right#2"]
    low = model.node("low")
    assert isinstance(low, m.Check) and low.cond.right == m.Lit(2, m.IntType(2, 2))


def test_instances_in_a_reused_subtree_get_copies():
    model = loads("""blackboard { x: 0..9 = 0 }
action add(d) { x := min(x + d, 9) }
subtree part = sequence inner { bump = add(2) }
tree sequence { part; part }
spec s = invariant active(part) -> active(bump)""", file="m.bt")
    assert [n.id for n in model.nodes()] == ["sequence1", "inner", "bump", "inner@2", "bump@2"]
    assert model.node("bump@2").body[0].id == "bump@2#1"
    assert model.specs["s"].expr.left == m.NodeStatus("active", "inner")  # the subtree name aliases its root


@pytest.mark.parametrize("text, message", [
    ("action mv(d) { x := d }\ntree mv", "has parameters: use an instance"),
    ("action mv(d) { x := d }\ntree go = mv(1, 2)", "'mv' takes 1 argument (d), given 2"),
    ("action mv(x) { x := 1 }\ntree go = mv(1)", "parameter 'x' has the name of"),
    ("action mv { x := 1 }\ntree go = mv(1)", "without parameters, not a template"),
    ("action mv(d) { x := d }\ntree go = mv(7)", "outside the domain 0..3"),
    ("action mv(d) { x := 1 }\ntree sequence { go = mv(1); go = mv(2) }", "node name 'go' is already used"),
])
def test_template_errors(text, message):
    exc = _error("blackboard { x: 0..3 = 0 }\n" + text)
    assert message in exc.message, exc.message


def test_named_decorators_and_subtree_root_names():
    model = loads("""blackboard { x: 0..3 = 0 }
check ok = x == 0
action a { x := 0 }
action b { x := 0 }
const N = 2
subtree s = selector chooser { inverter flip { ok }; retry again N { a } }
tree sequence { s; timeout limit 3 b }""", file="m.bt")
    kinds = {n.id: n.kind for n in model.nodes()}
    assert kinds == {"sequence1": "sequence", "chooser": "selector", "flip": "inverter", "ok": "check",
                     "again": "retry", "a": "action", "limit": "timeout", "b": "action"}
    assert model.node("again").n == 2


def test_enum_members_scoped_per_enum():
    model = load(EXAMPLE)
    assert model.enums["Mode"].members == ("safe", "risky", "off")
    assert model.variables["light"].init == "off" and model.variables["light"].type.name == "Light"
    smv = render(lower(model, {}))
    assert "safe" in smv and "risky" in smv


@pytest.mark.parametrize("text, message, col", [
    ("enum P { a, b }\nenum Q { b, c }\nblackboard { q: bool = b == b }", "'b' is a member of P and Q", 29),
    ("enum P { a, b }\nenum Q { b, c }\nblackboard { q: P = Q.b }", "expected a P value", 21),
    ("enum P { a, b }\nblackboard { q: P = P.z }", "'z' is not a member of P", 21),
    ("enum P { a, a }", "'a' is listed twice in enum P", 13),
    ("enum P { a, success }", "'success' is a built-in name", 13),
])
def test_enum_errors(text, message, col):
    exc = _error(text + "\naction w { }\ntree w")
    assert message in exc.message and exc.loc.col == col, (exc.message, exc.loc)


def test_set_domain_is_sparse_everywhere():
    model = load(EXAMPLE)
    t = model.variables["speed"].type
    assert t.sparse == (1, 2, 4) and list(t.values()) == [1, 2, 4]
    assert "speed : {1, 2, 4};" in render(lower(model, {}))


@pytest.mark.parametrize("text, message", [
    ("blackboard { s: {1, 4} = 2 }\naction w { }\ntree w", "outside the domain {1, 4}"),
    ("blackboard { s: {1, 4} = 1 }\naction w { s := s + 1 }\ntree w", "outside the set domain {1, 4}"),
    ("blackboard { s: {1, 4} = 1 }\naction w { s := any {1, 2} }\ntree w", "2 is outside the domain {1, 4}"),
    ("blackboard { s: {true} = true }\naction w { }\ntree w", "a set domain is a set of integers"),
])
def test_set_domain_errors(text, message):
    assert message in _error(text).message


def test_initial_constraint_in_interpreter_and_smv():
    model = load(EXAMPLE)
    assert model.variables["home"].init_expr == m.Var("start", model.variables["start"].type)
    interp = Interpreter(model, {})
    starts = {(s["start"], s["home"]) for s in interp.initial_states()}
    assert starts == {(2, 2), (3, 3)}
    ts = lower(model, {})
    assert "INIT (home = start);" in render(ts)
    from btm_verify.aiger.problem import AigerProblem

    with pytest.raises(EngineError, match="initial constraints"):
        AigerProblem(ts)


@pytest.mark.parametrize("text, message", [
    ("blackboard { x: 0..3 = y  y: 0..3 = x }", "the initial values of x -> y -> x depend on each other"),
    ("blackboard { x: 0..3 = y + 1  y: 0..3 = 0 }", "leaves the domain 0..3"),
])
def test_initial_constraint_errors(text, message):
    assert message in _error(text + "\naction w { }\ntree w").message


def test_any_over_expressions_and_count():
    model = load(EXAMPLE)
    pick = model.node("pick").body
    assert isinstance(pick[1], m.ChooseExpr) and len(pick[1].options) == 3
    assert isinstance(pick[0], m.Choose) and tuple(pick[0].values) == (1, 4)
    counted = model.specs["counted"].expr.left
    assert counted.type == m.IntType(0, 3)
    exc = _error("blackboard { x: 0..3 = 0  y: 0..3 = 0 }\naction w { x := any {y, 0..2} }\ntree w")
    assert "a choice among expressions lists single values" in exc.message
    exc = _error("blackboard { x: 0..3 = 0  y: 0..3 = 0 }\naction w { x := any {y + 1} }\ntree w")
    assert "leaves the domain 0..3" in exc.message


def test_named_set_constant_as_domain_and_exhaustive_case():
    model = loads("""const SPEEDS = {1, 2, 4}
blackboard { s: SPEEDS = 2  n: 0..3 = 0 }
action w { n := case s { 1: 1, 2: 2, 4: 3 }; s := if s == 1 then 4 else 1 }
tree w""", file="m.bt")
    assert model.variables["s"].type.sparse == (1, 2, 4)
    assert model.node("w").body[0].expr.type == m.IntType(1, 3)


def test_tables_and_views_resolve_members_by_their_enum():
    model = loads("""enum Mode { safe, off }
enum Light { off, on }
table t(m: Mode) -> Light { Mode.safe: Light.on, off: off }
table u(m: Mode, l: Light) -> bool { (safe, off): true, else: false }
blackboard { mode: Mode = safe  light: Light = Light.off }
action w { light := t(mode); mode := if light == on then Mode.off else safe }
tree w""", file="m.bt")
    assert model.tables["t"].rows == {("safe",): "on", ("off",): "off"}
    assert model.tables["u"].rows == {("safe", "off"): True}
