"""`btm-verify build --target python`: the tree as a runnable Python package on py_trees.

`build_package(model, monitors, out_dir)` writes ``out_dir/<package>/``::

    __init__.py      Tree, create_tree, the environments, MONITORS
    _support.py      run-time support (a copy of runtime/pytrees_support.py)
    monitors.py      one generated monitor class per monitor the tree uses
    tree.py          one py_trees Behaviour per check/action (statements compiled),
                     the tree, the environment update, class Tree
    __main__.py      `python -m <package> --ticks N --seed S [--env random|grid]`

Node mapping (docs/semantics.md): check/action -> `_support.Leaf` subclasses;
every other kind is py_trees' own class: sequence/selector [memory] ->
composites.Sequence/Selector(memory=...); parallel success_on_all [memory] /
success_on_one / success_on_selected -> composites.Parallel with
SuccessOnAll(synchronise=memory) / SuccessOnOne / SuccessOnSelected;
inverter, X_is_Y, repeat, retry, one_shot, eternal_guard ->
decorators.Inverter, FailureIsSuccess & co., Repeat, Retry, OneShot(policy),
EternalGuard(condition). Only two are
btm-verify's own: `timeout n` (ticks; py_trees' Timeout reads the clock)
and parallel success_on_one_or_all_fail (no py_trees policy); both
subclass py_trees' classes and stop/reset like them.
"""
from __future__ import annotations

import keyword
import re
from pathlib import Path

from ..dsl import model as m
from ..errors import BtmError
from .predicates import PyModelExpr
from .python_monitor import class_name, generate_python_monitor, monitor_variables


def _ident(s: str) -> str:
    out = re.sub(r"\W", "_", s)
    if not out or out[0].isdigit() or keyword.iskeyword(out):
        out = "_" + out
    return out


def package_name(model: m.Model) -> str:
    return _ident(model.name).lower() + "_bt"


def used_monitors(model: m.Model) -> list[str]:
    return model.monitors_used()


def grid_view(model: m.Model) -> dict | None:
    """Normalise `model.views['grid']` into the dict GridEnvironment expects:
    x, y, goal_x, goal_y (variable names), obstacles (list of cells), lo_x..hi_y."""
    view = model.views.get("grid") if model.views else None
    if view is None:
        return None

    def name(v, default):
        if v is None:
            return default
        if isinstance(v, m.Var):
            return v.name
        return str(getattr(v, "value", v))

    def val(v):
        if isinstance(v, m.InSet):
            return sorted(v.members)
        if isinstance(v, m.Lit):
            return v.value
        return v

    get = view.get if isinstance(view, dict) else (lambda k, d=None: getattr(view, k, d))
    g = {"x": name(get("x"), "x"), "y": name(get("y"), "y")}
    for k, alts in (("goal_x", ("goal_x", "dest_x", "destination_x")), ("goal_y", ("goal_y", "dest_y", "destination_y"))):
        found = next((get(a) for a in alts if get(a) is not None), None)
        g[k] = name(found, alts[0] if alts[0] in model.variables else None)
    obst = get("obstacles")
    if obst is None:
        obst = next((get(k) for k in ("OBSTACLES", "cells", "blocked") if get(k) is not None), ())
    obst = val(obst)
    if isinstance(obst, (set, frozenset)):
        obst = sorted(obst)
    g["obstacles"] = [tuple(c) if isinstance(c, (tuple, list)) else (c,) for c in obst]
    for axis in ("x", "y"):
        var = model.variables.get(g[axis])
        if var is None or not isinstance(var.type, m.IntType):
            raise BtmError(f"grid view: {g[axis]} is not an integer variable of the model")
        g[f"lo_{axis}"], g[f"hi_{axis}"] = var.type.lo, var.type.hi
    return g


