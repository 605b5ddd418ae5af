"""Generated Python and C monitors agree with the monitor objects (monitors/base.py).

Every trace is a seeded random sequence of step / test / reset operations on
random valuations; the reference is the monitor object's step/verdict on the
atoms evaluated by an independent evaluator (runtime_support.ev).
"""
from __future__ import annotations

import random
import subprocess

import pytest

from btm_verify.dsl.model import MonitorDecl
from btm_verify.errors import BtmError
from btm_verify.runtime.c_monitor import generate_c_driver, generate_c_monitor
from btm_verify.runtime.c_names import c_ident
from btm_verify.runtime.python_monitor import load_python_monitor, monitor_variables
from btm_verify.runtime.predicates import PyExpr, value_range
from btm_verify.runtime.tables import mask_to_names, tables

import runtime_support as rs

CODE = {"safe": "S", "unsafe": "U", "unknown": "?"}


def reference_run(monitor, decl, ops):
    """[(verdict, state)] for each op, using the monitor object itself."""
    state = monitor.initial
    out = []
    for op, vals in ops:
        if op == "r":
            state = monitor.initial
            out.append((monitor.verdict(state), state))
            continue
        letter = {a: bool(rs.ev(decl.atoms[a], vals)) for a in monitor.atoms}
        nxt = monitor.step(state, letter)
        if op == "s":
            state = nxt
        out.append((monitor.verdict(nxt), state))
    return out


def python_run(monitor, decl, ops):
    m = load_python_monitor(decl, monitor)
    out = []
    for op, vals in ops:
        if op == "r":
            m.reset()
            v = m.verdict
        elif op == "s":
            v = m.step({k: vals[k] for k in m.VARIABLES})
        else:
            v = m.test({k: vals[k] for k in m.VARIABLES})
        st = m.state_set if monitor.encoding == "subset" else m.state
        out.append((v, st))
    return out


