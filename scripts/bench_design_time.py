#!/usr/bin/env python3
"""Design-time benchmark: the drone models of every grid through btm-verify and NuSMV.

    python scripts/bench_design_time.py                       # all 18 grids, defaults below
    python scripts/bench_design_time.py --only 10 --only 15   # some sizes
    python scripts/bench_design_time.py --family sparse --specs safety,liveness_ctl --timeout 600
    python scripts/bench_design_time.py --only 10 --baseline  # also the hand-written .smv

For each grid: generate the .bt (scripts/gen_drone.py), build the .smv in
process (load + monitors + lowering + emit: "build s"), then run NuSMV once
per spec in batch mode. Reported per run: NuSMV's own elapsed time for `go`
(building the BDD model) and for the check (both read from NuSMV's `time`
command, so the BDD clean-up at `quit` is excluded), the whole wall time, the
peak resident memory of the NuSMV process (from wait4's rusage), and the .smv
size. `liveness` (LTL) is checked up to --ltl-max, `liveness_ctl` (the same
property as CTL AG AF) up to --live-max; bigger grids are skipped, not failed.

End to end per engine and method (issue 12): ``--engines abc:pdr,nusmv:bdd,portfolio:auto``
runs ``btm-verify check models/drone_NxN_F.bt --spec S --engine E --method M`` on the
committed paper models instead, one process per run under ``--mem-cap`` MB of address
space, and reports the wall time of the whole command, the "model built in" seconds
it prints (load + monitors + lowering + emit), the engine's seconds, the method that
answered and the peak resident memory of the largest process (Python or engine, from
/usr/bin/time's %M). Writes bench_results/design_time_engines.csv.

    python scripts/bench_design_time.py --engines abc:pdr,nusmv:bdd --only 10 --only 20 --specs safety
    python scripts/bench_design_time.py --engines abc:pdr,abc:bmc-pdr --specs liveness --only 50 \
        --family dense --without-monitor loop      # a removed monitor's lasso, pdr vs bmc-pdr

Writes bench_results/design_time.csv and bench_results/design_time.png;
`--plot` (alone) redraws the scaling figure from the saved CSVs as
bench_results/scaling.svg and .png (scripts/plot_bench.py).
"""
from __future__ import annotations

import argparse
import csv
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
sys.path.insert(0, str(ROOT / "src"))

import gen_drone  # noqa: E402

OUT = ROOT / "bench_results"
FIELDS = ["grid", "family", "n", "spec", "source", "verdict", "build_s", "go_s", "check_s", "wall_s",
          "peak_mb", "smv_kb", "load", "note"]


def build_smv(bt_path: Path) -> tuple[str, float, dict]:
    """The .smv text of a .bt file through the pipeline, the seconds it took, and spec name -> SMV kind."""
    from btm_verify.dsl import load
    from btm_verify.ir.lower import lower
    from btm_verify.monitors.build import build_monitor
    from btm_verify.smv.emit import render

    t = time.perf_counter()
    model = load(bt_path)
    monitors = {name: build_monitor(decl) for name, decl in model.monitors.items()}
    ts = lower(model, monitors)
    text = render(ts)
    # the lowering may check an LTL spec as CTL (G F p as AG AF p): take the kind it emitted
    return text, time.perf_counter() - t, dict(ts.properties)


ELAPSE = re.compile(r"elapse: ([\d.]+) seconds")
VERDICT = re.compile(r"^-- (?:specification|invariant) .* is (true|false)\s*$", re.M)


