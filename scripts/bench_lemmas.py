#!/usr/bin/env python3
"""The lemma and k-induction levers on the drone, ABC alone (issue 12).

    python scripts/bench_lemmas.py --only 30 --only 40 --only 50 --pdr-cpu 200

For each dense grid N: the .aig files the checker writes for `safety`, for the
lemma `drone_free`, and for `safety` assuming `drone_free` (AigerProblem with
`assumptions`), then ABC on each: k-induction (`bmc3 -F 3; ind -F 3`, what
`--method kind` runs first) and `dc2; pdr` (what `--method pdr` runs; not on the lemma,
whose circuit is safety's: the same condition). Every ABC
run has a CPU cap (RLIMIT_CPU: --cpu, --pdr-cpu for pdr on safety alone);
CPU seconds are user + sys of the ABC process, with the load average. Prints a
Markdown table and writes bench_results/lemmas_levers.csv.

    python scripts/bench_lemmas.py --only 30 --levers --cpu 60

`--levers`: instead, ABC's other engines and options on `safety` without the
lemma (the circuit where they would have to pay): `LEVERS` below, each under the
same CPU cap; writes bench_results/abc_levers.csv.
"""
from __future__ import annotations

import argparse
import csv
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

KIND, PDR = "bmc3 -F 3; ind -F 3", "dc2; pdr"
VERDICT = {"1": "proved", "0": "counterexample", "-1": "undecided"}
#: ABC scripts measured by --levers: the baseline, synthesis first, signal correspondence,
#: gate-level abstraction, dprove, and k-induction (what --method kind runs first)
LEVERS = ["dc2; pdr", "&get; &syn2; &put; pdr", "&get; &deepsyn -T 20; &put; pdr", "scorr; dc2; pdr",
          "&get; &gla -T 30; &gla_derive; &put; pdr", "dprove", KIND]


def write_aigs(model: Path, folder: Path) -> dict:
    from btm_verify import api
    from btm_verify.aiger import AigerProblem

    lowered = api.lower(str(model))
    problem = AigerProblem(lowered.ts)
    name = {p.spec: p.name for p in lowered.ts.specs}
    out = {"drone_free (the lemma)": folder / "lemma.aig", "safety, no lemma": folder / "safety.aig"}
    problem.write(name["drone_free"], out["drone_free (the lemma)"])
    problem.write(name["safety"], out["safety, no lemma"])
    problem.assumptions[name["safety"]] = (name["drone_free"],)
    out["safety assuming drone_free"] = folder / "safety_assume.aig"
    problem.write(name["safety"], out["safety assuming drone_free"])
    return out


def run_abc(aig: Path, commands: str, cpu: int) -> dict:
    def cap():
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu))

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(["berkeley-abc", "-c", f"read_aiger {aig}; {commands}; print_status"],
                          capture_output=True, text=True, preexec_fn=cap)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    status = re.findall(r"Status = (-?\d+)", proc.stdout)
    return {"verdict": VERDICT.get(status[-1], status[-1]) if status else f"killed at {cpu} s CPU",
            "cpu_s": round(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, 2),
            "peak_mb": after.ru_maxrss // 1024, "load": os.getloadavg()[0]}


def runs(args, aigs: dict) -> list[tuple[str, str, int]]:
    """(property, ABC commands, CPU cap) to measure on one grid's .aig files."""
    if args.levers:
        return [("safety, no lemma", commands, args.cpu) for commands in LEVERS]
    out = []
    for what in aigs:
        # pdr on the lemma is pdr on safety: drone_free is the same condition, the same circuit
        for commands in (KIND,) if what.startswith("drone_free") else (KIND, PDR):
            cap = args.pdr_cpu if (what.startswith("safety, no") and commands == PDR) else args.cpu
            if cap:  # --pdr-cpu 0: skip pdr on safety alone (minutes on a loaded machine)
                out.append((what, commands, cap))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", type=int, action="append", metavar="N", help="dense N x N grids (default 30, 40, 50)")
    ap.add_argument("--cpu", type=int, default=300, help="CPU cap per ABC run in seconds (default 300)")
    ap.add_argument("--pdr-cpu", type=int, default=200,
                    help="CPU cap for pdr on safety without the lemma (0: skip that run)")
    ap.add_argument("--levers", action="store_true", help="ABC's other engines and options on safety (LEVERS)")
    ap.add_argument("--out", type=Path, default=ROOT / "bench_results", help="folder of the CSV")
    args = ap.parse_args(argv)
    rows = []
    for n in args.only or [30, 40, 50]:
        with tempfile.TemporaryDirectory(prefix="btmv-levers-") as tmp:
            aigs = write_aigs(ROOT / "models" / f"drone_{n}x{n}_dense.bt", Path(tmp))
            for what, commands, cap in runs(args, aigs):
                r = run_abc(aigs[what], commands, cap)
                rows.append({"grid": f"dense {n}x{n}", "property": what, "commands": commands, **r})
                print(f"| {rows[-1]['grid']} | {what} | `{commands}` | {r['verdict']} | {r['cpu_s']} | "
                      f"{r['peak_mb']} | {r['load']:.1f} |", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / ("abc_levers.csv" if args.levers else "lemmas_levers.csv")
    with open(csv_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {csv_path} ({time.strftime('%H:%M')})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
