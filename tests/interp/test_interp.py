"""Hand-computed ticks of the interpreter: every node type, decorator, memory
variant, statement kind and monitor policy (dsl/model.py docstrings)."""
from __future__ import annotations

import pytest
from randmodels import (BOOL, T, action, assign, binop, catalogue_monitor, check, choose, clamp,
                        if_, inset, ite, lit, make_model, neg, par, ret, sel, seq, status, var,
                        absv, not_)

from btm_verify.dsl import model as m
from btm_verify.interp import (Choice, EvalError, Interpreter, MissingChoice, MonitorStep,
                               NodeEnter, NodeExit, Returned, Skipped, Write, check_invariant,
                               explore, replay)
from btm_verify.interp.expr import evaluate

X = T(0, 5)
x = var("x", X)
b = var("b", BOOL)


def interp(root, variables=(("x", X, 0), ("b", BOOL, False)), monitors=None, **kw):
    decls = kw.pop("decls", ())
    model = make_model(root, variables, monitors=decls, **kw)
    return Interpreter(model, monitors or {})


def first(it):
    return next(iter(it.initial_states()))


def run(it, n, choices=None, state=None):
    """n ticks with fixed choices; returns the list of TickResults."""
    s = state or first(it)
    return replay(it, s, [choices or {}] * n)


def st(r, *ids):
    return tuple(r.statuses[i] for i in ids)


# --------------------------------------------------------------------------- expressions

@pytest.mark.parametrize("a,bb,q,r", [(7, 2, 3, 1), (-7, 2, -3, -1), (7, -2, -3, 1), (-7, -2, 3, -1),
                                      (0, 3, 0, 0), (6, -3, -2, 0)])
def test_div_truncates_mod_takes_dividend_sign(a, bb, q, r):
    A, B = lit(a), lit(bb)
    assert evaluate(binop("div", A, B), {}) == q
    assert evaluate(binop("mod", A, B), {}) == r


def test_division_by_zero_is_an_eval_error():
    with pytest.raises(EvalError):
        evaluate(binop("div", lit(1), var("z", T(0, 1))), {"z": 0})


def test_operators():
    vals = {"x": 3, "b": True, "mode": "go"}
    MODE = m.EnumType("Mode", ("idle", "go"))
    mode = var("mode", MODE)
    assert evaluate(binop("min", x, lit(1)), vals) == 1
    assert evaluate(binop("max", x, lit(4)), vals) == 4
    assert evaluate(absv(binop("-", lit(1), x)), vals) == 2
    assert evaluate(neg(x), vals) == -3
    assert evaluate(clamp(binop("*", x, lit(3)), 0, 5), vals) == 5
    assert evaluate(ite(b, lit(1), lit(2)), vals) == 1
    assert evaluate(binop("implies", lit(False), lit(False)), vals) is True
    assert evaluate(binop("implies", b, lit(False)), vals) is False
    assert evaluate(binop("iff", b, lit(False)), vals) is False
    assert evaluate(not_(b), vals) is False
    assert evaluate(m.InSet((x, mode), frozenset({(3, "go"), (1, "idle")})), vals) is True
    assert evaluate(m.InSet((x, mode), frozenset({(3, "idle")})), vals) is False
    assert evaluate(inset([x], {1, 2}), vals) is False
    assert evaluate(binop("==", mode, lit("go", MODE)), vals) is True
    table = m.Table("t", (X,), T(0, 9), {(3,): 7}, 0)
    call = m.TableCall("t", (x,), T(0, 9))
    assert evaluate(call, vals, tables={"t": table}) == 7
    assert evaluate(call, {"x": 4}, tables={"t": table}) == 0
    full = m.Table("f", (X,), T(0, 9), {(3,): 7}, None)
    with pytest.raises(EvalError):
        evaluate(m.TableCall("f", (x,), T(0, 9)), {"x": 4}, tables={"f": full})


# --------------------------------------------------------------------------- actions

