"""Lowered models checked by the real NuSMV: every node type, memory variant,
decorator, monitor encoding, monitor mode and reset policy, with specs whose
verdicts are known by hand (each model has specs that hold and specs that
are violated, so every test can fail both ways)."""
from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from btm_verify.dsl import model as M
from btm_verify.ltl import formula as L
from btm_verify.ltl.buchi import Buchi
from btm_verify.ltl.guards import TRUE_GUARD
from btm_verify.monitors.base import DfaMonitor, SubsetMonitor
from test_smv_support import (
    BOOL, F, G, STATUS, VERDICT, I, Xf, atom, b, inv, lit, lower_render, ltl, make_model, ret, status, var,
    variable, verdicts,
)

pytestmark = pytest.mark.engine

X4 = I(0, 3)
x = var("x", X4)
t = var("t", BOOL)


def not_(e):
    return M.Unary("not", e, BOOL)


def inc(sid, v="x", mod=4):
    vv = var(v, I(0, mod - 1))
    return M.Assign(sid, v, M.Binary("mod", M.Binary("+", vv, lit(1), I(1, mod)), lit(mod), I(0, mod - 1)))


def action(aid, *body):
    return M.Action(aid, aid, tuple(body))


def toggle(aid, then="running", other="success", tv="t"):
    """tv := not tv; return tv ? then : other — `then` on every other tick, starting with the first."""
    tt = var(tv, BOOL)
    return action(aid, M.Assign(f"{aid}#1", tv, not_(tt)),
                  M.Return(f"{aid}#2", M.Ite(tt, lit(then, STATUS), lit(other, STATUS), STATUS)))


def st(s, n):
    return atom(status(s, n))


def implies(a, c):
    return b("implies", a, c)


def iff(a, c):
    return b("iff", a, c)


def always_fails():
    return M.Check("A", "A", b("and", t, not_(t)))  # not a literal: the lowering cannot fold it


# --------------------------------------------------------------- composites


@pytest.mark.parametrize("memory", [False, True])
def test_sequence(nusmv, memory):
    root = M.Sequence("seq", "seq", (action("A", inc("A#1"), ret("A#2", "success")), toggle("B")), memory=memory)
    m = make_model(root, [variable("t", BOOL, False), variable("x", X4, 0)], specs=[
        ltl("resume", G(L.BinOp("implies", st("running", "B"), Xf(L.Not(st("active", "A")))))),
        inv("a_always", status("active", "A")),
        inv("seq_is_b", iff(status("running", "seq"), status("running", "B"))),
        inv("never_running", not_(status("running", "seq"))),
    ])
    got = verdicts(nusmv, m)
    assert got == {"resume": memory, "a_always": not memory, "seq_is_b": True, "never_running": False}


@pytest.mark.parametrize("memory", [False, True])
def test_selector(nusmv, memory):
    root = M.Selector("sel", "sel", (always_fails(), toggle("B", "running", "failure")), memory=memory)
    m = make_model(root, [variable("t", BOOL, False)], specs=[
        ltl("resume", G(L.BinOp("implies", st("running", "B"), Xf(L.Not(st("active", "A")))))),
        inv("a_always", status("active", "A")),
        inv("never_success", not_(status("success", "sel"))),
        inv("never_failure", not_(status("failure", "sel"))),
    ])
    got = verdicts(nusmv, m)
    assert got == {"resume": memory, "a_always": not memory, "never_success": True, "never_failure": False}


@pytest.mark.parametrize("memory", [False, True])
def test_parallel_success_on_all(nusmv, memory):
    root = M.Parallel("par", "par", (action("C1", ret("C1#1", "success")), toggle("C2")), "success_on_all", memory)
    m = make_model(root, [variable("t", BOOL, False)], specs=[
        ltl("skip_done", G(L.BinOp("implies", st("running", "par"), Xf(L.Not(st("active", "C1")))))),
        inv("c1_always", status("active", "C1")),
        inv("par_is_c2", iff(status("running", "par"), status("running", "C2"))),
        inv("never_success", not_(status("success", "par"))),
    ])
    got = verdicts(nusmv, m)
    assert got == {"skip_done": memory, "c1_always": not memory, "par_is_c2": True, "never_success": False}