def run_nusmv(nusmv: str, smv_path: Path, spec: str, kind: str, timeout: float) -> dict:
    check = {"invariant": "check_invar", "ltl": "check_ltlspec", "ctl": "check_ctlspec"}[kind]
    script = smv_path.with_suffix(f".{spec}.cmd")
    script.write_text(f"set on_failure_script_quits 1\ntime\ngo\ntime\n{check} -P {spec}\ntime\nquit\n")
    # peak memory: /usr/bin/time's %M when present (wait4's rusage would also count the
    # forked Python before exec), else wait4
    rss_file = smv_path.with_suffix(f".{spec}.rss")
    timer_cmd = ["/usr/bin/time", "-f", "%M", "-o", str(rss_file)] if Path("/usr/bin/time").exists() else []
    t = time.perf_counter()
    proc = subprocess.Popen([*timer_cmd, nusmv, "-source", str(script), str(smv_path)], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    timer = _Timer(proc, timeout)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = status
    timer.cancel()
    wall = time.perf_counter() - t
    peak_kb = usage.ru_maxrss
    if timer_cmd and rss_file.exists():
        found = re.findall(r"^(\d+)\s*$", rss_file.read_text(), re.M)
        peak_kb = int(found[-1]) if found else peak_kb
    row = {"wall_s": round(wall, 2), "peak_mb": round(peak_kb / 1024), "note": ""}
    if timer.fired:
        return {**row, "verdict": "timeout", "note": f"killed after {timeout:.0f} s"}
    times = [float(x) for x in ELAPSE.findall(out)]
    verdicts = VERDICT.findall(out)
    if not verdicts:
        last = [line for line in out.splitlines() if line.strip() and not line.startswith("***")][-3:]
        return {**row, "verdict": "error", "note": " | ".join(last)[:200]}
    row["verdict"] = "holds" if verdicts[0] == "true" else "violated"
    if len(times) >= 3:
        row["go_s"], row["check_s"] = round(times[1], 2), round(times[2], 2)
    return row


class _Timer:
    """Kills the process group of `proc` after `timeout` seconds."""

    def __init__(self, proc, timeout):
        import threading

        self.fired = False

        def kill():
            self.fired = True
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        self._t = threading.Timer(timeout, kill)
        self._t.daemon = True
        self._t.start()

    def cancel(self):
        self._t.cancel()


def find_nusmv(explicit: str | None) -> str:
    if explicit:
        return explicit
    from btm_verify.engines import find_engine

    return str(find_engine("nusmv").path)


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(12, 4.5))
    series = sorted({(r["family"], r["spec"], r["source"]) for r in rows})
    for fam, spec, src in series:
        pts = sorted((r["n"], r) for r in rows if (r["family"], r["spec"], r["source"]) == (fam, spec, src)
                     and r["verdict"] in ("holds", "violated"))
        if not pts:
            continue
        ns = [n for n, _ in pts]
        label = f"{spec} {fam}" + ("" if src == "btm-verify" else f" ({src})")
        style = "-o" if src == "btm-verify" else "--x"
        ax_t.plot(ns, [float(r["wall_s"]) for _, r in pts], style, label=label)
        ax_m.plot(ns, [float(r["peak_mb"]) for _, r in pts], style, label=label)
    ax_t.set_yscale("log")
    ax_t.set_xlabel("grid size N (N x N)")
    ax_t.set_ylabel("NuSMV wall seconds (log)")
    ax_t.axhline(60, color="grey", lw=0.8, ls=":")
    ax_m.set_xlabel("grid size N (N x N)")
    ax_m.set_ylabel("peak memory MB")
    ax_m.axhline(2048, color="grey", lw=0.8, ls=":")
    ax_t.legend(fontsize=7)
    ax_t.set_title("design-time check, NuSMV 2.5.4")
    ax_m.set_title("peak resident memory")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", type=int, action="append", metavar="N", help="only N x N grids (repeatable)")
    ap.add_argument("--family", choices=["dense", "sparse"], action="append", help="only this family")
    ap.add_argument("--specs", default="safety,liveness_ctl,liveness", help="comma-separated spec names")
    ap.add_argument("--live-max", type=int, default=25, help="largest N for liveness_ctl (default 25)")
    ap.add_argument("--ltl-max", type=int, default=10, help="largest N for the LTL liveness (default 10)")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per NuSMV run (default 600)")
    ap.add_argument("--engine", help="NuSMV binary (default: the one `btm-verify engine install` built)")
    ap.add_argument("--baseline", action="store_true",
                    help="also run the hand-written .smv of gen_drone.reference_smv (same system)")
    ap.add_argument("--out", type=Path, default=OUT, help="output folder (default bench_results/)")
    ap.add_argument("--plot", action="store_true",
                    help="run nothing: draw the scaling figure OUT/scaling.svg/.png from the CSVs in OUT "
                         "(scripts/plot_bench.py)")
    ap.add_argument("--engines", help="end to end per ENGINE:METHOD, comma-separated (e.g. abc:pdr,nusmv:bdd)")
    ap.add_argument("--without-monitor", action="append", default=[], metavar="NAME",
                    help="with --engines: check without this monitor (repeatable)")
    ap.add_argument("--mem-cap", type=int, default=6000, help="address-space cap per run in MB (--engines)")
    ap.add_argument("--markdown", type=Path, metavar="CSV",
                    help="run nothing: print a design_time_engines.csv as the Markdown table of the docs")
    args = ap.parse_args(argv)
    if args.markdown:
        return print_markdown(args.markdown)
    if args.engines:
        return run_engines(args)
    if args.plot:
        import plot_bench

        return plot_bench.main(["--dir", str(args.out)])
    nusmv = find_nusmv(args.engine)
    args.out.mkdir(parents=True, exist_ok=True)
    kinds = {"safety": "invariant", "liveness": "ltl", "liveness_ctl": "ctl"}
    specs = [s for s in args.specs.split(",") if s]
    rows: list[dict] = []
    csv_path, png_path = args.out / "design_time.csv", args.out / "design_time.png"
    print(f"{'grid':22} {'spec':13} {'source':10} {'verdict':8} {'build':>7} {'go':>7} {'check':>8} "
          f"{'wall':>8} {'peak MB':>8} {'smv KB':>7}")
    with tempfile.TemporaryDirectory(prefix="bench-drone-") as tmp:
        tmp = Path(tmp)
        for grid in gen_drone.paper_grids(args.only):
            if args.family and grid.family not in args.family:
                continue
            bt = gen_drone.write_model(grid, tmp)
            smv_text, build_s, emitted_kinds = build_smv(bt)
            sources = [("btm-verify", smv_text, build_s)]
            if args.baseline:
                t = time.perf_counter()
                ref = gen_drone.reference_smv(grid, policy_as="invar", choice_as="var")
                sources.append(("hand", ref, time.perf_counter() - t))
            for spec in specs:
                limit = {"liveness": args.ltl_max, "liveness_ctl": args.live_max}.get(spec)
                if limit is not None and grid.n > limit:
                    continue
                for source, text, bsec in sources:
                    kind, name = (emitted_kinds.get(spec, kinds[spec]) if source == "btm-verify" else kinds[spec]), spec
                    if source == "hand" and spec == "liveness_ctl":
                        text, name = text.replace("LTLSPEC NAME liveness := G F", "CTLSPEC NAME liveness := AG AF"), "liveness"
                    smv = tmp / f"{grid.name}.{source}.{spec}.smv"
                    smv.write_text(text)
                    res = run_nusmv(nusmv, smv, name, kind, args.timeout)
                    row = {"grid": grid.name, "family": grid.family, "n": grid.n, "spec": spec, "source": source,
                           "build_s": round(bsec, 2), "smv_kb": round(len(text) / 1024), "go_s": "", "check_s": "",
                           "load": Path("/proc/loadavg").read_text().split()[0], **res}
                    rows.append(row)
                    print(f"{row['grid']:22} {spec:13} {source:10} {row['verdict']:8} {row['build_s']:>7} "
                          f"{row['go_s']:>7} {row['check_s']:>8} {row['wall_s']:>8} {row['peak_mb']:>8} "
                          f"{row['smv_kb']:>7} load {row['load']} {row['note']}", flush=True)
                    with csv_path.open("w", newline="") as fh:  # rewritten after every run
                        w = csv.DictWriter(fh, FIELDS)
                        w.writeheader()
                        w.writerows(rows)
    if rows:
        plot(rows, png_path)
        print(f"wrote {csv_path.relative_to(ROOT) if csv_path.is_relative_to(ROOT) else csv_path} and {png_path.name}")
    return 0


