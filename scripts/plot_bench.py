#!/usr/bin/env python3
"""The scaling figure of the design-time benchmarks, from their CSV files (matplotlib).

    .venv/bin/python scripts/plot_bench.py                      # bench_results/*.csv -> bench_results/scaling.{svg,png}
    .venv/bin/python scripts/plot_bench.py --dir bench_results/run2 --out docs/figures/scaling
    .venv/bin/python scripts/bench_design_time.py --plot        # the same, called from the benchmark

Reads (each one if present):

* ``design_time.csv`` of scripts/bench_design_time.py: one row per (grid,
  spec, source) with ``n``, ``family``, ``wall_s``, ``peak_mb``, ``verdict``;
  ``source`` is ``btm-verify`` (our .smv) or ``hand`` (the hand-written
  reference .smv); optional ``engine`` and ``method`` columns (default NuSMV,
  BDD) split our runs per engine and method;
* ``behaverify_side_by_side.csv`` (or ``behaverify.csv``) of
  scripts/bench_behaverify.py: per (grid, spec) BehaVerify's .smv (``bv_s``,
  ``bv_mb``) and ours (``ours_s``, ``ours_mb``) on the same NuSMV.

Draws grid size N (an N x N grid) against wall seconds (log scale) and peak
memory, one line per series: ours per engine/method solid with dots, the
hand-written and BehaVerify .smv dashed. Only runs with a verdict are drawn
(timeouts and errors are left out, and listed on stdout).
"""
from __future__ import annotations

import argparse
import csv
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_DIR = ROOT / "bench_results"
VERDICTS = ("holds", "violated")


def read_csv(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def design_points(rows: list[dict]) -> dict:
    """series label -> [(n, seconds, peak MB)] from design_time.csv rows."""
    out: dict = {}
    for r in rows:
        n, s, mb = _num(r.get("n")), _num(r.get("wall_s")), _num(r.get("peak_mb"))
        if r.get("verdict") not in VERDICTS or n is None or s is None:
            print(f"left out: {r.get('grid')} {r.get('spec')} {r.get('source')}: {r.get('verdict')} {r.get('note', '')}")
            continue
        engine = r.get("engine") or "NuSMV"
        if r.get("source") == "btm-verify":
            label = f"ours, {engine} {r.get('method') or 'bdd'}"
        else:
            label = f"hand-written .smv, {engine}"
        out.setdefault((f"{r['spec']} {r['family']}", label), []).append((n, s, mb))
    return out


def behaverify_points(rows: list[dict]) -> dict:
    out: dict = {}
    for r in rows:
        m = re.fullmatch(r"(\d+)x\d+_(\w+)", r.get("grid", ""))
        if not m:
            continue
        n, family = float(m.group(1)), m.group(2)
        for who, s_key, mb_key, v_key in (("BehaVerify .smv, NuSMV", "bv_s", "bv_mb", "bv_verdict"),
                                          ("ours (same harness), NuSMV", "ours_s", "ours_mb", "ours_verdict")):
            s, mb = _num(r.get(s_key)), _num(r.get(mb_key))
            if s is None or r.get(v_key) not in VERDICTS:
                print(f"left out: {r['grid']} {r.get('spec')} {who}: {r.get(v_key)}")
                continue
            out.setdefault((f"{r['spec']} {family}", who), []).append((n, s, mb))
    return out


def plot(series: dict, out_prefix: Path, title: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.fonttype"] = "none"  # text stays text: a small, searchable SVG
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(12, 4.8))
    groups = sorted({g for g, _ in series})  # one colour per spec and grid family
    sources = sorted({w for _, w in series})  # one marker per source (ours per engine/method, others)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for (group, who), pts in sorted(series.items()):
        pts = sorted(pts)
        ns = [p[0] for p in pts]
        ours = who.startswith("ours")
        style = dict(color=colours[groups.index(group) % len(colours)], marker="os^Dvx*P"[sources.index(who) % 8],
                     linestyle="-" if ours else "--", linewidth=1.6 if ours else 1.1, markersize=5)
        label = f"{group}: {who}"
        ax_t.plot(ns, [p[1] for p in pts], label=label, **style)
        if all(p[2] is not None for p in pts):
            ax_m.plot(ns, [p[2] for p in pts], label=label, **style)
    ax_t.set_yscale("log")
    for ax in (ax_t, ax_m):
        ax.set_xlabel("grid size N (N x N drone grid)")
        ax.grid(True, which="major", alpha=0.3)
    ax_t.set_ylabel("wall seconds to the verdict (log)")
    ax_m.set_ylabel("peak memory of the engine, MB")
    ax_t.set_title(title)
    ax_m.set_title("peak resident memory")
    handles, labels = ax_t.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.06 + 0.035 * ((len(labels) + 1) // 2), 1, 1))
    written = []
    for ext in ("svg", "png"):
        path = out_prefix.with_suffix(f".{ext}")
        fig.savefig(path, dpi=110)
        written.append(path)
    plt.close(fig)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR, help="folder of the CSV files (default bench_results/)")
    ap.add_argument("--out", type=Path, help="output path without suffix (default DIR/scaling)")
    ap.add_argument("--title", default="design-time check of the drone models")
    args = ap.parse_args(argv)
    series: dict = {}
    found = []
    design = args.dir / "design_time.csv"
    if design.exists():
        series.update(design_points(read_csv(design)))
        found.append(design)
    for name in ("behaverify_side_by_side.csv", "behaverify.csv"):
        bv = args.dir / name
        if bv.exists():
            series.update(behaverify_points(read_csv(bv)))
            found.append(bv)
            break
    if not series:
        print(f"no benchmark results in {args.dir} (run scripts/bench_design_time.py or "
              "scripts/bench_behaverify.py first)", file=sys.stderr)
        return 2
    out = args.out or args.dir / "scaling"
    out.parent.mkdir(parents=True, exist_ok=True)
    for path in plot(series, out, args.title):
        print(f"wrote {path} (from {', '.join(p.name for p in found)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