def test_action_first_return_decides_and_later_statements_run():
    a = action("a",
               assign("a#0", "x", lit(1)),
               ret("a#1", ite(binop("==", x, lit(1)), lit("running"), lit("failure"))),
               assign("a#2", "x", lit(2)),
               ret("a#3", "failure"),
               assign("a#4", "b", binop("==", x, lit(2))))
    it = interp(a)
    r = it.tick(first(it), {})
    assert r.statuses == {"a": "running"}
    assert r.stages["x"] == (0, 1, 2)
    assert r.stages["b"] == (False, True)
    assert r.next_state["x"] == 2 and r.next_state["b"] is True
    assert [e for e in r.events if isinstance(e, Returned)] == [Returned("a", "a#1", "running")]
    assert [type(e) for e in r.events] == [NodeEnter, Write, Returned, Write, Write, NodeExit]
    assert r.events[1] == Write("x", 0, 1, "a", "a#0")


def test_action_without_return_succeeds_and_if_branches():
    a = action("a", if_("a#0", binop(">", x, lit(0)),
                        [assign("a#1", "b", lit(True))],
                        [assign("a#2", "x", lit(3)), ret("a#3", "failure")]))
    it = interp(a)
    r0, r1 = run(it, 2)
    assert r0.statuses["a"] == "failure" and r0.next_state["x"] == 3 and not r0.next_state["b"]
    assert r1.statuses["a"] == "success" and r1.next_state["b"] is True


def test_check_reads_latest_stage():
    tree = seq("s", action("a", assign("a#0", "x", lit(4))), check("c", binop("==", x, lit(4))))
    it = interp(tree)
    assert st(it.tick(first(it), {}), "s", "a", "c") == ("success", "success", "success")


def test_write_out_of_domain_is_an_error():
    it = interp(action("a", assign("a#0", "x", binop("+", x, lit(9)))))
    with pytest.raises(EvalError, match="out of the domain"):
        it.tick(first(it), {})


# --------------------------------------------------------------------------- composites

def counter_action(aid, cond_running):
    """x := x + 1 (clamped); returns running while cond_running holds (on the new x), else success."""
    return action(aid, assign(f"{aid}#0", "x", clamp(binop("+", x, lit(1)), 0, 5)),
                  ret(f"{aid}#1", ite(cond_running, lit("running"), lit("success"))))


def test_sequence_without_memory_restarts_from_first_child():
    first_ = action("a1", assign("a1#0", "b", not_(b)))            # success, toggles b
    second = counter_action("a2", binop("<", x, lit(2)))           # running at x=1, success at x=2
    third = action("a3", ret("a3#0", "failure"))
    it = interp(seq("s", first_, second, third))
    r0, r1 = run(it, 2)
    assert st(r0, "s", "a1", "a2", "a3") == ("running", "success", "running", None)
    assert st(r1, "s", "a1", "a2", "a3") == ("failure", "success", "success", "failure")
    assert r1.next_state["b"] is False  # a1 ran twice
    assert it.memory_domains() == {}


def test_sequence_with_memory_resumes_at_running_child():
    first_ = action("a1", assign("a1#0", "b", not_(b)))
    second = counter_action("a2", binop("<", x, lit(2)))
    third = action("a3", ret("a3#0", "failure"))
    it = interp(seq("s", first_, second, third, memory=True))
    r0, r1, r2 = run(it, 3)
    assert st(r0, "s", "a1", "a2", "a3") == ("running", "success", "running", None)
    assert r0.next_state.mem("s") == 1
    assert st(r1, "s", "a1", "a2", "a3") == ("failure", None, "success", "failure")
    assert r1.next_state["b"] is True  # a1 ran only once
    assert r1.next_state.mem("s") == 0
    assert st(r2, "s", "a1") == ("failure", "success")


def test_selector_without_memory():
    tree = sel("s", check("c1", b), counter_action("a2", binop("<", x, lit(2))),
               action("a3", assign("a3#0", "b", lit(True))))
    it = interp(tree)
    r0, r1, r2 = run(it, 3)
    assert st(r0, "s", "c1", "a2", "a3") == ("running", "failure", "running", None)
    assert st(r1, "s", "c1", "a2", "a3") == ("success", "failure", "success", None)
    assert st(r2, "s", "c1", "a2", "a3") == ("success", "failure", "success", None)
    it = interp(sel("s", check("c1", b), action("a3", ret("a3#0", "failure"))))
    assert st(it.tick(first(it), {}), "s", "c1", "a3") == ("failure", "failure", "failure")


