"""Shared helpers for the runtime tests: random expressions and automata, a reference
expression evaluator (independent of runtime/predicates.py), the drone monitors
built by hand from the paper's grids and never claims, and gcc helpers."""
from __future__ import annotations

import json
import random
import re
import shutil
import subprocess
from pathlib import Path

from btm_verify.dsl.model import (
    BOOL,
    Binary,
    BoolType,
    EnumType,
    Ite,
    InSet,
    IntType,
    Lit,
    MonitorDecl,
    Unary,
    Var,
)
from btm_verify.ltl.buchi import Buchi
from btm_verify.monitors.base import DfaMonitor, SubsetMonitor

ROOT = Path(__file__).resolve().parent.parent
GCC = shutil.which("gcc") or "gcc"  # build-essential, installed by scripts/test: a missing gcc fails the C tests

# --------------------------------------------------------------------------- reference evaluator


def tdiv(a, b):
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def ev(e, env):
    """Evaluate a checked Expr on a valuation (model values). Written independently."""
    if isinstance(e, Lit):
        return e.value
    if isinstance(e, Var):
        return env[e.name]
    if isinstance(e, Unary):
        a = ev(e.arg, env)
        return {"not": lambda: not a, "neg": lambda: -a, "abs": lambda: abs(a)}[e.op]()
    if isinstance(e, Binary):
        a = ev(e.left, env)
        b = ev(e.right, env)
        return {
            "+": lambda: a + b, "-": lambda: a - b, "*": lambda: a * b,
            "div": lambda: tdiv(a, b), "mod": lambda: a - b * tdiv(a, b),
            "min": lambda: min(a, b), "max": lambda: max(a, b),
            "==": lambda: a == b, "!=": lambda: a != b, "<": lambda: a < b, "<=": lambda: a <= b,
            ">": lambda: a > b, ">=": lambda: a >= b,
            "and": lambda: a and b, "or": lambda: a or b, "implies": lambda: (not a) or b,
            "iff": lambda: bool(a) == bool(b),
        }[e.op]()
    if isinstance(e, Ite):
        return ev(e.then, env) if ev(e.cond, env) else ev(e.other, env)
    if isinstance(e, InSet):
        return tuple(ev(x, env) for x in e.elems) in e.members
    raise TypeError(e)


def c_value(v, typ):
    if isinstance(typ, EnumType):
        return typ.members.index(v)
    if isinstance(typ, BoolType):
        return int(v)
    return int(v)


# --------------------------------------------------------------------------- random expressions

A = Var("a", IntType(0, 5))
D = Var("d", IntType(-3, 3))
B = Var("b", BOOL)
COL = EnumType("Col", ("red", "green", "blue"))
C = Var("c", COL)
RVARS = {"a": A, "d": D, "b": B, "c": C}


def rand_int_expr(r: random.Random, depth: int):
    if depth <= 0 or r.random() < 0.3:
        choice = r.random()
        if choice < 0.4:
            return A
        if choice < 0.7:
            return D
        v = r.randint(-4, 6)
        return Lit(v, IntType(v, v))
    kind = r.choice(["+", "-", "*", "min", "max", "div", "mod", "neg", "abs", "ite"])
    if kind in ("neg", "abs"):
        return Unary(kind, rand_int_expr(r, depth - 1), IntType(-100, 100))
    if kind == "ite":
        return Ite(rand_bool_expr(r, depth - 1), rand_int_expr(r, depth - 1), rand_int_expr(r, depth - 1),
                   IntType(-100, 100))
    if kind in ("div", "mod"):
        v = r.choice([-3, -2, 2, 3, 5])
        return Binary(kind, rand_int_expr(r, depth - 1), Lit(v, IntType(v, v)), IntType(-100, 100))
    return Binary(kind, rand_int_expr(r, depth - 1), rand_int_expr(r, depth - 1), IntType(-100, 100))


