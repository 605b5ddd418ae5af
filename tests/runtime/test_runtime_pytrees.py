"""The generated py_trees package and the interpreter (btm_verify.interp) give the same
tick traces (node statuses, variable values, monitor states) under the same choices:
on random models covering every node type, on models/examples/*.bt and on the drone models."""
from __future__ import annotations

import importlib
import itertools
import random
import subprocess
import sys
from pathlib import Path

import pytest

from btm_verify.dsl import model as m
from btm_verify.dsl.model import BOOL, Binary, IntType, Ite, Lit, Unary, Var
from btm_verify.runtime.pytrees_build import build_package, used_monitors

import runtime_support as rs

from btm_verify import interp
ROOT = Path(__file__).resolve().parents[2]
_pkg_ids = itertools.count()

INT = IntType(0, 3)
COLOR = m.EnumType("Color", ("red", "green", "blue"))
VERDICT_VAR = "v"


def import_built(model, monitors, tmp_path):
    name = f"btgen_{next(_pkg_ids)}"
    build_package(model, monitors, tmp_path, package=name)
    sys.path.insert(0, str(tmp_path))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(tmp_path))


def compare_traces(model, monitors, pkg, seed, ticks=25):
    it = interp.Interpreter(model, monitors)
    rng = random.Random(seed)
    state = it.random_initial_state(rng)
    choices = [it.random_choices(rng) for _ in range(ticks)]
    tree = pkg.Tree(pkg.ScriptedEnvironment(choices), initial=state.values_dict())
    for i in range(ticks):
        r = it.tick(state, choices[i])
        rec = tree.tick()
        assert rec.statuses == r.statuses, f"tick {i}: statuses differ"
        assert rec.values == r.next_state.values_dict(), f"tick {i}: values differ"
        assert rec.ticked == r.ticked
        for name, mon in monitors.items():
            if name not in it.monitor_names:
                continue
            gen = tree.monitors[name]
            got = gen.state_set if mon.encoding == "subset" else gen.state
            assert got == r.next_state.mon(name), f"tick {i}: monitor {name} state differs"
        state = r.next_state
    return state


# --------------------------------------------------------------------------- random models