def test_parallel_policies(nusmv):
    """btm-verify's own success_on_one_or_all_fail (the old success_on_one) and success_on_all."""
    one = M.Parallel("one", "one", (action("S1", ret("S1#1", "success")), toggle("T1", "running", "failure", "t1")),
                     "success_on_one_or_all_fail")
    fails = M.Parallel("fails", "fails", (toggle("T2", "running", "failure", "t2"),
                                          action("F2", ret("F2#1", "failure"))), "success_on_one_or_all_fail")
    allp = M.Parallel("allp", "allp", (action("S3", ret("S3#1", "success")), action("F3", ret("F3#1", "failure"))))
    root = M.Parallel("root", "root", (one, fails, allp), "success_on_all")
    t2 = var("t2", BOOL)
    m = make_model(root, [variable("t1", BOOL, False), variable("t2", BOOL, False)], specs=[
        inv("one_succeeds", status("success", "one")),
        inv("fails_runs_iff", iff(status("running", "fails"), not_(t2))),
        inv("fails_runs_iff_wrong", iff(status("running", "fails"), t2)),
        inv("fails_never_succeeds", not_(status("success", "fails"))),
        inv("all_fails", status("failure", "allp")),
        inv("all_succeeds", status("success", "allp")),
    ])
    # t2 in state i is the value before tick i; T2 flips it first, so running <-> !t2
    got = verdicts(nusmv, m)
    assert got == {"one_succeeds": True, "fails_runs_iff": True, "fails_runs_iff_wrong": False,
                   "fails_never_succeeds": True,
                   "all_fails": True, "all_succeeds": False}


# --------------------------------------------------------------- decorators


def test_inverter_and_force(nusmv):
    small = M.Check("small", "small", b("<", x, lit(2)))
    small2 = M.Check("small2", "small2", b("<", x, lit(2)))
    inv_n = M.Inverter("inv", "inv", small)
    force = M.Force("force", "force", small2, "failure", "running")
    root = M.Parallel("root", "root", (inv_n, force, action("count", inc("count#1"))))
    m = make_model(root, [variable("x", X4, 0)], specs=[
        inv("inv_ok", iff(status("success", "inv"), b(">=", x, lit(2)))),
        inv("inv_always", status("success", "inv")),
        inv("force_ok", iff(status("running", "force"), b(">=", x, lit(2)))),
        inv("force_no_failure", not_(status("failure", "force"))),
        inv("force_always_success", status("success", "force")),
    ])
    assert verdicts(nusmv, m) == {"inv_ok": True, "inv_always": False, "force_ok": True,
                                  "force_no_failure": True, "force_always_success": False}


def test_repeat(nusmv):
    rep = M.Repeat("rep", "rep", action("work", inc("work#1"), ret("work#2", "success")), 3)
    m = make_model(rep, [variable("x", X4, 0)], specs=[
        ltl("pattern", G(L.BinOp("implies", st("success", "rep"),
                                 Xf(L.BinOp("and", st("running", "rep"),
                                            Xf(L.BinOp("and", st("running", "rep"), Xf(st("success", "rep"))))))))),
        ltl("first_two_running", L.BinOp("and", st("running", "rep"), Xf(st("running", "rep")))),
        ltl("third_success", Xf(Xf(st("success", "rep")))),
        inv("never_success", not_(status("success", "rep"))),
        inv("never_failure", not_(status("failure", "rep"))),
    ])
    assert verdicts(nusmv, m) == {"pattern": True, "first_two_running": True, "third_success": True,
                                  "never_success": False, "never_failure": True}