def test_selector_with_memory_skips_earlier_children():
    # c1 becomes true after the first tick, but memory resumes at a2 anyway
    tree = sel("s", check("c1", b), action("a2", assign("a2#0", "b", lit(True)),
                                           ret("a2#1", ite(binop("<", x, lit(1)), lit("running"),
                                                           lit("failure")))),
               action("a3", assign("a3#0", "x", lit(1))), memory=True)
    it = interp(tree)
    r0, r1, r2 = run(it, 3)
    assert st(r0, "s", "c1", "a2", "a3") == ("running", "failure", "running", None)
    assert r0.next_state.mem("s") == 1
    assert st(r1, "s", "c1", "a2", "a3") == ("running", None, "running", None)
    assert r1.next_state.mem("s") == 1
    # still x == 0: a2 keeps running; now give x = 1 by hand
    s = r1.next_state.replace(vars={"x": 1})
    r = it.tick(s, {})
    assert st(r, "s", "c1", "a2", "a3") == ("success", None, "failure", "success")
    assert r.next_state.mem("s") == 0
    r = it.tick(r.next_state, {})
    assert st(r, "s", "c1") == ("success", "success")


def _three_children():
    return (check("p1", b),
            counter_action("p2", binop("<", x, lit(2))),
            action("p3", ret("p3#0", ite(b, lit("failure"), lit("success")))))


@pytest.mark.parametrize("policy,expect0,expect1", [
    ("success_on_all", "failure", "failure"),
    ("success_on_one", "failure", "failure"),  # py_trees SuccessOnOne: any failure fails
    ("success_on_one_or_all_fail", "success", "success"),
])
def test_parallel_policies(policy, expect0, expect1):
    it = interp(par("p", *_three_children(), policy=policy))
    r0 = it.tick(first(it), {})
    # b false: p1 failure, p2 running (x=1), p3 success
    assert st(r0, "p1", "p2", "p3") == ("failure", "running", "success")
    assert r0.statuses["p"] == expect0


def test_parallel_success_on_all_running_and_success():
    it = interp(par("p", counter_action("p1", binop("<", x, lit(2))), check("p2", lit(True))))
    r0, r1 = run(it, 2)
    assert st(r0, "p", "p1", "p2") == ("running", "running", "success")
    assert st(r1, "p", "p1", "p2") == ("success", "success", "success")
    it = interp(par("p", check("p1", lit(False)), check("p2", lit(False)), policy="success_on_one"))
    assert it.tick(first(it), {}).statuses["p"] == "failure"
    it = interp(par("p", check("p1", lit(False)), counter_action("p2", lit(True)),
                    policy="success_on_one_or_all_fail"))
    assert it.tick(first(it), {}).statuses["p"] == "running"
    it = interp(par("p", check("p1", lit(False)), check("p2", lit(False)),
                    policy="success_on_one_or_all_fail"))
    assert it.tick(first(it), {}).statuses["p"] == "failure"


# --------------------------------------------------------------------------- issue 10 regressions

def _leaf(name, st_):
    return action(name, ret(f"{name}#0", st_))


def test_issue10_success_on_one_success_and_failure_is_failure():
    it = interp(par("p", _leaf("s", "success"), _leaf("f", "failure"), policy="success_on_one"))
    assert it.tick(first(it), {}).statuses == {"p": "failure", "s": "success", "f": "failure"}


def test_issue10_success_on_one_failure_and_running_is_failure():
    it = interp(par("p", _leaf("f", "failure"), _leaf("r", "running"), policy="success_on_one"))
    assert it.tick(first(it), {}).statuses == {"p": "failure", "f": "failure", "r": "running"}


def test_issue10_success_on_one_success_and_running_is_success():
    it = interp(par("p", _leaf("s", "success"), _leaf("r", "running"), policy="success_on_one"))
    assert it.tick(first(it), {}).statuses["p"] == "success"


def test_issue10_finished_parallel_resets_running_memory_sequence():
    # parallel success_on_all { sequence memory { a1(S); a2(R) }; a3(F) }
    a1 = action("a1", ret("a1#0", "success"), assign("a1#1", "x", clamp(binop("+", x, lit(1)), 0, 5)))
    tree = par("p", seq("s", a1, _leaf("a2", "running"), memory=True), _leaf("a3", "failure"))
    it = interp(tree)
    r0, r1 = run(it, 2)
    assert st(r0, "p", "s", "a1", "a2", "a3") == ("failure", "running", "success", "running", "failure")
    assert r0.next_state.mem("s") == 0  # py_trees: Parallel.stop -> stop(INVALID) on the sequence
    assert st(r1, "s", "a1", "a2") == ("running", "success", "running")  # a1 runs again
    assert r1.next_state["x"] == 2


