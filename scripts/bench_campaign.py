#!/usr/bin/env python3
"""Campaign benchmark: one plan run serially, then on the embedded Dask LocalCluster.

    python scripts/bench_campaign.py                          # specs/drones_small.toml
    python scripts/bench_campaign.py specs/fmas2024.toml --timeout 3600
    python scripts/bench_campaign.py PLAN --workers 2 --only cluster

Both runs are `btm-verify matrix PLAN --no-cache --json …` (the second without
--serial), so every job does its real engine work each time. Prints, per run,
the wall time, the sum of the jobs' own wall times and the verdict counts,
then the speed-up serial / cluster, and checks that both runs gave the same
verdict for every job. Writes bench_results/campaign.csv (appends a row per
run, with the plan, the machine's load average at the start and the date) and
each run's `matrix --json` as bench_results/campaign_PLAN_MODE.json.
On a machine shared with other work the load average says how much of it
the benchmark really had.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLI = [sys.executable, "-m", "btm_verify.cli"]
FIELDS = ["date", "plan", "mode", "workers", "jobs", "wall_s", "job_wall_sum_s", "verdicts",
          "load_avg_1m", "cpus"]


def run(plan: str, mode: str, workers: int | None, timeout_env: str | None, keep: Path) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-campaign-") as tmp:
        out = Path(tmp) / "result.json"
        argv = CLI + ["matrix", plan, "--no-cache", "--json", str(out)]
        argv += ["--serial"] if mode == "serial" else (["--workers", str(workers)] if workers else [])
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
        if timeout_env:
            env["BTM_VERIFY_TIMEOUT"] = timeout_env
        load = os.getloadavg()[0]
        t0 = time.monotonic()
        proc = subprocess.run(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wall = time.monotonic() - t0
        if proc.returncode not in (0, 1, 2) or not out.exists():
            sys.exit(f"{mode} run failed (exit {proc.returncode}):\n{proc.stderr[-2000:]}")
        data = json.loads(out.read_text())
        keep.parent.mkdir(parents=True, exist_ok=True)
        (keep.parent / f"{keep.stem}_{Path(plan).stem}_{mode}.json").write_text(out.read_text())
    jobs = data["jobs"]
    return {
        "date": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "plan": plan, "mode": mode,
        "workers": 1 if mode == "serial" else (workers or len(os.sched_getaffinity(0))),
        "jobs": len(jobs), "wall_s": round(wall, 1),
        "job_wall_sum_s": round(sum(j["wall"] for j in jobs), 1),
        "verdicts": " ".join(f"{k}={v}" for k, v in sorted(Counter(j["verdict"] for j in jobs).items())),
        "load_avg_1m": round(load, 2), "cpus": os.cpu_count(),
        "_by_label": {j["label"]: j["verdict"] for j in jobs},
        "_faults": [(j["label"], j["verdict"], j["message"]) for j in jobs
                    if j["verdict"] in ("error", "timeout")],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("plan", nargs="?", default=str(ROOT / "specs" / "drones_small.toml"))
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--only", choices=["serial", "cluster"], help="run just one of the two")
    ap.add_argument("--timeout", help="BTM_VERIFY_TIMEOUT for jobs whose plan gives none (seconds)")
    ap.add_argument("--csv", default=str(ROOT / "bench_results" / "campaign.csv"))
    args = ap.parse_args()

    rows = []
    for mode in ("serial", "cluster"):
        if args.only in (None, mode):
            row = run(args.plan, mode, args.workers, args.timeout, Path(args.csv))
            rows.append(row)
            print(f"{mode:8} {row['jobs']:4d} jobs  wall {row['wall_s']:8.1f} s  "
                  f"jobs' own wall {row['job_wall_sum_s']:8.1f} s  load {row['load_avg_1m']:.2f}  "
                  f"{row['verdicts']}", flush=True)
            for label, verdict, message in row["_faults"]:
                print(f"    {verdict}: {label}: {message}", flush=True)
    if len(rows) == 2:
        speedup = rows[0]["wall_s"] / rows[1]["wall_s"]
        same = rows[0]["_by_label"] == rows[1]["_by_label"]
        print(f"speed-up serial/cluster: {speedup:.2f}x on {rows[1]['workers']} workers; "
              f"verdicts {'identical' if same else 'DIFFER'}")
    path = Path(args.csv)
    path.parent.mkdir(parents=True, exist_ok=True)
    new = not path.exists()
    with path.open("a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}")
    return 0 if len(rows) < 2 or rows[0]["_by_label"] == rows[1]["_by_label"] else 1


if __name__ == "__main__":
    sys.exit(main())
