#!/usr/bin/env python3
"""Nav2 benchmark (issue 14): specs/nav2.spec on Nav2's shipped trees, ABC or NuSMV.

    python scripts/bench_nav2.py                        # every tree of tests/fixtures/nav2_bts, ABC
    python scripts/bench_nav2.py --only recovery        # trees whose name contains "recovery"
    python scripts/bench_nav2.py --engine nusmv --timeout 300   # NuSMV (BDD): the recovery trees time out
    python scripts/bench_nav2.py --engine nusmv --order groups --timeout 120 --no-round-trip   # the old VAR order
    python scripts/bench_nav2.py --engine nusmv --abc   # NuSMV, and the invariants on ABC too

Each tree runs in a fresh process: import (with specs/nav2_leaves.bt), lower,
check every spec of specs/nav2.spec (or --specs) on ABC (every spec of the
library is an invariant) or NuSMV (`--engine nusmv`: with RecoveryNode's
exact same-tick loop NuSMV does not build the four recovery trees' BDDs in
300 s; a spec without a verdict is reported as "fault"), then (unless
--no-round-trip) export, import the export and check it again; the verdicts
of the two must agree. `--order subtree` (default) is the lowering's VAR
order by subtree (ir/lower/order.py), `--order groups` the three groups of
before (state, choices, pinned sub-expressions). Reported per tree: the
verdicts, the CPU seconds of the process and of every engine it waited for
(getrusage of the children, so other jobs on a shared machine count less
than in the wall time, which is reported too) and the load average before
and after. Writes bench_results/nav2.csv (bench_results/nav2_<order>.csv
with --order groups, nav2_nusmv.csv with --engine nusmv).
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TREES = ROOT / "tests" / "fixtures" / "nav2_bts"

_CHILD = r"""
import json, sys, tempfile, time
from pathlib import Path
from btm_verify import api
from btm_verify.btcpp import export_xml, load_xml
from btm_verify.engines.discovery import find_engine
from btm_verify.ir.lower import LowerOptions
from btm_verify.pipeline import MonitorOptions, lower_model

xml, order, timeout, round_trip, abc = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4] == "1", sys.argv[5] == "1"
specs, leaves = [sys.argv[6]], sys.argv[7]
opts = LowerOptions(gf_as_ctl=True, subtree_order=order == "subtree")
nusmv = find_engine(sys.argv[8])

def run(path, engine, names=None):
    model = load_xml(path, spec_files=specs, leaves=leaves)
    lowered = lower_model(model, MonitorOptions(), opts)
    res = api.check(lowered, specs=names, engine=engine, timeout=timeout)
    out = {r.result.name: r.result.verdict for r in res.reports}
    if res.fault is not None:  # a timeout: the specs without a verdict say so
        print(f"{path}: {res.fault}", file=sys.stderr)
        out.update({s: "fault" for s in (names or model.specs) if s not in out})
    return model, out, {r.result.name: r.result.seconds for r in res.reports}

model, verdicts, seconds = run(xml, nusmv)
row = {"verdicts": verdicts, "seconds": seconds, "again": None, "abc": None}
if round_trip:
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "exported.xml"
        p.write_text(export_xml(model))
        row["again"] = run(p, nusmv)[1]
if abc:
    inv = [s for s, x in model.specs.items() if x.kind == "invariant"]
    row["abc"] = run(xml, find_engine("abc"), inv)[1]
print(json.dumps(row))
"""

SPECS = ("recovery_after_failure", "failure_after_retries", "round_robin_fair")


def run_one(xml: Path, args) -> dict:
    load0 = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-c", _CHILD, str(xml), args.order, str(args.timeout),
                        "0" if args.no_round_trip else "1", "1" if args.abc else "0",
                        str(Path(args.specs).resolve()), str(ROOT / "specs" / "nav2_leaves.bt"), args.engine],
                       capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - w0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise SystemExit(f"{xml.name}: failed\n{p.stderr.strip()[-2000:]}")
    row = json.loads(p.stdout.strip().splitlines()[-1])
    row.update(tree=xml.stem, cpu=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
               wall=wall, load_before=load0, load_after=os.getloadavg()[0])
    if row["again"] is not None and row["again"] != row["verdicts"]:
        raise SystemExit(f"{xml.name}: verdicts differ after export and import: {row['verdicts']} vs {row['again']}")
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", action="append", help="a substring of the tree's file name (repeatable)")
    ap.add_argument("--order", default="subtree", choices=("subtree", "groups"))
    ap.add_argument("--timeout", type=float, default=600, help="seconds per spec (default 600)")
    ap.add_argument("--no-round-trip", action="store_true", help="skip the export + re-import check")
    ap.add_argument("--abc", action="store_true", help="also check the invariant specs on ABC")
    ap.add_argument("--engine", default="abc", choices=("abc", "nusmv"), help="the engine of the main check")
    ap.add_argument("--specs", default=str(ROOT / "specs" / "nav2.spec"), help="the spec file (default specs/nav2.spec)")
    args = ap.parse_args()
    trees = sorted(p for p in TREES.glob("*.xml") if not args.only or any(s in p.stem for s in args.only))
    rows = []
    head = f"{'tree':60} " + " ".join(f"{s[:22]:>22}" for s in SPECS) + f" {'CPU s':>7} {'wall s':>7} {'load':>9}"
    print(head)
    for xml in trees:
        r = run_one(xml, args)
        rows.append(r)
        cells = [f"{r['verdicts'].get(s, '-')} {r['seconds'].get(s, 0):.1f}s" for s in SPECS]
        print(f"{r['tree']:60} " + " ".join(f"{c:>22}" for c in cells)
              + f" {r['cpu']:7.1f} {r['wall']:7.1f} {r['load_before']:4.1f}-{r['load_after']:<4.1f}", flush=True)
    tag = "".join(f"_{x}" for x in (args.order if args.order != "subtree" else "", args.engine if args.engine != "abc" else "") if x)
    out = ROOT / "bench_results" / f"nav2{tag}.csv"
    out.parent.mkdir(exist_ok=True)
    with out.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["tree", "order", *SPECS, *(f"{s}_s" for s in SPECS), "round_trip_same", "abc_invariants",
                    "cpu_s", "wall_s", "load_before", "load_after"])
        for r in rows:
            w.writerow([r["tree"], args.order, *(r["verdicts"].get(s, "") for s in SPECS),
                        *(f"{r['seconds'].get(s, 0):.2f}" for s in SPECS),
                        "" if r["again"] is None else r["again"] == r["verdicts"],
                        "" if r["abc"] is None else json.dumps(r["abc"]),
                        f"{r['cpu']:.2f}", f"{r['wall']:.2f}", f"{r['load_before']:.2f}", f"{r['load_after']:.2f}"])
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