class RandomModel:
    def __init__(self, seed):
        self.r = random.Random(seed)
        self.ids = itertools.count()
        self.choices = itertools.count()
        self.a, self.b, self.c = Var("a", INT), Var("b", BOOL), Var("c", COLOR)
        self.decls = {}
        self.mons = {}

    def nid(self, kind):
        return f"{kind}{next(self.ids)}"

    def int_expr(self, depth=2):
        r = self.r
        if depth == 0 or r.random() < 0.4:
            return self.a if r.random() < 0.6 else Lit(r.randint(0, 3), INT)
        e = Binary(r.choice(["+", "-", "*", "max", "min"]), self.int_expr(depth - 1), self.int_expr(depth - 1),
                   IntType(-20, 20))
        return Binary("min", Binary("max", e, Lit(0, INT), IntType(0, 20)), Lit(3, INT), INT)

    def bool_expr(self, depth=2):
        r = self.r
        x = r.random()
        if depth == 0 or x < 0.3:
            return r.choice([self.b, Binary("==", self.c, Lit(r.choice(COLOR.members), COLOR), BOOL),
                             Binary("<", self.a, Lit(r.randint(0, 3), INT), BOOL)])
        if x < 0.45:
            return Unary("not", self.bool_expr(depth - 1), BOOL)
        if x < 0.6:
            return m.InSet((self.a, self.c), frozenset((r.randint(0, 3), r.choice(COLOR.members)) for _ in range(4)))
        if x < 0.7:
            return Binary("==", Var(VERDICT_VAR, m.VERDICT), Lit(r.choice(m.VERDICT.members), m.VERDICT), BOOL)
        return Binary(r.choice(["and", "or", "implies", "iff"]), self.bool_expr(depth - 1), self.bool_expr(depth - 1),
                      BOOL)

    def status_expr(self):
        r = self.r
        lit = lambda: Lit(r.choice(["success", "failure", "running"]), m.STATUS)
        if r.random() < 0.5:
            return lit()
        return Ite(self.bool_expr(1), lit(), lit(), m.STATUS)

    def monitor(self):
        r = self.r
        name = f"mon{len(self.decls)}"
        if self.decls and r.random() < 0.5:
            return r.choice(list(self.decls))
        k = r.randint(1, 2)
        atoms = tuple(f"p{i}" for i in range(k))
        self.decls[name] = m.MonitorDecl(name, None, {p: self.bool_expr(1) for p in atoms})
        self.mons[name] = (rs.rand_dfa(r, name, atoms) if r.random() < 0.5
                           else rs.rand_buchi_monitor(r, name, atoms))
        return name

    def stmts(self, depth=2, owner="act", returns=True):
        r = self.r
        out = []
        for _ in range(r.randint(1, 4)):
            sid = f"{owner}#{next(self.ids)}"
            x = r.random()
            if x < 0.25:
                var, e = r.choice([("a", lambda: self.int_expr()), ("b", lambda: self.bool_expr()),
                                   ("c", lambda: Lit(r.choice(COLOR.members), COLOR))])
                out.append(m.Assign(sid, var, e()))
            elif x < 0.4:
                var, vals = r.choice([("a", (0, 1, 2, 3)), ("b", (False, True)), ("c", COLOR.members)])
                out.append(m.Choose(sid, var, tuple(vals), f"ch{next(self.choices)}"))
            elif x < 0.55 and depth > 0:
                out.append(m.If(sid, self.bool_expr(), tuple(self.stmts(depth - 1, owner, returns)),
                                tuple(self.stmts(depth - 1, owner, returns)) if r.random() < 0.5 else ()))
            elif x < 0.75:
                out.append(m.MonitorStmt(sid, VERDICT_VAR, self.monitor(), r.choice(["test", "commit"]),
                                         r.choice(["reset", "reset_on_failure", "no_reset"])))
            elif returns:
                out.append(m.Return(sid, self.status_expr()))
        return out

    def node(self, depth):
        r = self.r
        x = r.random()
        if depth == 0 or x < 0.3:
            if r.random() < 0.4:
                i = self.nid("check")
                return m.Check(i, i, self.bool_expr())
            i = self.nid("act")
            return m.Action(i, i, tuple(self.stmts(owner=i)))
        kind = r.choice(["seq", "sel", "par", "inv", "force", "repeat", "oneshot", "retry", "timeout",
                         "guard"])
        i = self.nid(kind)
        if kind in ("seq", "sel", "par"):
            kids = tuple(self.node(depth - 1) for _ in range(r.randint(1, 3)))
            mem = r.random() < 0.5
            if kind == "seq":
                return m.Sequence(i, i, kids, memory=mem)
            if kind == "sel":
                return m.Selector(i, i, kids, memory=mem)
            policy = r.choice(["success_on_all", "success_on_one", "success_on_one_or_all_fail",
                               "success_on_selected"])
            selected = tuple(sorted(r.sample(range(len(kids)), r.randint(1, len(kids))))) \
                if policy == "success_on_selected" else ()
            return m.Parallel(i, i, kids, policy=policy, memory=mem, selected=selected)
        child = self.node(depth - 1)
        if kind == "inv":
            return m.Inverter(i, i, child)
        if kind == "force":
            src, dst = r.sample(["success", "failure", "running"], 2)
            return m.Force(i, i, child, src, dst)
        if kind in ("repeat", "retry", "timeout"):
            cls = {"repeat": m.Repeat, "retry": m.Retry, "timeout": m.Timeout}[kind]
            return cls(i, i, child, r.randint(1, 3))
        if kind == "guard":
            return m.EternalGuard(i, i, child, self.bool_expr(), i)
        return m.OneShot(i, i, child, policy=r.choice(["on_completion", "on_successful_completion",
                                                       "failure_only"]))

    def build(self):
        root = self.node(3)
        env = tuple(self.stmts(1, owner="env", returns=False)) if self.r.random() < 0.5 else ()
        variables = {
            "a": m.Variable("a", INT, False, None),
            "b": m.Variable("b", BOOL, False, self.r.random() < 0.5),
            "c": m.Variable("c", COLOR, False, "red"),
            VERDICT_VAR: m.Variable(VERDICT_VAR, m.VERDICT, False, "unknown"),
        }
        prereq = Binary("!=", self.a, Lit(3, INT), BOOL) if self.r.random() < 0.3 else None
        model = m.Model("rand", "<test>", {"Color": COLOR}, variables, {}, dict(self.decls), root, env, prereq)
        return model, dict(self.mons)


def test_random_models_match_interpreter(tmp_path):
    n_checked = 0
    kinds = set()
    for seed in range(80):
        model, monitors = RandomModel(seed).build()
        kinds |= {type(n).__name__ + ("M" if getattr(n, "memory", False) else "") for n in model.nodes()}
        d = tmp_path / str(seed)
        d.mkdir()
        pkg = import_built(model, monitors, d)
        compare_traces(model, monitors, pkg, seed)
        n_checked += 1
    # the random models cover every node type, with and without memory
    assert {"Sequence", "SequenceM", "Selector", "SelectorM", "Parallel", "ParallelM", "Inverter", "Force",
            "Repeat", "Retry", "Timeout", "OneShot", "EternalGuard", "Check", "Action"} <= kinds


HOSTILE = ("__init__", "name", "get", "set", "register_key", "_x", "esc_name", "namespace", "id")