E2E_FIELDS = ["grid", "family", "n", "spec", "without", "engine", "method", "answered_by", "verdict", "build_s",
              "engine_s", "wall_s", "cpu_s", "peak_mb", "load", "note"]


def run_engines(args) -> int:
    """End-to-end `btm-verify check` per grid, spec and ENGINE:METHOD (see the module docstring)."""
    import json

    configs = [tuple(c.split(":", 1)) if ":" in c else (c, "auto") for c in args.engines.split(",") if c]
    specs = [s for s in args.specs.split(",") if s]
    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / "design_time_engines.csv"
    rows = []
    print(f"{'grid':22} {'spec':8} {'engine:method':18} {'verdict':8} {'answered by':18} {'build':>6} "
          f"{'engine':>8} {'wall':>8} {'cpu':>8} {'peak MB':>8}")
    for grid in gen_drone.paper_grids(args.only):
        if args.family and grid.family not in args.family:
            continue
        bt = ROOT / "models" / f"{grid.name}.bt"
        for spec in specs:
            for engine, method in configs:
                row = _run_check(bt, spec, engine, method, args.timeout, args.mem_cap, json, args.without_monitor)
                row.update(grid=grid.name, family=grid.family, n=grid.n, spec=spec,
                           without=",".join(args.without_monitor), engine=engine,
                           method=method, load=Path("/proc/loadavg").read_text().split()[0])
                rows.append(row)
                print(f"{grid.name:22} {spec:8} {engine + ':' + method:18} {row['verdict']:8} "
                      f"{row['answered_by']:18} {row['build_s']:>6} {row['engine_s']:>8} {row['wall_s']:>8} "
                      f"{row['cpu_s']:>8} {row['peak_mb']:>8} load {row['load']} {row['note']}", flush=True)
                with csv_path.open("w", newline="") as fh:
                    w = csv.DictWriter(fh, E2E_FIELDS)
                    w.writeheader()
                    w.writerows(rows)
    print(f"wrote {csv_path}")
    return 0