def test_issue10_finished_parallel_resets_repeat_count():
    # parallel success_on_all { a1(F); repeat 2 a2(S) }
    tree = par("p", _leaf("a1", "failure"), m.Repeat("r", "r", _leaf("a2", "success"), 2))
    it = interp(tree)
    r0, r1 = run(it, 2)
    assert st(r0, "p", "r", "a2") == ("failure", "running", "success")
    assert r0.next_state.mem("r") == 0
    assert st(r1, "p", "r", "a2") == ("failure", "running", "success")  # back at 0: running again


@pytest.mark.parametrize("target", ["success", "failure"])
def test_issue10_running_is_x_resets_the_running_child(target):
    inner = seq("s", _leaf("a1", "success"), _leaf("a2", "running"), memory=True)
    it = interp(m.Force("f", "f", inner, "running", target))
    r0, r1 = run(it, 2)
    assert st(r0, "f", "s", "a2") == (target, "running", "running")
    assert r0.next_state.mem("s") == 0
    assert st(r1, "a1", "a2") == ("success", "running")


def test_one_shot_keeps_its_latch_when_stopped():
    one = m.OneShot("o", "o", _leaf("a", "success"))
    it = interp(par("p", one, _leaf("f", "failure")))
    r0, r1 = run(it, 2)
    assert r0.next_state.mem("o") == "success"
    assert st(r1, "o", "a") == ("success", None)


def test_parallel_with_memory_does_not_retick_succeeded_children():
    counting = action("p1", assign("p1#0", "b", not_(b)))  # success; toggles b each time it runs
    slow = counter_action("p2", binop("<", x, lit(3)))
    it = interp(par("p", counting, slow, memory=True))
    r0, r1, r2, r3 = run(it, 4)
    assert st(r0, "p", "p1", "p2") == ("running", "success", "running")
    assert r0.next_state.mem("p") == (True, False)
    assert st(r1, "p", "p1", "p2") == ("running", None, "running")
    assert st(r2, "p", "p1", "p2") == ("success", None, "success")
    assert r2.next_state.mem("p") == (False, False)
    assert r2.next_state["b"] is True  # p1 ran once in the whole run
    assert st(r3, "p", "p1") == ("success", "success")
    # without memory p1 runs every tick
    it = interp(par("p", counting, slow))
    rs = run(it, 3)
    assert [r.statuses["p1"] for r in rs] == ["success"] * 3
    assert rs[-1].next_state["b"] is True  # toggled 3 times


# --------------------------------------------------------------------------- decorators

@pytest.mark.parametrize("child_status,inv", [("success", "failure"), ("failure", "success"),
                                              ("running", "running")])
def test_inverter(child_status, inv):
    it = interp(m.Inverter("i", "i", action("a", ret("a#0", child_status))))
    assert it.tick(first(it), {}).statuses == {"i": inv, "a": child_status}


@pytest.mark.parametrize("src,dst,child,out", [
    ("failure", "success", "failure", "success"),
    ("failure", "success", "running", "running"),
    ("running", "failure", "running", "failure"),
    ("success", "running", "success", "running"),
    ("success", "running", "failure", "failure"),
])
def test_force(src, dst, child, out):
    it = interp(m.Force("f", "f", action("a", ret("a#0", child)), src, dst))
    assert it.tick(first(it), {}).statuses["f"] == out


def test_repeat_counts_successes():
    # child: success when b, running when not b; toggles b after deciding
    child = action("a", ret("a#0", ite(b, lit("success"), lit("running"))), assign("a#1", "b", not_(b)))
    it = interp(m.Repeat("r", "r", child, 2), variables=(("x", X, 0), ("b", BOOL, True)))
    rs = run(it, 5)
    assert [r.statuses["a"] for r in rs] == ["success", "running", "success", "running", "success"]
    assert [r.statuses["r"] for r in rs] == ["running", "running", "success", "running", "running"]
    assert [r.next_state.mem("r") for r in rs] == [1, 1, 0, 0, 1]


