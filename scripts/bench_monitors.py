#!/usr/bin/env python3
"""Runtime-monitor benchmark, the paper's harness (Serbinowska et al., FMAS 2024, Sec. 5).

For every drone grid, the collision and loop monitors, in C (gcc -O2, timed
inside the C driver with clock_gettime) and in Python (time.perf_counter_ns),
in the dfa and subset encodings: one run = 1000 random drone steps (a random
walk: random move, speed 1 or 2, clamped to the grid); per-step cost = (median
over runs of the monitored loop − median of the same loop without a monitor)
/ 1000. Source size = generated header + source (C) or module (Python).

Monitors: from models/drone_<N>x<N>_<dense|sparse>.bt when that model exists
(dsl.load + monitors.build.build_monitor, exactly what `btm-verify monitor`
emits); otherwise built from models/grids/<grid>.json with the
same conditions written as Model expressions (column `source`).

    .venv/bin/python scripts/bench_monitors.py [--quick] [--grids dense_fixed_50x50 …]

Writes bench_results/monitors.csv and bench_results/monitors.png, prints a table.
"""
from __future__ import annotations

import argparse
import csv
import json
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from btm_verify.dsl.model import (BOOL, Binary, EnumType, Ite, InSet, IntType, Lit, MonitorDecl,  # noqa: E402
                                  Unary, Var)
from btm_verify.ltl.formula import Atom, BinOp, UnOp  # noqa: E402
from btm_verify.monitors.build import build_monitor  # noqa: E402
from btm_verify.runtime.c_monitor import generate_c_monitor  # noqa: E402
from btm_verify.runtime.predicates import c_ident  # noqa: E402
from btm_verify.runtime.python_monitor import class_name, generate_python_monitor, monitor_variables  # noqa: E402

GRIDS = Path(__file__).resolve().parent.parent / "models" / "grids"
if not GRIDS.exists():
    GRIDS = ROOT.parent / "shared" / "data" / "fmas_grids"
STEPS = 1000
MOVES = ("left", "right", "up", "down")


# --------------------------------------------------------------------------- monitors


def hand_decls(grid: dict):
    """The drone monitors as MonitorDecls (formula + atoms), for grids without a .bt model."""
    lo, hi = grid["min"], grid["max"]
    t = IntType(lo, hi)
    move = EnumType("Move", ("left", "right", "up", "down", "stay"))
    x, y, mv = Var("x", t), Var("y", t), Var("move", move)
    i1 = IntType(-1, 1)

    def delta(minus, plus):
        return Ite(Binary("==", mv, Lit(minus, move), BOOL), Lit(-1, i1),
                   Ite(Binary("==", mv, Lit(plus, move), BOOL), Lit(1, i1), Lit(0, i1), i1), i1)

    def clamp(e):
        return Binary("min", Binary("max", e, Lit(lo, t), IntType(lo, hi + 2)), Lit(hi, t), t)

    two = Lit(2, IntType(2, 2))
    nx = clamp(Binary("+", x, Binary("*", two, delta("left", "right"), IntType(-2, 2)), IntType(lo - 2, hi + 2)))
    ny = clamp(Binary("+", y, Binary("*", two, delta("down", "up"), IntType(-2, 2)), IntType(lo - 2, hi + 2)))
    obst = frozenset(tuple(c) for c in grid["obstacle_cells"])
    collision = MonitorDecl("collision", UnOp("G", Atom("p0")), {"p0": Unary("not", InSet((nx, ny), obst), BOOL)})
    atoms, conj = {}, None
    for i, (a, b) in enumerate([("left", "right"), ("right", "left"), ("up", "down"), ("down", "up")]):
        atoms[f"p{2 * i}"] = Binary("==", mv, Lit(a, move), BOOL)
        atoms[f"p{2 * i + 1}"] = Binary("!=", mv, Lit(b, move), BOOL)
        f = BinOp("implies", Atom(f"p{2 * i}"), UnOp("X", Atom(f"p{2 * i + 1}")))
        conj = f if conj is None else BinOp("and", conj, f)
    loop = MonitorDecl("loop", UnOp("G", conj), atoms)
    view = {"x": "x", "y": "y", "move": "move"}
    return None, {"collision": collision, "loop": loop}, view, move


def grid_monitors(grid_name: str, grid: dict):
    fam = "dense" if grid_name.startswith("dense") else "sparse"
    w = grid["width"]
    path = ROOT / "models" / f"drone_{w}x{w}_{fam}.bt"
    if path.exists():
        from btm_verify.dsl import load

        model = load(path)
        view = model.views.get("grid", {})

        def vname(k):
            v = view.get(k, k)
            return getattr(v, "name", v)

        enum_vars = [v for v in model.variables.values() if isinstance(v.type, EnumType)
                     and set(MOVES) <= set(v.type.members)]
        names = {"x": vname("x"), "y": vname("y"), "move": enum_vars[0].name}
        decls = {n: model.monitors[n] for n in ("collision", "loop") if n in model.monitors}
        return model, decls, names, enum_vars[0].type
    return hand_decls(grid)


