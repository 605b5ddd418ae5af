#!/usr/bin/env python3
"""Campaign benchmark: one plan run serially, then on the embedded Dask LocalCluster.

    python scripts/bench_campaign.py                          # specs/drones_small.toml
    python scripts/bench_campaign.py specs/drones_medium.toml --workers 2 --nice -15
    python scripts/bench_campaign.py PLAN --only cluster --src /tmp/frozen/src

Both runs are `btm-verify matrix PLAN --no-cache --json …` (the second without
--serial), so every job does its real engine work each time. Prints, per run,
the wall time, the CPU seconds of the whole run (the matrix process and
everything under it: Dask workers, engines), the sum of the jobs' own wall and
CPU times, the machine's 1-minute load average at the start, at the end and
the highest seen during the run, the nice value it ran at (the workers and
engines inherit it), the verdict counts and the slowest jobs; then the
speed-up serial / cluster, and whether both runs gave the same verdict for
every job. Appends a row per run to bench_results/campaign.csv and keeps each
run's `matrix --json` as bench_results/campaign_PLAN_MODE.json and its progress
lines (one per finished job, kept also when the run is stopped) as
bench_results/campaign_PLAN_MODE.log.

On a machine shared with other work, run it at a raised priority (as root:
`--nice -15`) and read the load columns: they say how much of the machine the
benchmark really had. With the kernel's autogroup scheduling
(/proc/sys/kernel/sched_autogroup_enabled = 1) CPU time is shared between
*sessions* first, and `nice` only ranks processes inside one session; every
engine process starts a session of its own (so that a kill takes its whole
group), so a plain `nice -n -15 python …` does not reach the engines. `--nice N`
therefore runs the matrix in a session of its own and, every 0.2 s, sets the
autogroup nice (/proc/PID/autogroup) and the nice of the matrix process and
every process below it (Dask workers, engines) to N. `--src DIR` runs the package from DIR (e.g. a
`git archive` of HEAD) instead of this tree, so edits other people make to the
tree during a long run cannot reach the workers half-written.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLI = [sys.executable, "-m", "btm_verify.cli"]
FIELDS = ["date", "plan", "mode", "workers", "jobs", "wall_s", "cpu_s", "job_wall_sum_s", "job_cpu_sum_s",
          "verdicts", "load_start", "load_max", "load_end", "nice", "cpus"]


class LoadSampler(threading.Thread):
    """The 1-minute load average every few seconds while a run goes on."""

    def __init__(self, every: float = 5.0):
        super().__init__(daemon=True)
        self.every, self.seen, self.done = every, [os.getloadavg()[0]], threading.Event()

    def run(self):
        while not self.done.wait(self.every):
            self.seen.append(os.getloadavg()[0])


class Booster(threading.Thread):
    """Every 0.2 s: nice `level` for the process tree under `pid`, also the autogroup
    of each (engines run in sessions, hence autogroups, of their own)."""

    def __init__(self, pid: int, level: int):
        super().__init__(daemon=True)
        self.pid, self.level, self.done = pid, level, threading.Event()
        self.seen: set[int] = set()

    def run(self):
        import psutil

        while not self.done.is_set():
            try:
                tree = [psutil.Process(self.pid)] + psutil.Process(self.pid).children(recursive=True)
            except psutil.NoSuchProcess:
                return
            for proc in tree:
                if proc.pid in self.seen:
                    continue
                try:
                    os.setpriority(os.PRIO_PROCESS, proc.pid, self.level)
                    Path(f"/proc/{proc.pid}/autogroup").write_text(str(self.level))
                    self.seen.add(proc.pid)
                except (OSError, psutil.Error):
                    pass
            self.done.wait(0.2)


def children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run(plan: str, mode: str, workers: int | None, timeout: str | None, keep: Path, src: Path,
        nice: int | None) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-campaign-") as tmp:
        out = Path(tmp) / "result.json"
        argv = CLI + ["matrix", plan, "--no-cache", "--json", str(out)]
        argv += ["--serial"] if mode == "serial" else (["--workers", str(workers)] if workers else [])
        argv += ["--timeout", timeout] if timeout else []
        env = dict(os.environ, PYTHONPATH=str(src))
        sampler = LoadSampler()
        cpu0, t0 = children_cpu(), time.monotonic()
        sampler.start()
        with tempfile.TemporaryFile("w+") as out_f, tempfile.TemporaryFile("w+") as err_f:
            proc = subprocess.Popen(argv, env=env, stdout=out_f, stderr=err_f, text=True,
                                    start_new_session=nice is not None)
            booster = Booster(proc.pid, nice) if nice is not None else None
            if booster:
                booster.start()
            proc.wait()
            wall, cpu = time.monotonic() - t0, children_cpu() - cpu0
            if booster:
                booster.done.set()
                booster.join()
            err_f.seek(0)
            stderr = err_f.read()
        sampler.done.set()
        sampler.join()
        load_end = os.getloadavg()[0]
        keep.parent.mkdir(parents=True, exist_ok=True)
        log = keep.parent / f"{keep.stem}_{Path(plan).stem}_{mode}.log"
        log.write_text(stderr)  # the matrix's progress lines: every finished job, also of a stopped run
        if proc.returncode not in (0, 1, 2) or not out.exists():
            sys.exit(f"{mode} run failed (exit {proc.returncode}); its progress lines are in {log}:\n"
                     f"{stderr[-2000:]}")
        data = json.loads(out.read_text())
        (keep.parent / f"{keep.stem}_{Path(plan).stem}_{mode}.json").write_text(out.read_text())
    jobs = data["jobs"]
    return {
        "date": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "plan": plan, "mode": mode,
        "workers": 1 if mode == "serial" else (workers or len(os.sched_getaffinity(0))),
        "jobs": len(jobs), "wall_s": round(wall, 1), "cpu_s": round(cpu, 1),
        "job_wall_sum_s": round(sum(j["wall"] for j in jobs), 1),
        "job_cpu_sum_s": round(sum(j.get("cpu", 0.0) for j in jobs), 1),
        "verdicts": " ".join(f"{k}={v}" for k, v in sorted(Counter(j["verdict"] for j in jobs).items())),
        "load_start": round(sampler.seen[0], 2), "load_max": round(max(sampler.seen + [load_end]), 2),
        "load_end": round(load_end, 2), "nice": nice if nice is not None else os.getpriority(os.PRIO_PROCESS, 0),
        "cpus": os.cpu_count(), "boosted": len(booster.seen) if booster else 0,
        "_by_label": {j["label"]: j["verdict"] for j in jobs},
        "_slowest": sorted(((j["wall"], j.get("cpu", 0.0), j["label"], j["verdict"], j["method"]) for j in jobs),
                           reverse=True)[:5],
        "_faults": [(j["label"], j["verdict"], j["message"]) for j in jobs
                    if j["verdict"] in ("error", "timeout")],
    }


def write_csv(path: Path, rows: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        with path.open() as fh:
            header = fh.readline().strip().split(",")
        if header != FIELDS:  # an older layout: keep it aside
            path.rename(path.with_suffix(".old.csv"))
    new = not path.exists()
    with path.open("a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerows(rows)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("plan", nargs="?", default=str(ROOT / "specs" / "drones_small.toml"))
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--only", choices=["serial", "cluster"], help="run just one of the two")
    ap.add_argument("--timeout", help="seconds per engine step of every job (matrix --timeout), instead of the plan's")
    ap.add_argument("--src", default=str(ROOT / "src"), help="the folder holding the btm_verify package to run")
    ap.add_argument("--nice", type=int, help="run the matrix and everything under it at this nice value, "
                    "autogroups included (negative: root only)")
    ap.add_argument("--csv", default=str(ROOT / "bench_results" / "campaign.csv"))
    args = ap.parse_args()

    rows = []
    for mode in ("serial", "cluster"):
        if args.only in (None, mode):
            row = run(args.plan, mode, args.workers, args.timeout, Path(args.csv), Path(args.src), args.nice)
            rows.append(row)
            print(f"{mode:8} {row['jobs']:4d} jobs  wall {row['wall_s']:8.1f} s  cpu {row['cpu_s']:8.1f} s  "
                  f"jobs' own wall {row['job_wall_sum_s']:8.1f} s, cpu {row['job_cpu_sum_s']:8.1f} s  "
                  f"load {row['load_start']:.2f} (max {row['load_max']:.2f}, end {row['load_end']:.2f})  "
                  f"nice {row['nice']} ({row['boosted']} processes)  {row['verdicts']}", flush=True)
            for wall, cpu, label, verdict, method in row["_slowest"]:
                print(f"    {wall:7.1f} s wall {cpu:7.1f} s cpu  {label}: {verdict} ({method})", flush=True)
            for label, verdict, message in row["_faults"]:
                print(f"    {verdict}: {label}: {message}", flush=True)
    if len(rows) == 2:
        speedup = rows[0]["wall_s"] / rows[1]["wall_s"]
        same = rows[0]["_by_label"] == rows[1]["_by_label"]
        print(f"speed-up serial/cluster: {speedup:.2f}x on {rows[1]['workers']} workers; "
              f"verdicts {'identical' if same else 'DIFFER'}")
    write_csv(Path(args.csv), rows)
    print(f"wrote {args.csv}")
    return 0 if len(rows) < 2 or rows[0]["_by_label"] == rows[1]["_by_label"] else 1


if __name__ == "__main__":
    sys.exit(main())