def test_repeat_failure_resets_and_n1():
    child = action("a", ret("a#0", ite(binop("==", x, lit(1)), lit("failure"), lit("success"))),
                   assign("a#1", "x", clamp(binop("+", x, lit(1)), 0, 5)))
    it = interp(m.Repeat("r", "r", child, 3))
    r0, r1, r2 = run(it, 3)
    assert (r0.statuses["r"], r0.next_state.mem("r")) == ("running", 1)
    assert (r1.statuses["r"], r1.next_state.mem("r")) == ("failure", 0)
    assert (r2.statuses["r"], r2.next_state.mem("r")) == ("running", 1)
    it = interp(m.Repeat("r", "r", action("a"), 1))
    assert it.tick(first(it), {}).statuses["r"] == "success"


def test_one_shot_latches_first_completion():
    child = counter_action("a", binop("<", x, lit(2)))
    it = interp(m.OneShot("o", "o", child))
    r0, r1, r2 = run(it, 3)
    assert st(r0, "o", "a") == ("running", "running") and r0.next_state.mem("o") == "pending"
    assert st(r1, "o", "a") == ("success", "success") and r1.next_state.mem("o") == "success"
    assert st(r2, "o", "a") == ("success", None) and r2.next_state["x"] == 2
    it = interp(m.OneShot("o", "o", action("a", ret("a#0", "failure"))))
    rs = run(it, 2)
    assert [st(r, "o", "a") for r in rs] == [("failure", "failure"), ("failure", None)]


def test_memory_forgotten_when_not_ticked():
    # selector: c (true iff b) pre-empts a memory sequence that was running
    inner = seq("s", check("c0", lit(True)), counter_action("a", lit(True)), memory=True)
    rep = m.Repeat("r", "r", action("a2"), 3)
    one = m.OneShot("o", "o", action("a3"))
    tree = sel("top", check("c", b), inner)
    it = interp(par("p", tree, rep, one))
    s0 = first(it)
    r0 = it.tick(s0, {})
    assert r0.next_state.memory_dict() == {"s": 1, "r": 1, "o": "success"}
    r1 = it.tick(r0.next_state.replace(vars={"b": True}), {})
    assert r1.statuses["s"] is None
    assert r1.next_state.memory_dict() == {"s": 0, "r": 2, "o": "success"}


# --------------------------------------------------------------------------- prerequisite, environment

def test_prerequisite_false_skips_tree_but_environment_runs():
    E = T(0, 1)
    tree = m.Repeat("r", "r", counter_action("a", lit(False)), 2)
    env = (choose("env#0", "e", (0, 1), choice="e_next"),
           assign("env#1", "b", binop("==", x, lit(1))))
    it = interp(tree, variables=(("x", X, 0), ("b", BOOL, False), ("e", E, 1, True)),
                environment=env, prerequisite=binop("==", var("e", E), lit(1)))
    r0 = it.tick(first(it), {"e_next": 0})
    assert r0.ticked and r0.statuses == {"r": "running", "a": "success"}
    assert r0.next_state.mem("r") == 1
    assert r0.next_state["b"] is True  # environment read the tick's stage x = 1
    assert r0.events[-3:] == (Choice("e_next", 0, None, "env#0"), Write("e", 1, 0, None, "env#0"),
                              Write("b", False, True, None, "env#1"))
    r1 = it.tick(r0.next_state, {"e_next": 1})
    assert not r1.ticked and set(r1.statuses.values()) == {None}
    assert r1.events[0] == Skipped()
    assert r1.next_state.mem("r") == 0  # not ticked: forgotten (NodeMemory)
    assert r1.next_state["e"] == 1 and r1.next_state["x"] == 1
    assert r1.choices == {"e_next": 1}


def test_choices_missing_partitioned_and_checked():
    tree = action("a", choose("a#0", "x", (1, 2, 3), choice="cx"),
                  if_("a#1", binop("==", x, lit(2)), [choose("a#2", "b", (True,), choice="cb")]))
    it = interp(tree)
    assert it.choice_domains() == {"cx": (1, 2, 3), "cb": (True,)}
    with pytest.raises(MissingChoice):
        it.tick(first(it), {})
    r = it.tick(first(it), {"cx": 1})  # cb is not read
    assert r.choices == {"cx": 1}
    assert [e for e in r.events if isinstance(e, Choice)] == [Choice("cx", 1, "a", "a#0")]
    succ = list(it.successors(first(it)))
    assert [tuple(sorted(c.items())) for c, _ in succ] == [
        (("cx", 1),), (("cb", True), ("cx", 2)), (("cx", 3),)]
    from btm_verify.errors import BtmError
    with pytest.raises(BtmError, match="not one of"):
        it.tick(first(it), {"cx": 5})