class _Gen:
    def __init__(self, model: m.Model, monitors: dict):
        self.model = model
        self.monitors = monitors
        self.px = PyModelExpr(model.tables, var=lambda n: f"get({n!r})", prefix="_")
        self.classes: list[str] = []
        self.mon_vars = {name: tuple(monitor_variables(model.monitors[name], monitors[name], model))
                         for name in used_monitors(model)}

    def expr(self, e):
        return self.px.compile(e)

    def body(self, stmts, ind: str) -> list[str]:
        out = []
        for s in stmts:
            if isinstance(s, m.Assign):
                out.append(f"{ind}set_({s.var!r}, {self.expr(s.expr)})  # {s.id}")
            elif isinstance(s, m.Choose):
                out.append(f"{ind}set_({s.var!r}, ctx.choose({s.choice!r}, {s.var!r}, {tuple(s.values)!r}))  # {s.id}")
            elif isinstance(s, m.ChooseExpr):  # the choice is an option index
                opts = "".join(f"{self.expr(o)}, " for o in s.options)
                idx = tuple(range(len(s.options)))
                out.append(f"{ind}set_({s.var!r}, ({opts})[ctx.choose({s.choice!r}, {s.var!r}, {idx!r})])  # {s.id}")
            elif isinstance(s, m.If):
                out.append(f"{ind}if {self.expr(s.cond)}:  # {s.id}")
                out.extend(self.body(s.then, ind + "    ") or [ind + "    pass"])
                if s.other:
                    out.append(f"{ind}else:")
                    out.extend(self.body(s.other, ind + "    "))
            elif isinstance(s, m.MonitorStmt):
                out.append(f"{ind}set_({s.var!r}, ctx.monitor({s.monitor!r}, {s.mode!r}, {s.reset!r}, "
                           f"{self.mon_vars[s.monitor]!r}))  # {s.id}")
            elif isinstance(s, m.Return):
                out.append(f"{ind}if status is None:  # {s.id}: later statements still run")
                out.append(f"{ind}    status = {self.expr(s.status)}")
            else:
                raise BtmError(f"cannot build statement {type(s).__name__}")
        return out

    def leaf_class(self, node) -> str:
        cls = f"{'Check' if isinstance(node, m.Check) else 'Action'}_{_ident(node.id)}"
        if isinstance(node, m.Check):
            src = [f"class {cls}(rt.Leaf):",
                   f'    """check {node.name}{" (environment)" if node.env else ""}"""',
                   "",
                   "    def run(self, ctx):",
                   "        get = ctx.get",
                   f"        return 'success' if {self.expr(node.cond)} else 'failure'"]
        else:
            src = [f"class {cls}(rt.Leaf):",
                   f'    """action {node.name}"""',
                   "",
                   "    def run(self, ctx):",
                   "        get, set_ = ctx.get, ctx.set",
                   "        status = None",
                   *self.body(node.body, "        "),
                   "        return status or 'success'"]
        self.classes.append("\n".join(src))
        return cls

    def node(self, n, ind: str) -> str:
        nid, name = repr(n.id), repr(n.name)
        sub = ind + "    "
        if isinstance(n, (m.Check, m.Action)):
            return f"{self.leaf_class(n)}({name}, {nid}, ctx)"
        if isinstance(n, m.BtNode):
            raise BtmError(f"the py_trees build has no {n.bt} (a BehaviorTree.CPP kind): node '{n.name}'", n.loc,
                           "build py_trees models from py_trees kinds; BT.CPP models: "
                           "`export --format btcpp`")
        if isinstance(n, m.COMPOSITES):
            kids = "[\n" + "".join(f"{sub}{self.node(c, sub)},\n" for c in n.children) + ind + "]"
            if isinstance(n, m.Parallel):
                return self.parallel(n, name, nid, kids)
            kind = "Sequence" if isinstance(n, m.Sequence) else "Selector"
            return f"rt._tag(py_trees.composites.{kind}({name}, memory={n.memory}, children={kids}), {nid}, ctx)"
        child = self.node(n.child, sub)
        dec = "py_trees.decorators"
        if isinstance(n, m.Inverter):
            b = f"{dec}.Inverter({name}, {child})"
        elif isinstance(n, m.Force):
            b = f"{dec}.PassThrough({name}, {child})" if n.source == n.target else \
                f"rt.FORCE[({n.source!r}, {n.target!r})]({name}, {child})"
        elif isinstance(n, m.Repeat):
            b = f"{dec}.Repeat({name}, {child}, num_success={n.n})"
        elif isinstance(n, m.Retry):
            b = f"{dec}.Retry({name}, {child}, num_failures={n.n})"
        elif isinstance(n, m.Timeout):
            b = f"rt.TickTimeout({name}, {child}, {n.n})"
        elif isinstance(n, m.OneShot):
            b = f"{dec}.OneShot({name}, {child}, policy=rt.ONE_SHOT[{n.policy!r}])"
        elif isinstance(n, m.EternalGuard):
            cond = f"lambda get=ctx.get: bool({self.expr(n.cond)})"
            b = f"{dec}.EternalGuard({name}, {child}, condition={cond})"
        else:
            raise BtmError(f"cannot build node {type(n).__name__}")
        return f"rt._tag({b}, {nid}, ctx)"

    @staticmethod
    def parallel(n: m.Parallel, name: str, nid: str, kids: str) -> str:
        if n.policy == "success_on_one_or_all_fail":
            return f"rt._tag(rt.SuccessOnOneOrAllFail({name}, {kids}), {nid}, ctx)"
        if n.policy == "success_on_selected":
            return f"rt._tag(rt.selected_parallel({name}, {kids}, {tuple(n.selected)!r}, {n.memory}), {nid}, ctx)"
        pol = "py_trees.common.ParallelPolicy."
        policy = {"success_on_all": f"{pol}SuccessOnAll(synchronise={n.memory})",
                  "success_on_one": f"{pol}SuccessOnOne()"}.get(n.policy)
        if policy is None:
            raise BtmError(f"cannot build parallel policy {n.policy!r}")
        return f"rt._tag(py_trees.composites.Parallel({name}, policy={policy}, children={kids}), {nid}, ctx)"

        raise BtmError(f"cannot build node {type(n).__name__}")


