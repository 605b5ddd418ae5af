#!/usr/bin/env python3
"""LTL safety specs checked as invariants vs as LTL / CTL: verdicts and CPU seconds.

    .venv/bin/python scripts/bench_safety.py [TREE.xml ...] [--ctl-spec FILE] [--timeout S]
        [--configs ctl,ltl-nusmv,inv-nusmv,inv-abc,inv-portfolio] [--csv PATH]

For each tree (default: Nav2's trees in tests/fixtures/nav2_bts; a .bt model
takes --specs as an extra spec file, --leaves is for XML only) and each
spec of specs/nav2.spec, one fresh process per configuration checks the one
spec (api.check, so the model's lemmas first) and reports verdict, method and
CPU seconds (the whole process: load, lowering, lemmas, the spec, plus its
engine processes'):

* ``ctl``: the CTL spec of the same name from --ctl-spec (the library before
  the LTL rewrite), NuSMV;
* ``ltl-nusmv``: the LTL spec as NuSMV's LTLSPEC (LowerOptions.safety_as_invariant off);
* ``inv-nusmv`` / ``inv-abc`` / ``inv-portfolio``: the LTL spec as an invariant
  over its monitors (ir/lower/safety.py) on NuSMV, ABC, the portfolio race.

A spec without a CTL form in --ctl-spec is skipped for ``ctl``. The table is
printed; --csv writes it (bench_results/ by default). --alone lowers each spec
without the model's other specs.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ("ctl", "ltl-nusmv", "inv-nusmv", "inv-abc", "inv-portfolio")

CHILD = r"""
import json, resource, sys, time
from btm_verify import api
from btm_verify.btcpp import load_xml
from btm_verify.engines.abc import choose_engine
from btm_verify.ir.lower import LowerOptions
from btm_verify.pipeline import MonitorOptions, lower_model
xml, spec_file, leaves, spec, config, timeout, alone = sys.argv[1:8]
t0 = time.monotonic()
model = load_xml(xml, spec_files=[spec_file], leaves=leaves) if xml.endswith(".xml") else \
    api.load(xml, spec_files=[spec_file])
if alone == "1":  # the spec (and the lemmas) only: no other spec's monitor in the .smv
    model.specs = {k: v for k, v in model.specs.items() if k == spec or v.lemma}
opts = LowerOptions(gf_as_ctl=True, safety_as_invariant=(config != "ltl-nusmv"))
lowered = lower_model(model, MonitorOptions(), opts, [])
engine = choose_engine(config.split("-")[-1] if config.startswith("inv-") else "nusmv", "auto", float(timeout))
res = api.check(lowered, specs=[spec], engine=engine, timeout=float(timeout))
rep = next((x for x in res.reports if x.result.name == spec), None)  # the model's lemmas come first
r = rep.result if rep else None
ru = [resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
print(json.dumps({"verdict": r.verdict if r else "fault: " + str(res.fault), "method": r.method if r else "",
                  "ticks": len(rep.trace.ticks) if rep and rep.trace else None,
                  "cpu": sum(u.ru_utime + u.ru_stime for u in ru), "wall": time.monotonic() - t0}))
"""


def run(xml, spec_file, leaves, spec, config, timeout, alone=False) -> dict:
    cmd = [sys.executable, "-c", CHILD, str(xml), str(spec_file), str(leaves), spec, config, str(timeout),
           "1" if alone else "0"]
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout * 1.5 + 60)
    except subprocess.TimeoutExpired:
        return {"verdict": "killed", "method": "", "ticks": None, "cpu": None, "wall": time.monotonic() - t0}
    lines = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if not lines:
        err = (p.stderr.strip().splitlines() or ["?"])[-1]
        return {"verdict": f"error: {err[:80]}", "method": "", "ticks": None, "cpu": None,
                "wall": time.monotonic() - t0}
    return json.loads(lines[-1])


def spec_names(path) -> list[str]:
    return [l.split("=")[0].split()[1] for l in Path(path).read_text().splitlines() if l.startswith("spec ")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trees", nargs="*", type=Path)
    ap.add_argument("--specs", default=ROOT / "specs" / "nav2.spec", type=Path)
    ap.add_argument("--leaves", default=ROOT / "specs" / "nav2_leaves.bt", type=Path)
    ap.add_argument("--ctl-spec", type=Path, help="the CTL library to compare with (config ctl)")
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--configs", default=",".join(CONFIGS))
    ap.add_argument("--only", default="", help="comma-separated spec names (default: the LTL ones)")
    ap.add_argument("--alone", action="store_true",
                    help="lower each spec without the model's other specs (NuSMV has no cone of influence: "
                         "every safe spec's monitor VARs are in every check's .smv)")
    ap.add_argument("--csv", type=Path, default=ROOT / "bench_results" / "bench_safety.csv")
    args = ap.parse_args(argv)
    trees = args.trees or sorted((ROOT / "tests" / "fixtures" / "nav2_bts").glob("*.xml"))
    configs = [c for c in args.configs.split(",") if c]
    wanted = [s for s in args.only.split(",") if s] or [
        s for s in spec_names(args.specs) if " ltl " in next(l for l in args.specs.read_text().splitlines()
                                                              if l.startswith(f"spec {s} "))]
    ctl_specs = set(spec_names(args.ctl_spec)) if args.ctl_spec else set()
    rows = []
    print(f"load {os.getloadavg()[0]:.2f}; timeout {args.timeout:g} s per spec", flush=True)
    print(f"{'tree':58} {'spec':24} {'config':14} {'verdict':9} {'ticks':>5} {'cpu s':>7} {'wall s':>7}  method")
    for xml in trees:
        for spec in wanted:
            for config in configs:
                if config == "ctl" and spec not in ctl_specs:
                    continue
                spec_file = args.ctl_spec if config == "ctl" else args.specs
                r = run(xml, spec_file, args.leaves, spec, config, args.timeout, args.alone)
                row = {"tree": xml.stem, "spec": spec, "config": config, **r, "load": round(os.getloadavg()[0], 2)}
                rows.append(row)
                cpu = f"{r['cpu']:.1f}" if r["cpu"] is not None else "-"
                print(f"{xml.stem[:58]:58} {spec:24} {config:14} {r['verdict'][:9]:9} {str(r['ticks'] or '-'):>5} "
                      f"{cpu:>7} {r['wall']:7.1f}  {r['method']}", flush=True)
    if args.csv:
        args.csv.parent.mkdir(parents=True, exist_ok=True)
        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["tree"])
            w.writeheader()
            w.writerows(rows)
        print(f"wrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