def test_initial_states_product():
    it = interp(action("a"), variables=(("x", T(0, 2), None), ("b", BOOL, None, False, (True,))))
    states = sorted((s["x"], s["b"]) for s in it.initial_states())
    assert states == [(0, True), (1, True), (2, True)]


# --------------------------------------------------------------------------- monitors

V = m.VERDICT
VARS_MON = (("x", X, 0), ("b", BOOL, False), ("verdict", V, "unknown"))


def mon_model(kind, mode, reset, encoding, atom):
    decl = m.MonitorDecl("mon", None, {"p0": atom, "p1": atom})
    tree = action("a", m.MonitorStmt("a#0", "verdict", "mon", mode, reset),
                  assign("a#1", "b", binop("==", var("verdict", V), lit("unsafe"))))
    return interp(tree, variables=VARS_MON, decls=[decl],
                  monitors={"mon": catalogue_monitor(kind, "mon", encoding)})


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("mode,reset,kept_is_initial", [
    ("test", "no_reset", True), ("test", "reset", True),
    ("commit", "no_reset", False), ("commit", "reset", True), ("commit", "reset_on_failure", True),
])
def test_monitor_unsafe_verdict_and_reset(encoding, mode, reset, kept_is_initial):
    it = mon_model("always", mode, reset, encoding, binop(">", x, lit(0)))  # G x > 0, x = 0
    s0 = first(it)
    init = s0.mon("mon")
    r = it.tick(s0, {})
    step = r.monitor_steps()[0]
    assert step.verdict == "unsafe" and step.before == init and step.valuation == (("p0", False), ("p1", False))
    assert r.next_state["verdict"] == "unsafe" and r.next_state["b"] is True  # later stmt reads it
    assert (r.next_state.mon("mon") == init) == kept_is_initial
    assert step.kept == r.next_state.mon("mon")


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("reset,kept_is_initial", [("reset", True), ("reset_on_failure", False),
                                                   ("no_reset", False)])
def test_monitor_safe_verdict_and_reset(encoding, reset, kept_is_initial):
    it = mon_model("eventually", "commit", reset, encoding, binop("==", x, lit(0)))  # F x == 0
    s0 = first(it)
    r = it.tick(s0, {})
    assert r.monitor_steps()[0].verdict == "safe"
    assert (r.next_state.mon("mon") == s0.mon("mon")) == kept_is_initial


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_monitor_atoms_read_current_stage_and_test_does_not_advance(encoding):
    # response: G (p0 -> X p1) with p0 = (x == 1), p1 = (x == 3)
    decl = m.MonitorDecl("mon", None, {"p0": binop("==", x, lit(1)), "p1": binop("==", x, lit(3))})
    tree = action("a",
                  assign("a#0", "x", clamp(binop("+", x, lit(1)), 0, 5)),
                  m.MonitorStmt("a#1", "verdict", "mon", "test", "no_reset"),
                  m.MonitorStmt("a#2", "verdict", "mon", "commit", "no_reset"))
    it = interp(tree, variables=VARS_MON, decls=[decl],
                monitors={"mon": catalogue_monitor("response", "mon", encoding)})
    rs = run(it, 2)
    # tick 0: x becomes 1 → p0 seen (pending); tick 1: x becomes 2, not 3 → unsafe
    assert [st.verdict for st in rs[0].monitor_steps()] == ["unknown", "unknown"]
    t0, c0 = rs[0].monitor_steps()
    assert t0.kept == t0.before and c0.kept == c0.after
    assert c0.before == t0.before  # the test did not advance
    assert [st.verdict for st in rs[1].monitor_steps()] == ["unsafe", "unsafe"]
    assert rs[1].stages["verdict"] == ("unknown", "unsafe", "unsafe")


def test_missing_monitor_object_is_an_error():
    from btm_verify.errors import BtmError
    decl = m.MonitorDecl("mon", None, {"p0": b})
    tree = action("a", m.MonitorStmt("a#0", "verdict", "mon", "test", "no_reset"))
    with pytest.raises(BtmError, match="was not built"):
        interp(tree, variables=VARS_MON, decls=[decl], monitors={})