def _domain(t) -> tuple:
    if isinstance(t, m.IntType) and t.sparse is None:
        return ("int", t.lo, t.hi)
    return ("set", tuple(t.values()))


def _derived_initial(model: m.Model, g) -> list:
    """Lines setting each variable with an `init_expr`, in dependency order."""
    todo = [v for v in model.variables.values() if v.init_expr is not None]
    done = {n for n, v in model.variables.items() if v.init_expr is None}
    lines = []
    while todo:
        ready = [v for v in todo if set(m.variables_read(v.init_expr)) <= done]
        if not ready:
            raise BtmError("initial values depend on each other: " + ", ".join(v.name for v in todo))
        for v in ready:
            lines.append(f"    if {v.name!r} not in given:")
            lines.append(f"        ctx.set({v.name!r}, {g.expr(v.init_expr)})")
            done.add(v.name)
        todo = [v for v in todo if v.name not in done]
    return lines or ["    pass"]


def generate_tree_module(model: m.Model, monitors: dict) -> str:
    g = _Gen(model, monitors)
    root = g.node(model.root, "    ")
    derived = _derived_initial(model, g)
    env = g.body(model.environment, "    ") or ["    pass"]
    prereq = g.expr(model.prerequisite) if model.prerequisite is not None else "True"
    domains = {n: _domain(v.type) for n, v in model.variables.items()}
    init = {n: v.init for n, v in model.variables.items()}
    init_choices = {n: tuple(v.init_choices) or tuple(v.type.values())
                    for n, v in model.variables.items() if v.init is None}
    ids = [n.id for n in model.nodes()]
    mons = used_monitors(model)
    out = [f'"""The tree of `{model.name}` on py_trees, generated by btm-verify. Do not edit."""',
           "from __future__ import annotations", "",
           "from dataclasses import dataclass", "",
           "import py_trees", "",
           "from . import _support as rt",
           "from .monitors import MONITORS", "",
           f"MODEL = {model.name!r}",
           f"DOMAINS = {domains!r}",
           f"INITIAL = {init!r}  # None: chosen by Environment.initial_value",
           f"INIT_CHOICES = {init_choices!r}",
           f"NODE_IDS = {tuple(ids)!r}",
           f"USED_MONITORS = {tuple(mons)!r}",
           f"MONITOR_VARIABLES = {g.mon_vars!r}", ""]
    helpers = g.px.helper_source()
    if helpers:
        out.append(helpers)
    out.extend(g.px.decls)
    out.append("")
    for c in g.classes:
        out += ["", c, ""]
    out += ["", "def build_root(ctx):", f"    return {root}", "",
            "", "def environment_update(ctx):", '    """The model\'s environment statements (after the tree)."""',
            "    get, set_ = ctx.get, ctx.set", "    status = None", *env, "",
            "", "def prerequisite(ctx):", "    get = ctx.get", f"    return bool({prereq})", "",
            "", "def derived_initial(ctx, given):",
            '    """Initial values that read other variables (`x: T = y`), unless given."""',
            "    get = ctx.get", *derived, "", ""]
    out.append(TREE_CLASS)
    return "\n".join(out)