def print_markdown(csv_file: Path) -> int:
    """The rows of a design_time_engines.csv as the table in docs/engines-abc.md."""
    with csv_file.open() as fh:
        rows = list(csv.DictReader(fh))
    print("| grid | spec | engine:method | answered by | verdict | build s | engine s | wall s | cpu s "
          "| peak MB | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['grid']} | {r['spec']} | {r['engine']}:{r['method']} | {r['answered_by']} | "
              f"{r['verdict']} | {r['build_s']} | {r['engine_s']} | {r['wall_s']} | {r['cpu_s']} | "
              f"{r['peak_mb']} | {r['load']} |")
    return 0


def _run_check(bt: Path, spec: str, engine: str, method: str, timeout: float, mem_cap: int, json,
               without=()) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-e2e-") as tmp:
        out, rss = Path(tmp) / "r.json", Path(tmp) / "rss"
        cmd = ["/usr/bin/time", "-f", "%M %U %S", "-o", str(rss), "prlimit", f"--as={mem_cap * 1024 * 1024}", "--",
               sys.executable, "-m", "btm_verify.cli", "check", str(bt), "--spec", spec, "--engine", engine,
               "--method", method, "--timeout", str(timeout), "--json", str(out), "-q"]
        cmd += [a for w in without for a in ("--without-monitor", w)]
        t = time.perf_counter()
        try:
            # the CLI's --timeout is per step (model build, each check): allow both
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=2 * timeout + 120, cwd=ROOT)
        except subprocess.TimeoutExpired:
            return {"verdict": "timeout", "answered_by": "", "build_s": "", "engine_s": "", "cpu_s": "",
                    "wall_s": round(time.perf_counter() - t, 1), "peak_mb": "", "note": "harness timeout"}
        wall = time.perf_counter() - t
        found = re.findall(r"^(\d+) ([\d.]+) ([\d.]+)\s*$", rss.read_text(), re.M) if rss.exists() else []
        row = {"wall_s": round(wall, 2), "peak_mb": round(int(found[-1][0]) / 1024) if found else "",
               "cpu_s": round(float(found[-1][1]) + float(found[-1][2]), 2) if found else "",
               "build_s": "", "engine_s": "", "answered_by": "", "note": ""}
        m = re.search(r"model built in ([\d.]+) s", proc.stdout)
        row["build_s"] = float(m.group(1)) if m else ""
        if out.exists():
            data = json.loads(out.read_text())
            res = [r for r in data["results"] if r["spec"] == spec]
            if res:
                r = res[0]
                row.update(verdict=r["verdict"], engine_s=round(r["seconds"], 2),
                           answered_by=r["method"])
                return row
        err = [ln for ln in proc.stderr.splitlines() if "error" in ln.lower()]
        row.update(verdict="timeout" if any("timeout" in e for e in err) else "error",
                   note=(err[-1] if err else proc.stderr.strip()[-160:])[:160])
        return row


if __name__ == "__main__":
    sys.exit(main())