# --------------------------------------------------------------------------- specs, exploration, replay

def test_holds_node_status_atoms():
    it = interp(sel("s", check("c", b), action("a", ret("a#0", "running"))))
    s0 = first(it)
    r = it.tick(s0, {})
    assert it.holds(status("running", "a"), s0, r)
    assert it.holds(status("failure", "c"), s0, r)
    assert it.holds(status("active", "a"), s0, r)
    assert not it.holds(status("success", "s"), s0, r)
    r2 = it.tick(s0.replace(vars={"b": True}), {})
    assert not it.holds(status("active", "a"), s0, r2)
    assert it.holds(binop("==", x, lit(0)), s0)  # pre-tick values


def test_check_invariant_shortest_counterexample_replays():
    tree = action("a", assign("a#0", "x", clamp(binop("+", x, lit(1)), 0, 5)),
                  ret("a#1", ite(binop("==", x, lit(4)), lit("failure"), lit("success"))))
    it = interp(tree)
    assert len(explore(it)) == 6
    assert check_invariant(it, binop("<=", x, lit(5))) is None
    cex = check_invariant(it, not_(status("failure", "a")))
    assert [s["x"] for s, _, _ in cex] == [0, 1, 2, 3]
    assert cex[-1][2].statuses["a"] == "failure"
    rs = replay(it, cex[0][0], [c for _, c, _ in cex])
    assert [r.next_state for r in rs[:-1]] == [s for s, _, _ in cex[1:]]
    assert rs[-1].statuses == cex[-1][2].statuses


def test_interp_does_not_import_the_lowering():
    """The oracle must not share code with what it checks (docs/architecture.md dependency rules)."""
    import subprocess
    import sys
    code = ("import sys, btm_verify.interp, btm_verify.interp.render, btm_verify.commands.simulate\n"
            "bad = [n for n in sys.modules if n.split('.')[:2] in "
            "(['btm_verify', 'ir'], ['btm_verify', 'smv'], ['btm_verify', 'traces'])]\n"
            "print(bad); sys.exit(1 if bad else 0)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


def test_check_ltl_on_a_counter_with_an_environment():
    from btm_verify.interp import check_ltl
    from btm_verify.ltl.formula import Atom, UnOp, BinOp
    E = T(0, 1)
    e = var("e", E)
    # x counts to 3 and stays; a fails exactly when it sees x == 3 (before writing)
    tree = action("a", ret("a#0", ite(binop("==", x, lit(3)), lit("failure"), lit("success"))),
                  assign("a#1", "x", clamp(binop("+", x, lit(1)), 0, 3)))
    it = interp(tree, variables=(("x", X, 0), ("e", E, 0, True)),
                environment=[choose("env#0", "e", (0, 1), choice="ce")])
    G = lambda f: UnOp("G", f)
    F = lambda f: UnOp("F", f)
    at = lambda expr: Atom(expr)
    assert check_ltl(it, G(F(at(binop("==", x, lit(3)))))) is None
    assert check_ltl(it, F(G(at(status("failure", "a"))))) is None
    lasso = check_ltl(it, G(F(at(binop("==", x, lit(0))))))
    assert lasso is not None and all(s["x"] == 3 for s, _, _ in lasso.loop)
    lasso = check_ltl(it, G(F(at(binop("==", e, lit(1))))))   # the environment may never say 1
    assert lasso is not None and all(c == {"ce": 0} for _, c, _ in lasso.loop)
    # the lasso is a real run: prefix + loop replays, and the loop closes
    run_ = lasso.prefix + lasso.loop
    rs = replay(it, run_[0][0], [c for _, c, _ in run_])
    assert [r.next_state for r in rs[:-1]] == [s for s, _, _ in run_[1:]]
    assert rs[-1].next_state == lasso.loop[0][0]
    # X reads the next tick: after a success of a, x has grown
    nxt = G(BinOp("implies", at(binop("==", x, lit(1))), UnOp("X", at(binop("==", x, lit(2))))))
    assert check_ltl(it, nxt) is None
    bad = G(BinOp("implies", at(binop("==", x, lit(1))), UnOp("X", at(binop("==", x, lit(1))))))
    assert check_ltl(it, bad) is not None