def test_repeat_child_failure(nusmv):
    rep = M.Repeat("rep", "rep", toggle("half", "success", "failure"), 2)
    m = make_model(rep, [variable("t", BOOL, False)], specs=[
        inv("fail_is_child", iff(status("failure", "rep"), status("failure", "half"))),
        inv("never_success", not_(status("success", "rep"))),  # success, failure, success, ...: count restarts
    ])
    assert verdicts(nusmv, m) == {"fail_is_child": True, "never_success": True}


@pytest.mark.parametrize("child_runs_first", [False, True])
def test_one_shot(nusmv, child_runs_first):
    bump = M.Assign("w#1", "x", M.Ite(b("<", x, lit(3)), M.Binary("+", x, lit(1), I(1, 4)), x, X4))
    if child_runs_first:
        child = action("w", bump, M.Assign("w#2", "t", not_(t)),
                       M.Return("w#3", M.Ite(t, lit("running", STATUS), lit("success", STATUS), STATUS)))
    else:
        child = action("w", bump, ret("w#2", "success"))
    m = make_model(M.OneShot("once", "once", child), [variable("x", X4, 0), variable("t", BOOL, False)], specs=[
        inv("le1", b("<=", x, lit(1))),
        inv("le2", b("<=", x, lit(2))),
        ltl("done", F(G(L.BinOp("and", st("success", "once"), L.Not(st("active", "w")))))),
    ])
    assert verdicts(nusmv, m) == {"le1": not child_runs_first, "le2": True, "done": True}


# --------------------------------------------------------------- statements, prerequisite, environment


def test_prerequisite_and_environment(nusmv):
    p = var("p", BOOL)
    e = var("e", X4)
    root = action("a", inc("a#1"))
    m = make_model(root, [variable("x", X4, 0), variable("p", BOOL, None, env=True), variable("e", X4, 0, env=True)],
                   environment=[M.Choose("env#1", "p", (False, True), "power"), M.Assign("env#2", "e", x)],
                   prerequisite=p, specs=[
        inv("active_iff_p", iff(status("active", "a"), p)),
        ltl("frozen", G(L.BinOp("implies", atom(b("and", not_(p), b("==", x, lit(2)))), Xf(atom(b("==", x, lit(2))))))),
        inv("env_sees_stage", b("==", e, x)),
        inv("never3", b("!=", x, lit(3))),
    ])
    assert verdicts(nusmv, m) == {"active_iff_p": True, "frozen": True, "env_sees_stage": True, "never3": False}


def test_if_return_and_choice(nusmv):
    y = var("y", X4)
    body = (
        M.If("a#1", b("<", x, lit(2)), (M.Return("a#2", lit("running", STATUS)),), ()),
        inc("a#3"),  # statements after a return still run
        M.Choose("a#4", "y", (1, 3), "pick"),
        M.If("a#5", b("==", y, lit(3)), (M.Assign("a#6", "z", lit(True)),), (M.Assign("a#7", "z", lit(False)),)),
        M.Return("a#8", lit("failure", STATUS)),
    )
    m = make_model(action("a", *body), [variable("x", X4, 0), variable("y", X4, 1), variable("z", BOOL, False)],
                   specs=[
        inv("running_iff", iff(status("running", "a"), b("<", x, lit(2)))),
        inv("failure_else", iff(status("failure", "a"), b(">=", x, lit(2)))),
        inv("x_lt3", b("<", x, lit(3))),
        inv("y_odd", b("or", b("==", y, lit(1)), b("==", y, lit(3)))),
        inv("y_is_1", b("==", y, lit(1))),
        inv("z_iff_y3", iff(var("z", BOOL), b("==", y, lit(3)))),
    ])
    assert verdicts(nusmv, m) == {"running_iff": True, "failure_else": True, "x_lt3": False, "y_odd": True,
                                  "y_is_1": False, "z_iff_y3": True}


# --------------------------------------------------------------- monitors