def rand_bool_expr(r: random.Random, depth: int):
    if depth <= 0 or r.random() < 0.2:
        choice = r.random()
        if choice < 0.3:
            return B
        if choice < 0.6:
            return Binary("==", C, Lit(r.choice(COL.members), COL), BOOL)
        if choice < 0.8:
            return Binary(r.choice(["<", "<=", ">", ">=", "==", "!="]), rand_int_expr(r, 1), rand_int_expr(r, 1), BOOL)
        return Lit(r.random() < 0.5, BOOL)
    kind = r.choice(["and", "or", "implies", "iff", "not", "cmp", "in1", "in2", "beq"])
    if kind == "not":
        return Unary("not", rand_bool_expr(r, depth - 1), BOOL)
    if kind == "cmp":
        return Binary(r.choice(["<", "<=", ">", ">=", "==", "!="]), rand_int_expr(r, depth - 1),
                      rand_int_expr(r, depth - 1), BOOL)
    if kind == "beq":
        return Binary(r.choice(["==", "!="]), rand_bool_expr(r, depth - 1), rand_bool_expr(r, depth - 1), BOOL)
    if kind == "in1":
        members = frozenset((r.randint(-6, 8),) for _ in range(r.randint(0, 6)))
        return InSet((rand_int_expr(r, depth - 1),), members)
    if kind == "in2":
        members = frozenset((r.randint(-2, 7), r.choice(COL.members)) for _ in range(r.randint(1, 8)))
        return InSet((rand_int_expr(r, depth - 1), C), members)
    return Binary(kind, rand_bool_expr(r, depth - 1), rand_bool_expr(r, depth - 1), BOOL)


def rand_values(r: random.Random):
    return {"a": r.randint(0, 5), "d": r.randint(-3, 3), "b": r.random() < 0.5, "c": r.choice(COL.members)}


# --------------------------------------------------------------------------- random automata


def minterm(atoms, letter):
    return frozenset((a, bool((letter >> i) & 1)) for i, a in enumerate(atoms))


def rand_dfa(r: random.Random, name: str, atoms):
    n = r.randint(1, 5)
    delta = []
    for s in range(n):
        if r.random() < 0.2:
            delta.append((s, (frozenset(),), r.randrange(n)))
            continue
        by_dst = {}
        for L in range(1 << len(atoms)):
            by_dst.setdefault(r.randrange(n), []).append(minterm(atoms, L))
        for d, cubes in by_dst.items():
            delta.append((s, tuple(cubes), d))
    verdicts = tuple(r.choice(["safe", "unsafe", "unknown"]) for _ in range(n))
    return DfaMonitor(name, tuple(atoms), n, r.randrange(n), tuple(delta), verdicts)


def rand_cube(r, atoms):
    lits = {}
    for a in atoms:
        if r.random() < 0.5:
            lits[a] = r.random() < 0.5
    return frozenset(lits.items())


def rand_buchi_monitor(r: random.Random, name: str, atoms):
    n = r.randint(1, 6)
    states = [f"{'accept_' if r.random() < 0.5 else 'T0_'}S{i}" for i in range(n)]
    edges = []
    for s in states:
        for _ in range(r.randint(0, 3)):
            g = tuple(rand_cube(r, atoms) for _ in range(r.randint(1, 2)))
            edges.append((s, g, r.choice(states)))
        if s.startswith("accept") and r.random() < 0.3:
            edges.append((s, (frozenset(),), s))
    initial = r.choice(states) if r.random() < 0.95 else None
    b = Buchi(tuple(atoms), states, initial, frozenset(s for s in states if s.startswith("accept")), edges)
    return SubsetMonitor(name, tuple(atoms), b)


# --------------------------------------------------------------------------- never claims (LTL2BA dialect)


def parse_ltl2ba_never(text: str, atoms) -> Buchi:
    """Minimal reader for LTL2BA output (test fixture only; the real parser is ltl/never_claim.py)."""
    states, edges = [], []
    cur = None
    for line in text.splitlines():
        line = line.strip()
        m = re.match(r"^(\w+):", line)
        if m and not line.startswith("::"):
            cur = m.group(1)
            states.append(cur)
            if "skip" in line:
                edges.append((cur, (frozenset(),), cur))
            continue
        if line == "skip":
            edges.append((cur, (frozenset(),), cur))
            continue
        m = re.match(r"^:: \((.*)\) -> goto (\w+)$", line)
        if m:
            g, dst = m.groups()
            cubes = []
            for disj in g.split("||"):
                disj = disj.strip().strip("()")
                lits = []
                for lit in disj.split("&&"):
                    lit = lit.strip()
                    if lit == "1":
                        continue
                    lits.append((lit[1:], False) if lit.startswith("!") else (lit, True))
                cubes.append(frozenset(lits))
            edges.append((cur, tuple(cubes), dst))
    init = next((s for s in states if s.endswith("init")), None)
    return Buchi(tuple(atoms), states, init, frozenset(s for s in states if s.startswith("accept")), edges)