def c_run(monitor, decl, ops, tmp_path):
    h, c = generate_c_monitor(decl, monitor)
    p = c_ident(decl.name)  # the generated #include names the escaped prefix
    exe = rs.compile_c(tmp_path, {f"{p}_monitor.h": h, f"{p}_monitor.c": c,
                                  "driver.c": generate_c_driver(decl, monitor)})
    names = monitor_variables(decl, monitor)
    types = {v.name: v.type for v in _vars(decl)}
    lines = []
    for op, vals in ops:
        if op == "r":
            lines.append("r")
        else:
            lines.append(op + " " + " ".join(str(rs.c_value(vals[n], types[n])) for n in names))
    res = subprocess.run([str(exe)], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    t = tables(monitor)
    out = []
    for line in res.stdout.split("\n")[:-1]:
        code, st = line.split()
        v = {"S": "safe", "U": "unsafe", "?": "unknown"}[code]
        st = int(st)
        out.append((v, mask_to_names(t, st) if monitor.encoding == "subset" else st))
    return out


def _vars(decl):
    from btm_verify.runtime.predicates import variables_read

    return variables_read(list(decl.atoms.values()))


def random_ops(r, n, make_values):
    ops = []
    for _ in range(n):
        x = r.random()
        op = "r" if x < 0.05 else "t" if x < 0.3 else "s"
        ops.append((op, make_values(r)))
    return ops


def random_case(seed, encoding):
    r = random.Random(seed)
    k = r.randint(1, 3)
    atoms = tuple(f"p{i}" for i in range(k))
    decl = MonitorDecl(f"m{seed}", None, {a: rs.rand_bool_expr(r, 3) for a in atoms})
    mon = rs.rand_dfa(r, decl.name, atoms) if encoding == "dfa" else rs.rand_buchi_monitor(r, decl.name, atoms)
    return decl, mon, random_ops(r, 60, rs.rand_values)


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_python_monitor_matches_object_on_random_monitors(encoding):
    for seed in range(120):
        decl, mon, ops = random_case(seed, encoding)
        assert python_run(mon, decl, ops) == reference_run(mon, decl, ops), f"seed {seed}"


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_c_monitor_matches_object_on_random_monitors(encoding, tmp_path):
    for seed in range(25):
        decl, mon, ops = random_case(1000 + seed, encoding)
        d = tmp_path / str(seed)
        d.mkdir()
        assert c_run(mon, decl, ops, d) == reference_run(mon, decl, ops), f"seed {1000 + seed}"


def test_value_range_is_sound():
    r = random.Random(7)
    for _ in range(300):
        e = rs.rand_int_expr(r, 3)
        lo, hi = value_range(e)
        for _ in range(20):
            v = rs.ev(e, rs.rand_values(r))
            assert lo <= v <= hi, (e, v, lo, hi)


def test_python_expression_compiler_matches_reference():
    r = random.Random(11)
    for _ in range(300):
        e = rs.rand_bool_expr(r, 4)
        px = PyExpr()
        code = px.compile(e)
        ns = {}
        exec(px.helper_source() + "\n" + "\n".join(px.decls), ns)
        for _ in range(10):
            v = rs.rand_values(r)
            assert bool(eval(code, ns, {"v": v})) == bool(rs.ev(e, v))


def drone_ops(r, grid, n):
    lo, hi = grid["min"], grid["max"]
    x, y = grid["start"]
    ops = []
    for _ in range(n):
        mv = r.choice(rs.MOVE.members)
        ops.append(("s" if r.random() < 0.8 else "t", {"x": x, "y": y, "move": mv}))
        if r.random() < 0.03:
            ops.append(("r", None))
        sp = r.choice([1, 2])
        dx = {"left": -1, "right": 1}.get(mv, 0)
        dy = {"down": -1, "up": 1}.get(mv, 0)
        x = min(max(x + sp * dx, lo), hi)
        y = min(max(y + sp * dy, lo), hi)
    return ops


@pytest.mark.parametrize("grid", ["dense_fixed_10x10", "sparse_random_25x25", "dense_fixed_50x50"])
def test_drone_monitors_python_c_object_agree(grid, tmp_path):
    g = rs.load_grid(grid)
    r = random.Random(grid)
    for decl, mons in ((rs.collision_decl(g), rs.collision_monitors()), (rs.loop_decl(), rs.loop_monitors())):
        for mon in mons:
            ops = drone_ops(r, g, 300)
            ref = reference_run(mon, decl, ops)
            assert python_run(mon, decl, ops) == ref
            d = tmp_path / f"{decl.name}_{mon.encoding}"
            d.mkdir()
            assert c_run(mon, decl, ops, d) == ref
            if decl.name == "collision":  # the trace must exercise the interesting verdict
                assert any(v == "unsafe" for v, _ in ref)


def test_collision_c_source_is_small_on_50x50_dense():
    g = rs.load_grid("dense_fixed_50x50")
    decl = rs.collision_decl(g)
    for mon in rs.collision_monitors():
        h, c = generate_c_monitor(decl, mon)
        assert len(h) + len(c) <= 60_000
        assert "bitset over 50 x 50" in c


def test_node_status_atoms_are_rejected():
    from btm_verify.dsl.model import NodeStatus

    decl = MonitorDecl("bad", None, {"p0": NodeStatus("success", "n1")})
    mon = rs.collision_monitors()[0]
    with pytest.raises(BtmError):
        generate_c_monitor(decl, type(mon)("bad", ("p0",), mon.n_states, mon.initial, mon.delta, mon.verdicts))


def test_subset_monitor_of_empty_language_is_unsafe_immediately():
    from btm_verify.ltl.buchi import Buchi
    from btm_verify.monitors.base import SubsetMonitor

    mon = SubsetMonitor("never", ("p0",), Buchi(("p0",), [], None, frozenset(), []))
    decl = MonitorDecl("never", None, {"p0": rs.B})
    m = load_python_monitor(decl, mon)
    assert m.verdict == "unsafe" and m.step({"b": True}) == "unsafe"