def test_hostile_variable_names_are_escaped_on_the_blackboard(tmp_path):
    """Variables named like the blackboard client's attributes keep their own
    values (issue 11 item 4): each action increments one of them."""
    ints = {n: m.Variable(n, INT, False, k % 4) for k, n in enumerate(HOSTILE)}
    acts = []
    for k, n in enumerate(HOSTILE):
        v = Var(n, INT)
        nxt = Ite(Binary("<", v, Lit(3, INT), BOOL), Binary("+", v, Lit(1, INT), INT), Lit(0, INT), INT)
        acts.append(m.Action(f"inc{k}", f"inc{k}", (m.Assign(f"inc{k}#1", n, nxt),)))
    model = m.Model("hostile", "<test>", {}, ints, {}, {}, m.Sequence("s", "s", tuple(acts)))
    pkg = import_built(model, {}, tmp_path)
    compare_traces(model, {}, pkg, seed=0, ticks=6)
    tree = pkg.Tree(pkg.RandomEnvironment(0))
    rec = tree.tick()
    assert rec.values == {n: (k % 4 + 1) % 4 for k, n in enumerate(HOSTILE)}
    assert tree.ctx.bb.name != 1 and callable(tree.ctx.bb.get)  # the client itself is intact


# --------------------------------------------------------------------------- .bt models


def bt_models():
    out = sorted((ROOT / "models" / "examples").glob("*.bt"))
    drones = sorted((ROOT / "models").glob("drone_*.bt"))
    small = [p for p in drones if any(s in p.name for s in ("10x10", "15x15"))]
    return out + small[:3]


@pytest.mark.parametrize("path", bt_models(), ids=lambda p: p.name)
@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_bt_models_match_interpreter(path, encoding, tmp_path):
    from btm_verify.dsl import load
    from btm_verify.monitors import build
    model = load(path)
    monitors = {n: build.build_monitor(model.monitors[n], encoding=encoding) for n in used_monitors(model)}
    if any(isinstance(n, m.BtNode) for n in model.nodes()):  # BT.CPP kinds: the build says it has none
        from btm_verify.errors import BtmError
        with pytest.raises(BtmError, match="the py_trees build has no .* BehaviorTree.CPP kind"):
            build_package(model, monitors, tmp_path, package="btcpp_refused")
        return
    pkg = import_built(model, monitors, tmp_path)
    for seed in range(3):
        compare_traces(model, monitors, pkg, seed, ticks=40)


def test_generated_main_runs(tmp_path):
    from btm_verify.dsl import load
    from btm_verify.monitors import build
    path = ROOT / "models" / "examples" / "design_drone.bt"
    model = load(path)
    monitors = {n: build.build_monitor(model.monitors[n]) for n in used_monitors(model)}
    build_package(model, monitors, tmp_path, package="drone_main_pkg")
    res = subprocess.run([sys.executable, "-m", "drone_main_pkg", "--ticks", "5", "--seed", "3"], cwd=tmp_path,
                         capture_output=True, text=True, check=True)
    assert res.stdout.count("tick ") == 5


def test_any_monitor_object_can_replace_a_generated_one(tmp_path):
    """A user monitor (reset/step/test) is called where the model uses the monitor,
    with the monitor's variables, and the reset policy is applied to it."""
    rm = RandomModel(0)
    decl = m.MonitorDecl("watch", None, {"p0": Binary("<", rm.a, Lit(2, INT), BOOL)})
    mon = rs.rand_dfa(random.Random(0), "watch", ("p0",))
    act = m.Action("act", "act", (m.MonitorStmt("act#1", VERDICT_VAR, "watch", "test", "no_reset"),
                                  m.MonitorStmt("act#2", VERDICT_VAR, "watch", "commit", "reset_on_failure")))
    variables = {"a": m.Variable("a", INT, False, 1),
                 VERDICT_VAR: m.Variable(VERDICT_VAR, m.VERDICT, False, "unknown")}
    model = m.Model("swap", "<test>", {}, variables, {}, {"watch": decl}, act)
    pkg = import_built(model, {"watch": mon}, tmp_path)
    calls = []

    class AlwaysUnsafe:
        def reset(self):
            calls.append("reset")

        def step(self, values):
            calls.append(("step", dict(values)))
            return "unsafe"

        def test(self, values):
            calls.append(("test", dict(values)))
            return "safe"

    tree = pkg.Tree(pkg.RandomEnvironment(1), monitors={"watch": AlwaysUnsafe()})
    rec = tree.tick()
    assert rec.values[VERDICT_VAR] == "unsafe"
    assert calls == ["reset", ("test", {"a": 1}), ("step", {"a": 1}), "reset"]


def test_hostile_names_from_a_bt_file(tmp_path):
    """The same through the language: variables `name`, `__init__`, `get`, `ctx`,
    `status` (names the generated code and py_trees' client use themselves)."""
    from btm_verify.dsl import loads
    model = loads("""
    blackboard { name: 0..3 = 1; __init__: bool = false; get: 0..2 = 0; ctx: bool = true; status: 0..1 = 0 }
    check ok = name < 3 and ctx
    action bump { name := min(name + 1, 3); __init__ := not __init__; get := min(get + 1, 2); status := 1;
                  return if get == 2 then success else running }
    tree sequence memory { ok; retry 2 timeout 3 bump }
    """)
    pkg = import_built(model, {}, tmp_path)
    compare_traces(model, {}, pkg, seed=1, ticks=4)
    assert pkg.Tree(pkg.RandomEnvironment(0)).tick().values == {
        "name": 2, "__init__": True, "get": 1, "ctx": True, "status": 1}