# --------------------------------------------------------------------------- drone monitors by hand

MOVE = EnumType("Move", ("left", "right", "up", "down", "stay"))


def drone_vars(lo, hi):
    t = IntType(lo, hi)
    return Var("x", t), Var("y", t), Var("move", MOVE)


def _delta(mv, minus, plus):
    i = IntType(-1, 1)
    return Ite(Binary("==", mv, Lit(minus, MOVE), BOOL), Lit(-1, i),
               Ite(Binary("==", mv, Lit(plus, MOVE), BOOL), Lit(1, i), Lit(0, i), i), i)


def clamp(e, lo, hi):
    t = IntType(lo, hi)
    return Binary("min", Binary("max", e, Lit(lo, IntType(lo, lo)), IntType(lo, hi + 2)), Lit(hi, IntType(hi, hi)), t)


def collision_decl(grid: dict) -> MonitorDecl:
    lo, hi = grid["min"], grid["max"]
    x, y, mv = drone_vars(lo, hi)
    two = Lit(2, IntType(2, 2))
    nx = clamp(Binary("+", x, Binary("*", two, _delta(mv, "left", "right"), IntType(-2, 2)), IntType(lo - 2, hi + 2)), lo, hi)
    ny = clamp(Binary("+", y, Binary("*", two, _delta(mv, "down", "up"), IntType(-2, 2)), IntType(lo - 2, hi + 2)), lo, hi)
    obst = frozenset(tuple(c) for c in grid["obstacle_cells"])
    return MonitorDecl("collision", None, {"p0": Unary("not", InSet((nx, ny), obst), BOOL)})


def loop_decl() -> MonitorDecl:
    mv = Var("move", MOVE)
    pairs = [("left", "right"), ("right", "left"), ("up", "down"), ("down", "up")]
    atoms = {}
    for i, (a, b) in enumerate(pairs):
        atoms[f"p{2 * i}"] = Binary("==", mv, Lit(a, MOVE), BOOL)
        atoms[f"p{2 * i + 1}"] = Binary("!=", mv, Lit(b, MOVE), BOOL)
    return MonitorDecl("loop", None, atoms)


def collision_monitors():
    """G p0: dfa (0 unknown, 1 unsafe sink) and the paper's LTL2BA never claim."""
    dfa = DfaMonitor("collision", ("p0",), 2, 0,
                     ((0, (frozenset({("p0", True)}),), 0), (0, (frozenset({("p0", False)}),), 1),
                      (1, (frozenset(),), 1)), ("unknown", "unsafe"))
    b = parse_ltl2ba_never((ROOT / "tests/fixtures/never/fmas_collision_monitor.ltl2ba.never").read_text(), ("p0",))
    return dfa, SubsetMonitor("collision", ("p0",), b)


def loop_monitors():
    """G AND_i (p_{2i} -> X p_{2i+1}): dfa over obligation sets (16 + sink), and LTL2BA's 16-state automaton."""
    atoms = tuple(f"p{i}" for i in range(8))
    delta = []
    for s in range(17):
        for L in range(256):
            if s == 16:
                d = 16
            else:
                bad = any((s >> i) & 1 and not (L >> (2 * i + 1)) & 1 for i in range(4))
                d = 16 if bad else sum(1 << i for i in range(4) if (L >> (2 * i)) & 1)
            delta.append((s, (minterm(atoms, L),), d))
    dfa = DfaMonitor("loop", atoms, 17, 0, tuple(delta), tuple(["unknown"] * 16 + ["unsafe"]))
    b = parse_ltl2ba_never((ROOT / "tests/fixtures/never/fmas_loop_monitor.ltl2ba.never").read_text(), atoms)
    return dfa, SubsetMonitor("loop", atoms, b)


def load_grid(name: str) -> dict:
    return json.loads((ROOT / "models" / "grids" / f"{name}.json").read_text())


# --------------------------------------------------------------------------- gcc


def compile_c(tmp: Path, files: dict, exe: str = "drv", opt: str = "-O1") -> Path:
    for name, text in files.items():
        (tmp / name).write_text(text)
    srcs = [str(tmp / n) for n in files if n.endswith(".c")]
    out = tmp / exe
    subprocess.run([GCC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", opt, "-o", str(out), *srcs],
                   check=True, capture_output=True, text=True)
    return out