# --------------------------------------------------------------------------- C


C_DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <time.h>
#include "@P@_monitor.h"

#define STEPS @STEPS@
static int X[STEPS], Y[STEPS], M[STEPS];
static uint64_t rng = 88172645463325252ull;
static unsigned rnd(unsigned n) { rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17; return (unsigned)(rng % n); }
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
static void trajectory(void) {
    static const int MV[4] = {@MOVES@}; static const int DX[4] = {-1, 1, 0, 0}, DY[4] = {0, 0, 1, -1};
    int x = @SX@, y = @SY@, i;
    for (i = 0; i < STEPS; i++) {
        int k = (int)rnd(4), s = 1 + (int)rnd(2);
        X[i] = x; Y[i] = y; M[i] = MV[k];
        x += s * DX[k]; y += s * DY[k];
        if (x < @LO@) x = @LO@; if (x > @HI@) x = @HI@; if (y < @LO@) y = @LO@; if (y > @HI@) y = @HI@;
    }
}
volatile unsigned sink;
int main(int argc, char **argv) {
    int runs = argc > 1 ? atoi(argv[1]) : 1001, r, i;
    double *tm = malloc(sizeof(double) * runs), *tb = malloc(sizeof(double) * runs);
    @P@_monitor_t m; @P@_values_t v;
    for (r = 0; r < runs; r++) {
        unsigned acc = 0; double t0, t1;
        trajectory();
        @P@_reset(&m);
        t0 = now();
        for (i = 0; i < STEPS; i++) { @FILL@ acc += (unsigned)@P@_step(&m, &v); }
        t1 = now();
        tm[r] = t1 - t0; sink = acc; acc = 0;
        t0 = now();
        for (i = 0; i < STEPS; i++) { @FILL@ acc += (unsigned)(@BASE@); }
        t1 = now();
        tb[r] = t1 - t0; sink = acc;
    }
    qsort(tm, runs, sizeof(double), cmp); qsort(tb, runs, sizeof(double), cmp);
    printf("%.6f %.6f\n", tm[runs / 2] / STEPS / 1000.0, tb[runs / 2] / STEPS / 1000.0);
    return 0;
}
"""


def bench_c(decl, mon, model, names, move_t, grid, runs, tmp: Path):
    p = c_ident(decl.name)
    h, c = generate_c_monitor(decl, mon, model)
    (tmp / f"{p}_monitor.h").write_text(h)
    (tmp / f"{p}_monitor.c").write_text(c)
    fields = monitor_variables(decl, mon, model)
    src_of = {names["x"]: "X[i]", names["y"]: "Y[i]", names["move"]: "M[i]"}
    fill = " ".join(f"v.{c_ident(f)} = {src_of.get(f, '0')};" for f in fields)
    base = " ^ ".join(f"v.{c_ident(f)}" for f in fields) or "0"
    moves = ", ".join(str(move_t.members.index(mv)) for mv in MOVES)
    sx, sy = grid["start"]
    drv = (C_DRIVER.replace("@P@", p).replace("@STEPS@", str(STEPS)).replace("@FILL@", fill).replace("@BASE@", base)
           .replace("@MOVES@", moves).replace("@SX@", str(sx)).replace("@SY@", str(sy))
           .replace("@LO@", str(grid["min"])).replace("@HI@", str(grid["max"])))
    (tmp / "bench.c").write_text(drv)
    exe = tmp / "bench"
    res = subprocess.run(["gcc", "-std=c99", "-O2", "-o", str(exe), str(tmp / "bench.c"),
                          str(tmp / f"{p}_monitor.c")], capture_output=True, text=True)
    if res.returncode:
        raise SystemExit(f"gcc failed:\n{res.stderr}")
    out = subprocess.run([str(exe), str(runs)], check=True, capture_output=True, text=True).stdout.split()
    mon_us, base_us = float(out[0]), float(out[1])
    return max(mon_us - base_us, 0.0), mon_us, len(h) + len(c)


def bench_py(decl, mon, model, names, grid, runs, seed=1):
    src = generate_python_monitor(decl, mon, model)
    ns: dict = {}
    exec(compile(src, "<bench>", "exec"), ns)
    m = ns[class_name(decl.name)]()
    rng = random.Random(seed)
    lo, hi = grid["min"], grid["max"]
    fields = m.VARIABLES
    tm, tb = [], []
    for _ in range(runs):
        x, y = grid["start"]
        vals = []
        for _ in range(STEPS):
            k = rng.randrange(4)
            s = rng.choice((1, 2))
            full = {names["x"]: x, names["y"]: y, names["move"]: MOVES[k]}
            vals.append({f: full[f] for f in fields})
            x = min(max(x + s * (-1, 1, 0, 0)[k], lo), hi)
            y = min(max(y + s * (0, 0, 1, -1)[k], lo), hi)
        m.reset()
        step = m.step
        t0 = time.perf_counter_ns()
        for v in vals:
            step(v)
        t1 = time.perf_counter_ns()
        for v in vals:
            pass
        t2 = time.perf_counter_ns()
        tm.append(t1 - t0)
        tb.append(t2 - t1)
    mon_us = statistics.median(tm) / STEPS / 1000
    base_us = statistics.median(tb) / STEPS / 1000
    return max(mon_us - base_us, 0.0), mon_us, len(src)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer runs (C 201, Python 21)")
    ap.add_argument("--grids", nargs="*", help="grid names (default: all in fmas_grids)")
    ap.add_argument("--out", default=str(ROOT / "bench_results"))
    a = ap.parse_args(argv)
    c_runs, py_runs = (201, 21) if a.quick else (1001, 101)
    grids = a.grids or sorted(p.stem for p in GRIDS.glob("*.json"))
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for gname in grids:
        grid = json.loads((GRIDS / f"{gname}.json").read_text())
        model, decls, names, move_t = grid_monitors(gname, grid)
        source = "model" if model is not None else "grid-json"
        for mname, decl in decls.items():
            for enc in ("dfa", "subset"):
                mon = build_monitor(decl, encoding=enc)
                n_states = mon.n_states if enc == "dfa" else len(mon.buchi.states)
                with tempfile.TemporaryDirectory() as td:
                    us, raw, size = bench_c(decl, mon, model, names, move_t, grid, c_runs, Path(td))
                rows.append(dict(grid=gname, width=grid["width"], monitor=mname, encoding=enc, lang="c",
                                 us_per_step=round(us, 5), us_raw=round(raw, 5), source_bytes=size,
                                 states=n_states, source=source))
                print(f"{gname:22s} {mname:9s} {enc:6s} c      {us:9.4f} µs/step  {size:7d} B", flush=True)
                us, raw, size = bench_py(decl, mon, model, names, grid, py_runs)
                rows.append(dict(grid=gname, width=grid["width"], monitor=mname, encoding=enc, lang="python",
                                 us_per_step=round(us, 4), us_raw=round(raw, 4), source_bytes=size,
                                 states=n_states, source=source))
                print(f"{gname:22s} {mname:9s} {enc:6s} python {us:9.4f} µs/step  {size:7d} B", flush=True)
    with open(out / "monitors.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print_table(rows)
    plot(rows, out / "monitors.png")
    print(f"\nwrote {out / 'monitors.csv'} and {out / 'monitors.png'}")
    return 0


def print_table(rows):
    print("\nµs per step (median of runs, minus the loop without a monitor); C source bytes in brackets")
    print("reference (paper, 50x50 dense): BehaVerify C collision ~4.5 µs/step, 596 KB; Copilot 7.5 µs/step")
    keys = [(m, e, l) for m in ("collision", "loop") for e in ("dfa", "subset") for l in ("c", "python")]
    hdr = "grid                   " + " ".join(f"{m[:4]}/{e[:3]}/{l[:2]:2s}".rjust(13) for m, e, l in keys)
    print(hdr)
    by = {}
    for r in rows:
        by[(r["grid"], r["monitor"], r["encoding"], r["lang"])] = r
    for g in dict.fromkeys(r["grid"] for r in rows):
        cells = []
        for k in keys:
            r = by.get((g, *k))
            cells.append(f"{r['us_per_step']:.4f}".rjust(13) if r else " " * 13)
        print(f"{g:22s} " + " ".join(cells))
    worst = max((r for r in rows if r["lang"] == "c" and r["encoding"] == "dfa" and r["monitor"] == "collision"),
                key=lambda r: r["us_per_step"], default=None)
    if worst:
        print(f"\nC dfa collision: worst {worst['us_per_step']:.4f} µs/step ({worst['grid']}); target ≤ 0.1")
    big = [r for r in rows if r["grid"] == "dense_fixed_50x50" and r["lang"] == "c" and r["monitor"] == "collision"]
    for r in big:
        print(f"50x50 dense collision C source ({r['encoding']}): {r['source_bytes']} bytes; target ≤ 60000")


def plot(rows, path):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot")
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, fam in zip(axes, ("dense", "sparse")):
        for mon in ("collision", "loop"):
            for enc in ("dfa", "subset"):
                for lang, style in (("c", "-o"), ("python", "--s")):
                    pts = sorted((r["width"], r["us_per_step"]) for r in rows if r["grid"].startswith(fam)
                                 and r["monitor"] == mon and r["encoding"] == enc and r["lang"] == lang)
                    if pts:
                        ax.plot([p[0] for p in pts], [max(p[1], 1e-4) for p in pts], style,
                                label=f"{mon} {enc} {lang}")
        ax.axhline(4.5, color="grey", ls=":", label="BehaVerify C (50x50 dense)")
        ax.axhline(0.1, color="red", ls=":", label="target C dfa collision")
        ax.set_yscale("log")
        ax.set_title(f"{fam} grids")
        ax.set_xlabel("grid width")
    axes[0].set_ylabel("µs per step (monitor − baseline)")
    axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1, 1))
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    raise SystemExit(main())