TREE_CLASS = '''@dataclass
class TickRecord:
    """One tick: node id -> status ('success'|'failure'|'running', None = not ticked),
    the variable values after the tick, and whether the root was ticked."""

    tick: int
    statuses: dict
    values: dict
    ticked: bool


class Tree:
    """The behaviour tree with its monitors, blackboard and environment.

    `monitors`: name -> any object with reset()/step(values)/test(values)
    (defaults: the generated monitors); `initial`: variable values overriding
    the model's initial values."""

    def __init__(self, environment=None, monitors=None, initial=None):
        self.environment = environment if environment is not None else rt.RandomEnvironment()
        mons = {name: MONITORS[name]() for name in USED_MONITORS}
        mons.update(monitors or {})
        self.ctx = rt.Context(DOMAINS, self.environment, mons)
        self.root = build_root(self.ctx)
        self.bt = py_trees.trees.BehaviourTree(self.root)
        self.bt.add_visitor(rt.StatusRecorder(self.ctx))
        self.reset(initial)

    @property
    def monitors(self):
        return self.ctx.monitors

    def reset(self, initial=None):
        initial = dict(initial or {})
        for name, value in INITIAL.items():
            if name in initial:
                value = initial[name]
            elif value is None:
                value = self.environment.initial_value(name, INIT_CHOICES[name])
            self.ctx.set(name, value)
        derived_initial(self.ctx, initial)
        for mon in self.ctx.monitors.values():
            mon.reset()

    @property
    def values(self) -> dict:
        return self.ctx.values()

    def tick(self) -> TickRecord:
        ctx = self.ctx
        ctx.statuses = dict.fromkeys(NODE_IDS)
        self.environment.before_tick(self)
        ticked = prerequisite(ctx)
        if ticked:
            self.bt.tick()
        elif self.root.status != py_trees.common.Status.INVALID:
            self.root.stop(py_trees.common.Status.INVALID)  # not ticked: running nodes forget
        environment_update(ctx)
        rec = TickRecord(ctx.tick_no, dict(ctx.statuses), ctx.values(), ticked)
        ctx.tick_no += 1
        self.environment.after_tick(self, rec)
        return rec

    def run(self, ticks: int):
        return [self.tick() for _ in range(ticks)]


def create_tree(environment=None, monitors=None, initial=None) -> Tree:
    return Tree(environment, monitors, initial)
'''


MAIN = '''"""Run the tree (generated by btm-verify): python -m @PKG@ --ticks N --seed S [--env random|grid]."""
import argparse

from . import Tree, RandomEnvironment, GRID
from . import _support as rt


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m @PKG@")
    p.add_argument("--ticks", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--env", choices=["random", "grid"], default="grid" if GRID else "random")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    env = rt.GridEnvironment(GRID, seed=a.seed) if a.env == "grid" and GRID else RandomEnvironment(a.seed)
    tree = Tree(env)
    for _ in range(a.ticks):
        rec = tree.tick()
        if a.quiet:
            continue
        ran = " ".join(f"{k}:{v[0].upper()}" for k, v in rec.statuses.items() if v)
        print(f"tick {rec.tick}: {ran}")
        print("   ", " ".join(f"{k}={v}" for k, v in rec.values.items()))
        if isinstance(env, rt.GridEnvironment):
            print(env.render(rec.values))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
'''


def build_package(model: m.Model, monitors: dict, out_dir, package: str | None = None) -> Path:
    """Write the package and return its directory. `monitors`: name -> DfaMonitor |
    SubsetMonitor for every monitor the tree's statements use."""
    pkg = package or package_name(model)
    mons = used_monitors(model)
    missing = [n for n in mons if n not in monitors]
    if missing:
        raise BtmError(f"monitor(s) {', '.join(missing)} used by the tree were not built")
    d = Path(out_dir) / pkg
    d.mkdir(parents=True, exist_ok=True)
    support = (Path(__file__).with_name("pytrees_support.py")).read_text()
    (d / "_support.py").write_text(support)
    msrc = [f'"""Monitors of `{model.name}`, generated by btm-verify. Do not edit."""', ""]
    for name in mons:
        msrc.append(generate_python_monitor(model.monitors[name], monitors[name], model, standalone=False))
        msrc.append("")
    msrc.append("MONITORS = {" + ", ".join(f"{n!r}: {class_name(n)}" for n in mons) + "}")
    (d / "monitors.py").write_text("\n".join(msrc) + "\n")
    (d / "tree.py").write_text(generate_tree_module(model, monitors))
    grid = grid_view(model)
    (d / "__init__.py").write_text(
        f'"""`{model.name}` as a py_trees program, generated by btm-verify.\n\n'
        "    from {pkg} import Tree, RandomEnvironment\n"
        "    tree = Tree(RandomEnvironment(seed=1))\n"
        '    record = tree.tick()\n"""\n'.replace("{pkg}", pkg)
        + "from ._support import (DEVIATIONS, Environment, GridEnvironment, RandomEnvironment,\n"
          "                       ScriptedEnvironment)\n"
          "from .monitors import MONITORS\n"
          "from .tree import TickRecord, Tree, create_tree\n\n"
        + f"GRID = {grid!r}  # the model's grid view (None if it has none)\n\n\n"
          "def grid_environment(seed=None):\n"
          "    if GRID is None:\n"
          "        raise ValueError('this model has no grid view')\n"
          "    return GridEnvironment(GRID, seed=seed)\n")
    (d / "__main__.py").write_text(MAIN.replace("@PKG@", pkg))
    return d