def p0(cube_pol):
    return (frozenset({("p0", cube_pol)}),)


def g_not(encoding):
    """G !p0."""
    if encoding == "dfa":
        return DfaMonitor("m", ("p0",), 2, 0, ((0, p0(False), 0), (0, p0(True), 1), (1, TRUE_GUARD, 1)),
                          ("unknown", "unsafe"))
    bu = Buchi(("p0",), ["accept_init"], "accept_init", frozenset(["accept_init"]),
               [("accept_init", p0(False), "accept_init")])
    return SubsetMonitor("m", ("p0",), bu)


def f_reach(encoding):
    """F p0."""
    if encoding == "dfa":
        return DfaMonitor("m", ("p0",), 2, 0, ((0, p0(True), 1), (0, p0(False), 0), (1, TRUE_GUARD, 1)),
                          ("unknown", "safe"))
    bu = Buchi(("p0",), ["T0_init", "accept_all"], "T0_init", frozenset(["accept_all"]),
               [("T0_init", p0(True), "accept_all"), ("T0_init", TRUE_GUARD, "T0_init"),
                ("accept_all", TRUE_GUARD, "accept_all")])
    return SubsetMonitor("m", ("p0",), bu)


def monitor_model(cond, mode, reset, specs):
    decl = M.MonitorDecl("m", L.UnOp("G", L.Atom("p0")), {"p0": cond})
    body = (inc("a#1"), M.MonitorStmt("a#2", "v", "m", mode, reset))
    return make_model(action("a", *body), [variable("x", X4, 0), variable("v", VERDICT, "unknown")],
                      monitors={"m": decl}, specs=specs)


v = var("v", VERDICT)


def is_(verdict):
    return b("==", v, lit(verdict, VERDICT))


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("mode,reset", [("test", "no_reset"), ("commit", "no_reset"),
                                        ("commit", "reset_on_failure"), ("commit", "reset")])
def test_monitor_safety_formula(nusmv, encoding, mode, reset):
    x3 = b("==", x, lit(3))
    m = monitor_model(x3, mode, reset, [inv("sees_3", iff(is_("unsafe"), x3)), inv("never_unsafe", b("!=", v, lit("unsafe", VERDICT)))])
    sticky = mode == "commit" and reset == "no_reset"
    assert verdicts(nusmv, m, {"m": g_not(encoding)}) == {"sees_3": not sticky, "never_unsafe": False}


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("mode,reset", [("test", "no_reset"), ("commit", "no_reset"),
                                        ("commit", "reset_on_failure"), ("commit", "reset")])
def test_monitor_reach_formula(nusmv, encoding, mode, reset):
    x2 = b("==", x, lit(2))
    m = monitor_model(x2, mode, reset, [inv("safe_at_2", iff(is_("safe"), x2)),
                                        ltl("stays_safe", F(G(atom(is_("safe"))))),
                                        inv("never_unsafe", b("!=", v, lit("unsafe", VERDICT)))])
    sticky = mode == "commit" and reset != "reset"
    assert verdicts(nusmv, m, {"m": f_reach(encoding)}) == {"safe_at_2": not sticky, "stays_safe": sticky,
                                                            "never_unsafe": True}


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
@pytest.mark.parametrize("middle", ["commit", "test"])
def test_several_statements_on_one_monitor_per_tick(nusmv, encoding, middle):
    flag = var("flag", BOOL)
    decl = M.MonitorDecl("m", L.UnOp("G", L.Not(L.Atom("p0"))), {"p0": flag})
    body = (M.Assign("a#1", "flag", lit(True)),
            M.MonitorStmt("a#2", "v1", "m", "test", "no_reset"),
            M.MonitorStmt("a#3", "v2", "m", middle, "no_reset"),
            M.Assign("a#4", "flag", lit(False)),
            M.MonitorStmt("a#5", "v3", "m", "test", "no_reset"))
    vs = [variable("flag", BOOL, False)] + [variable(n, VERDICT, "unsafe") for n in ("v1", "v2", "v3")]
    m = make_model(action("a", *body), vs, monitors={"m": decl}, specs=[
        inv("v1_unsafe", b("==", var("v1", VERDICT), lit("unsafe", VERDICT))),
        inv("v3_unsafe", b("==", var("v3", VERDICT), lit("unsafe", VERDICT))),
    ])
    assert verdicts(nusmv, m, {"m": g_not(encoding)}) == {"v1_unsafe": True, "v3_unsafe": middle == "commit"}


