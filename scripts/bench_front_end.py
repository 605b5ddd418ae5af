#!/usr/bin/env python3
"""Front-end benchmark (issue 12): load + check, monitors, lowering, .smv
emission and AIGER bit-blasting of the committed drone models, each phase
timed separately.

    python scripts/bench_front_end.py                      # dense 30x30, 40x40, 50x50
    python scripts/bench_front_end.py --only 50 --family sparse --repeat 3
    python scripts/bench_front_end.py --all                # all 18 grids (10..50, dense and sparse)
    python scripts/bench_front_end.py --models /tmp/old-models --only 50   # other model files
    python scripts/bench_front_end.py --all --compare /tmp/old/src        # other code, same run

Each model runs in a fresh process (so one model's caches do not help the
next) and the best of --repeat runs is kept. `--compare SRC` also runs the
package found in SRC (a `src` folder of another checkout, put first on
PYTHONPATH) on every model, right before this tree's (its `src`, also first
on PYTHONPATH, whatever the installed package), so that the
two rows of a model share the machine's load; rows are labelled `compare`
and `this`. Reported per phase: CPU seconds
of the process (time.process_time: less sensitive to other jobs on a shared
machine than wall time, which is reported for the whole run), the .smv size,
and the machine's 1-minute load average at the end of the run. `aiger` is the
bit-blasting of the IR (aiger/blast.py) plus writing the .aig of the `safety`
spec; `total` is load_check + monitors + lower + render (the front end of
`check` with NuSMV), `aiger` comes on top for ABC. Writes
bench_results/front_end.csv.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

_CHILD = r"""
import json, sys, time
from btm_verify.dsl import load
from btm_verify.monitors.build import build_monitor
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from btm_verify.aiger.problem import AigerProblem
import os, tempfile
w0 = time.perf_counter()
c = [time.process_time()]
m = load(sys.argv[1]); c.append(time.process_time())
mons = {n: build_monitor(m.monitors[n]) for n in m.monitors}; c.append(time.process_time())
ts = lower(m, mons); c.append(time.process_time())
text = render(ts); c.append(time.process_time())
wall = time.perf_counter() - w0
problem = AigerProblem(ts)
spec = "safety" if problem.supports("safety") else next(s for s in problem.specs if problem.supports(s))
with tempfile.TemporaryDirectory() as tmp:
    problem.write(spec, os.path.join(tmp, "p.aig"))
c.append(time.process_time())
print(json.dumps({"load_check": c[1] - c[0], "monitors": c[2] - c[1], "lower": c[3] - c[2],
                  "render": c[4] - c[3], "total": c[4] - c[0], "aiger": c[5] - c[4], "wall": wall,
                  "smv_bytes": len(text), "load": os.getloadavg()[0]}))
"""

PHASES = ("load_check", "monitors", "lower", "render", "total", "aiger", "wall", "load")


def run_one(model: Path, src: Path | None = None) -> dict:
    """The phases of one fresh process on `model` (the package in `src`, first on PYTHONPATH)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(src), *filter(None, [env.get("PYTHONPATH")])])
    p = subprocess.run([sys.executable, "-c", _CHILD, str(model)], capture_output=True, text=True, cwd=ROOT, env=env)
    if p.returncode != 0:
        raise SystemExit(f"{model}: failed\n{p.stderr.strip()}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def best_of(model: Path, repeat: int, src: Path | None) -> dict:
    runs = [run_one(model, src) for _ in range(max(1, repeat))]
    return min(runs, key=lambda r: r["total"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", type=int, action="append", help="grid size N (repeatable)")
    ap.add_argument("--family", default="dense", choices=("dense", "sparse"))
    ap.add_argument("--all", action="store_true", help="all 18 grids: N = 10, 15, ..., 50, dense and sparse")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--models", type=Path, default=ROOT / "models", help="folder of the drone_NxN_FAMILY.bt files")
    ap.add_argument("--compare", type=Path, metavar="SRC", help="also run the package in SRC (another tree's src/)")
    args = ap.parse_args()
    if args.all:
        grids = [(n, f) for n in range(10, 55, 5) for f in ("dense", "sparse")]
    else:
        grids = [(n, args.family) for n in (args.only or [30, 40, 50])]
    codes = ([("compare", args.compare.resolve())] if args.compare else []) + [("this", ROOT / "src")]
    rows = []
    for n, family in grids:
        model = args.models.resolve() / f"drone_{n}x{n}_{family}.bt"
        for label, src in codes:
            best = best_of(model, args.repeat, src)
            rows.append({"model": model.name, "code": label, **{k: round(best[k], 2) for k in PHASES},
                         "smv_bytes": best["smv_bytes"]})
            print(f"{model.name:28} {label:8} " + "  ".join(f"{k} {rows[-1][k]:6.2f}" for k in PHASES)
                  + f"  smv {best['smv_bytes']:,} B", flush=True)
    out = ROOT / "bench_results"
    out.mkdir(exist_ok=True)
    with open(out / "front_end.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {out / 'front_end.csv'} (CPU seconds per phase; wall = load through render)")


if __name__ == "__main__":
    main()
