"""The .bt language: every example parses and checks; the checked Model is right."""
from __future__ import annotations

from pathlib import Path

import pytest

from btm_verify.dsl import load, loads
from btm_verify.dsl import model as m
from btm_verify.errors import BtmError
from btm_verify.ltl import formula as F

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "models" / "examples").glob("*.bt"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 15


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_checks(path):
    model = load(path)
    assert model.specs, "every example has specs"
    ids = [n.id for n in model.nodes()]
    assert len(ids) == len(set(ids)), "node ids are unique"
    stmt_ids = []

    def stmts(body):
        for s in body:
            stmt_ids.append(s.id)
            if isinstance(s, m.If):
                stmts(s.then)
                stmts(s.other)

    for n in model.nodes():
        if isinstance(n, m.Action):
            stmts(n.body)
    stmts(model.environment)
    assert len(stmt_ids) == len(set(stmt_ids)), "statement ids are unique"
    for decl in model.monitors.values():
        if decl.formula is not None:
            assert {a.payload for a in F.atoms(decl.formula)} == set(decl.atoms)


def test_design_example():
    model = load(ROOT / "models" / "examples" / "design_drone.bt")
    assert model.name == "drone_10x10"
    assert [n.kind for n in model.nodes()] == [
        "sequence", "selector", "inverter", "check", "action", "action", "action", "action"]
    assert model.node("not_at_goal").child.id == "at_goal"
    assert model.variables["x"].type == m.IntType(0, 9) and model.variables["x"].init == 4
    assert model.variables["verdict"].type == m.VERDICT
    assert model.enums["Move"].members == ("left", "right", "up", "down", "stay")
    policy = model.tables["policy"]
    assert len(policy.rows) == 10 ** 4 and policy.default is None
    # loop monitor: `move != right` is `not (move == right)`: 4 predicates, left to right
    loop = model.monitors["loop"]
    assert sorted(loop.atoms) == [f"p{i}" for i in range(4)]
    assert loop.atoms["p0"] == m.Binary("==", m.Var("move", model.enums["Move"]),
                                        m.Lit("left", model.enums["Move"]), m.BOOL)
    collision = model.monitors["collision"]
    assert collision.formula == F.UnOp("G", F.Not(F.Atom("p0"))), "G not(...): the negation is pulled out"
    guard = model.node("guard")
    kinds = [type(s).__name__ for s in guard.body]
    assert kinds == ["Assign", "MonitorStmt", "If", "MonitorStmt", "If", "Return"]
    assert guard.body[1].mode == "test" and guard.body[3].reset == "reset_on_failure"
    new_goal = model.node("new_goal")
    assert [s.choice for s in new_goal.body[:2]] == ["new_goal.goal_x#1", "new_goal.goal_y#2"]
    assert tuple(new_goal.body[0].values) == tuple(range(10))
    live = model.specs["liveness"]
    assert live.kind == "ltl"
    (atom,) = list(F.atoms(live.formula))
    assert atom.payload.left == m.NodeStatus("success", "at_goal")
    fly = model.node("fly")
    # clamp(x + speed*dx, LO, HI) is min(max(…, 0), 9) with the define dx substituted
    e = fly.body[0].expr
    assert e.op == "min" and e.left.op == "max" and e.type == m.IntType(0, 9)


def test_defines_are_substituted_and_case_is_ite():
    model = loads("""
        enum Move { left, right, stay }
        blackboard { move: Move = stay; x: -2..2 = 0 }
        define dx = case move { left: -1, right: 1, else: 0 }
        action a { x := dx; return success }
        tree a
    """)
    e = model.node("a").body[0].expr
    assert isinstance(e, m.Ite) and isinstance(e.other, m.Ite)
    assert e.type == m.IntType(-1, 1)
    assert e.cond == m.Binary("==", m.Var("move", model.enums["Move"]),
                              m.Lit("left", model.enums["Move"]), m.BOOL)


def test_constant_folding_and_intervals():
    model = loads("""
        const N = 4
        const M = N * 2 - 1
        blackboard { x: 0..M = N; y: -7..7 = 0 }
        action a { y := x - N; y := -x mod 3; y := abs(y) div 2; return success }
        tree a
    """)
    assert model.variables["x"].type == m.IntType(0, 7)
    assert model.variables["x"].init == 4
    body = model.node("a").body
    assert body[0].expr.type == m.IntType(-4, 3)
    assert body[1].expr.type == m.IntType(-2, 0)
    assert body[2].expr.type == m.IntType(0, 1)  # y is -2..0 after the assignment before (narrowing.py)


def test_sets_with_ranges_and_named_sets():
    model = loads("""
        const WALL = {(0..1, 2), (3, 0..1)}
        const MORE = {WALL, (9, 9)}
        blackboard { x: 0..9 = 0; y: 0..9 = 0 }
        check hit = (x, y) in MORE
        tree hit
    """)
    cond = model.node("hit").cond
    assert cond.members == frozenset({(0, 2), (1, 2), (3, 0), (3, 1), (9, 9)})


def test_init_any_variants():
    model = loads("""
        enum C { red, green, blue }
        blackboard { a: 0..3 = any  b: C = any {green, blue}  c: 0..9 = any 2..4  d: bool }
        action x { return success }
        tree x
    """)
    v = model.variables
    assert v["a"].init is None and tuple(v["a"].init_choices) == (0, 1, 2, 3)
    assert v["b"].init_choices == ("green", "blue")
    assert tuple(v["c"].init_choices) == (2, 3, 4)
    assert v["d"].init is None and v["d"].init_choices == (False, True)


def test_subtree_ids_and_statement_ids():
    model = load(ROOT / "models" / "examples" / "subtree.bt")
    ids = [n.id for n in model.nodes()]
    assert ids == ["parallel1", "guarded", "ok", "bump", "guarded@2", "ok@2", "bump@2"]
    assert model.node("bump@2").body[0].id == "bump@2#1"
    assert model.node("bump").body[0].id == "bump#1"
    assert model.specs["second_idle"].expr.arg == m.NodeStatus("active", "bump@2")


def test_composites_and_decorators():
    model = loads("""
        blackboard { a: bool = true }
        check c1 = a
        check c2 = a
        check c3 = a
        check c4 = a
        action w { return running }
        tree parallel success_on_one memory top {
          sequence memory { c1 }
          selector memory named { c2 }
          fallback { repeat 2 one_shot failure_is_running c3 }
          inverter not c4
          w
        }
    """)
    root = model.root
    assert isinstance(root, m.Parallel) and root.policy == "success_on_one" and root.memory
    assert root.id == "top"
    seq, sel, fb, inv, w = root.children
    assert isinstance(seq, m.Sequence) and seq.memory and seq.id == "sequence1"
    assert isinstance(sel, m.Selector) and sel.memory and sel.id == "named"
    assert isinstance(fb, m.Selector) and not fb.memory
    rep = fb.children[0]
    assert isinstance(rep, m.Repeat) and rep.n == 2
    assert isinstance(rep.child, m.OneShot)
    force = rep.child.child
    assert isinstance(force, m.Force) and (force.source, force.target) == ("failure", "running")
    assert isinstance(inv, m.Inverter) and isinstance(inv.child, m.Inverter)
    assert inv.child.id == "not_c4"


def test_statements_after_return_and_nested_if():
    model = loads("""
        blackboard { x: 0..3 = 0 }
        action a {
          return if x == 0 then success else failure
          if x > 1 { x := 0 } else if x == 1 { x := 2 } else { x := any {1, 3} }
          x := min(x + 1, 3)
        }
        tree a
    """)
    body = model.node("a").body
    assert isinstance(body[0], m.Return) and body[0].status.type == m.STATUS
    inner = body[1].other[0]
    assert isinstance(inner, m.If) and inner.other[0].values == (1, 3)
    assert [s.id for s in body] == ["a#1", "a#2", "a#7"]
    assert inner.other[0].choice == "a.x#6"


def test_tables_inline_with_ranges_and_default():
    model = load(ROOT / "models" / "examples" / "table_inline.bt")
    wait = model.tables["wait"]
    assert wait.lookup(("red", 1)) is True and wait.lookup(("red", 2)) is False
    assert wait.default is False
    nxt = model.tables["next_light"]
    assert nxt.rows == {("red",): "green", ("green",): "amber", ("amber",): "red"}


def test_table_csv_relative_to_model():
    model = load(ROOT / "models" / "examples" / "table_csv.bt")
    assert model.tables["step"].rows == {(0,): 1, (1,): 2, (2,): 3, (3,): 0}


def test_monitor_quoted_and_unquoted_forms_are_equal():
    model = load(ROOT / "models" / "examples" / "monitors.bt")
    assert model.monitors["reach3"].formula == model.monitors["reach3_keep"].formula
    assert model.monitors["reach3"].atoms == model.monitors["reach3_keep"].atoms
    resets = {s.monitor: (s.mode, s.reset) for s in model.node("step").body
              if isinstance(s, m.MonitorStmt)}
    assert resets == {"not3_test": ("test", "no_reset"), "not3": ("commit", "reset_on_failure"),
                      "reach3": ("commit", "reset"), "reach3_keep": ("commit", "no_reset")}


def test_never_claim_monitor():
    model = load(ROOT / "models" / "examples" / "never_claim.bt")
    mon = model.monitors["no_reversal"]
    assert mon.formula is None and mon.never_file.endswith("no_reversal.never")
    assert set(mon.atoms) == {"p0", "p1"}


def test_ltl_and_ctl_structure():
    model = loads("""
        blackboard { x: 0..3 = 0 }
        action a { x := any; return success }
        tree a
        spec l = ltl [] (x == 1 -> <> x == 0) && (x == 0 V x < 3) and (x > 0 W x == 0)
        spec c = ctl AG (x == 1 -> EF x == 0) and A[x < 3 U x == 3] and E[true U x == 2]
        spec t = ltl G true
    """)
    f = model.specs["l"].formula
    assert f.op == "and" and f.right.op == "W" and f.left.right.op == "R"
    c = model.specs["c"].formula
    assert isinstance(c.left.left, F.PathQ) and c.left.left.quant == "A"
    assert c.left.right.path.op == "U" and c.right.quant == "E"
    assert model.specs["t"].formula == F.UnOp("G", F.TRUE)


def test_views_are_generic():
    model = loads("""
        const OBST = {(1, 1)}
        blackboard { x: 0..3 = 0; y: 0..3 = 0 }
        action a { return success }
        tree a
        view grid { width = 4 height = 2 + 2 x = x y = y obstacles = OBST title = true }
    """)
    g = model.views["grid"]
    assert g["width"] == 4 and g["height"] == 4 and g["title"] is True
    assert g["x"] == m.Var("x", m.IntType(0, 3))
    assert g["obstacles"] == frozenset({(1, 1)})


def test_without_monitors():
    model = load(ROOT / "models" / "examples" / "design_drone.bt")
    stripped = model.without_monitors(["collision"])
    assert set(stripped.monitors) == {"loop"}
    body = stripped.node("guard").body
    assert [s.monitor for s in body if isinstance(s, m.MonitorStmt)] == ["loop"]
    assert len(model.node("guard").body) == 6, "the original model is unchanged"
    with pytest.raises(BtmError) as exc:
        model.without_monitors(["colision"])
    assert "collision" in exc.value.one_line() and "loop" in exc.value.one_line()


def test_comments_and_separators():
    model = loads("""
        // a comment
        blackboard { a: bool = true, b: bool = false; c: 0..1 = 0 }   # another
        action x { a := false; b := true
                   c := 1 }
        tree sequence { x }
    """)
    assert len(model.node("x").body) == 3


def test_case_exhaustive_over_a_set_domain_and_a_huge_range():
    loads("blackboard { x: {1, 5, 9} = 1  y: 0..3 = 0 }\n"
          "action a { y := case x { 1: 0, 5: 1, 9: 2 } return success }\ntree a\n")
    loads("blackboard { x: 0..1000 = 0  y: 0..3 = 0 }\n"
          "action a { y := case x { 0..10: 0, 11..1000000000: 1 } return success }\ntree a\n")
    with pytest.raises(BtmError, match="does not cover every value"):
        loads("blackboard { x: {1, 5, 9} = 1  y: 0..3 = 0 }\n"
              "action a { y := case x { 1: 0, 5: 1 } return success }\ntree a\n")