def test_without_monitor(nusmv):
    x3 = b("==", x, lit(3))
    m = monitor_model(x3, "commit", "no_reset", [inv("never_unsafe", b("!=", v, lit("unsafe", VERDICT))),
                                                 inv("stays_unknown", is_("unknown"))])
    assert verdicts(nusmv, m, {"m": g_not("dfa")}) == {"never_unsafe": False, "stays_unknown": False}
    stripped = m.without_monitors(["m"])
    ts, text = lower_render(stripped, {})
    assert "m_step" not in text and not ts.monitors
    assert verdicts(nusmv, stripped, {}) == {"never_unsafe": True, "stays_unknown": True}


# --------------------------------------------------------------- arithmetic and tables


def c_div(a, b):
    return int(a / b)


def c_mod(a, b):
    return int(math.fmod(a, b))


@pytest.mark.parametrize("dlo,dhi", [(1, 3), (-3, -1)])
def test_div_mod_on_negatives(nusmv, dlo, dhi):
    A, D = I(-7, 7), I(dlo, dhi)
    a, d = var("a", A), var("d", D)
    keys = [(i, j) for i in range(-7, 8) for j in range(dlo, dhi + 1)]
    out = I(-7, 7)

    def table(name, fn):
        return M.Table(name, (A, D), out, {k: fn(*k) for k in keys}, None)

    tables = {t.name: t for t in (table("tdiv", c_div), table("tmod", c_mod),
                                  table("fdiv", lambda i, j: i // j), table("fmod", lambda i, j: i % j))}

    def call(name):
        return M.TableCall(name, (a, d), out)

    def eq(op, name):
        return b("==", M.Binary(op, a, d, out), call(name))

    m = make_model(action("idle", ret("idle#1", "success")), [variable("a", A, None), variable("d", D, None)],
                   tables=tables, specs=[inv("div_c", eq("div", "tdiv")), inv("mod_c", eq("mod", "tmod")),
                                         inv("div_floor", eq("div", "fdiv")), inv("mod_floor", eq("mod", "fmod"))])
    assert verdicts(nusmv, m) == {"div_c": True, "mod_c": True, "div_floor": False, "mod_floor": False}


@pytest.mark.parametrize("rows", [8, 64])
def test_table_lookup_define_and_invar(nusmv, rows):
    T = I(0, rows - 1)
    tv = var("k", T)
    table = M.Table("f", (T,), I(0, 4), {(i,): (i * 3) % 5 for i in range(rows)}, None)
    expected = M.Binary("mod", M.Binary("*", tv, lit(3), I(0, 3 * rows)), lit(5), I(0, 4))
    body = (M.Choose("a#1", "k", tuple(range(rows)), "k"), M.Assign("a#2", "r", M.TableCall("f", (tv,), I(0, 4))))
    m = make_model(action("a", *body), [variable("k", T, 0), variable("r", I(0, 4), 0)], tables={"f": table}, specs=[
        inv("lookup", b("==", M.TableCall("f", (tv,), I(0, 4)), expected)),
        inv("not_const", b("==", M.TableCall("f", (tv,), I(0, 4)), lit(0))),
        ltl("latched", G(atom(b("==", var("r", I(0, 4)), lit(0))))),
    ])
    ts, text = lower_render(m)
    assert bool(ts.aux_vars) == (rows >= 32)
    assert verdicts(nusmv, m) == {"lookup": True, "not_const": False, "latched": False}


def test_inset_compaction_is_exact(nusmv):
    import random

    rnd = random.Random(5)
    P = I(0, 9)
    cells = frozenset((rnd.randrange(10), rnd.randrange(10)) for _ in range(30))
    px, py = var("px", P), var("py", P)
    explicit = lit(False)
    for (i, j) in sorted(cells):
        explicit = b("or", explicit, b("and", b("==", px, lit(i)), b("==", py, lit(j))))
    m = make_model(action("idle", ret("idle#1", "success")), [variable("px", P, None), variable("py", P, None)], specs=[
        inv("same", iff(M.InSet((px, py), cells), explicit)),
        inv("differs", iff(M.InSet((px, py), cells - {min(cells)}), explicit)),
    ])
    assert verdicts(nusmv, m) == {"same": True, "differs": False}


# --------------------------------------------------------------- names


def test_reserved_and_odd_names(nusmv):
    Dir = M.EnumType("Dir", ("X", "next", "left", "count"))
    cnt, xx, succ = var("count", X4), var("X", BOOL), var("success", BOOL)
    d = var("dir", Dir)
    body = (M.Assign("act#1", "count", M.Binary("mod", M.Binary("+", cnt, lit(1), I(1, 4)), lit(4), X4)),
            M.Assign("act#2", "X", not_(xx)), M.Assign("act#3", "success", lit(True)),
            M.Assign("act#4", "dir", M.Ite(xx, lit("X", Dir), lit("next", Dir), Dir)))
    root = M.Sequence("root@2", "root", (action("act#9", *body), M.Check("G", "G", xx)))
    m = make_model(root, [variable("count", X4, 0), variable("X", BOOL, False), variable("success", BOOL, False),
                          variable("dir", Dir, "left")], enums={"Dir": Dir}, specs=[
        inv("count_lt4", b("<", cnt, lit(4))),
        inv("dir_ok", b("or", b("==", d, lit("left", Dir)), iff(b("==", d, lit("X", Dir)), xx))),
        inv("never_count", b("!=", d, lit("count", Dir))),
        inv("g_fails", status("success", "G")),
    ])
    ts, text = lower_render(m)
    code = re.sub(r"--.*", "", text)
    declared = re.findall(r"^\s*(\w+) :(?!=)", code, re.M) + re.findall(r"^\s*(\w+) :=", code, re.M)
    assert {"count", "X", "next", "success"}.isdisjoint(declared) and "count_v" in declared
    assert "@" not in code and "#" not in code
    assert verdicts(nusmv, m) == {"count_lt4": True, "dir_ok": True, "never_count": True, "g_fails": False}
    # decode: the enum member X is emitted under another symbol and decoded back
    sym = ts.symbol_names["X"]
    assert sym != "X" and ts.provenance[ts.variables["dir"].symbol].decode(sym) == "X"


# --------------------------------------------------------------- the project's example models

EXAMPLES = sorted((Path(__file__).parents[2] / "models" / "examples").glob("*.bt"))


def _expectations(path: Path) -> dict:
    out = {}
    for line in path.read_text().splitlines():
        mm = re.match(r"\s*spec\s+(\w+)\s*=.*#\s*expect:\s*(holds|violated)", line)
        if mm:
            out[mm.group(1)] = mm.group(2) == "holds"
    return out


@pytest.mark.parametrize("path", [p for p in EXAMPLES if _expectations(p)], ids=lambda p: p.stem)
def test_examples_expectations(nusmv, path):
    from btm_verify.dsl import load
    from btm_verify.monitors.build import build_monitor

    model = load(path)
    monitors = {n: build_monitor(d) for n, d in model.monitors.items()}
    got = verdicts(nusmv, model, monitors)
    expected = _expectations(path)
    assert {k: got[k] for k in expected} == expected
