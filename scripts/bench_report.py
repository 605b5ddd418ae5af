#!/usr/bin/env python3
"""Benchmark: is the HTML counterexample report responsive on big traces?

    .venv/bin/python scripts/bench_report.py                 # 200 ticks x 300 nodes, and the drone report
    .venv/bin/python scripts/bench_report.py --ticks 1000 --nodes 1000

Builds reports with btm_verify.report (the same code as `check --html`):

* ``synthetic``: a random tree of --nodes nodes (composites of 2..5 children,
  names up to 20 characters), a trace of --ticks ticks in which each tick runs
  a random pre-order part of the tree (statuses, writes to 24 variables,
  choices, a monitor step) and a lasso over the last 20 ticks; no model file,
  so the tree is rebuilt from the trace as `replay --html` does without the model;
* ``drone``: the real counterexample of
  ``check models/drone_10x10.bt --spec safety --without-monitor collision``.

Each page is opened in headless Chromium (the Debian chromium and
chromium-driver, as in tests/report/test_report_html.py). Measured in the page:
first contentful paint and the end of our script's first drawing
(``window.btmReport.ready``), both from navigation start; then --steps steps
with the → key, each timed twice: the page's own work (the key handler plus
the style and layout of the new step, forced synchronously: "step ms") and
from the key event to the second animation frame after it ("to frame ms",
which includes waiting for the display's next frame, ~16 ms at 60 Hz).
Prints a table and writes bench_results/report_bench.csv.
"""
from __future__ import annotations

import argparse
import csv
import random
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

OUT = ROOT / "bench_results"
KINDS = ["sequence", "selector", "parallel"]
LEAVES = ["action", "check"]
STATUSES = ["success", "failure", "running"]


def synthetic_tree(rng: random.Random, n: int) -> list[dict]:
    """n nodes: (id, name, kind, children) in pre-order, composites with 2..5 children."""
    nodes = [{"id": "root", "name": "root", "kind": "sequence", "children": []}]
    open_ = [nodes[0]]
    while len(nodes) < n:
        parent = rng.choice(open_)
        kind = rng.choice(KINDS) if rng.random() < 0.3 else rng.choice(LEAVES)
        i = len(nodes)
        name = f"{kind[:3]}_{i}_" + "x" * rng.randint(0, 12)
        node = {"id": name, "name": name, "kind": kind, "children": []}
        nodes.append(node)
        parent["children"].append(node)
        if len(parent["children"]) >= rng.randint(2, 5):
            open_.remove(parent)
            if not open_:
                open_.append(node)
        if kind in KINDS:
            open_.append(node)
    return nodes


def synthetic_trace(rng: random.Random, tree: list[dict], n_ticks: int) -> dict:
    names = [f"var_{i}" for i in range(24)]
    state = {v: 0 for v in names}
    ticks = []
    for t in range(n_ticks):
        runs: list[dict] = []

        def visit(node, depth):
            runs.append({"id": node["id"], "name": node["name"], "kind": node["kind"], "depth": depth,
                         "status": rng.choice(STATUSES)})
            for c in node["children"]:
                if t == 0 or rng.random() < 0.8:  # tick 0 runs every node
                    visit(c, depth + 1)

        visit(tree[0], 0)
        actions = [r for r in runs if r["kind"] == "action"]
        writes, after = [], dict(state)
        for k, r in enumerate(rng.sample(actions, min(4, len(actions)))):
            var = rng.choice(names)
            new = (after[var] + 1) % 7
            writes.append({"var": var, "old": after[var], "new": new, "node": r["id"], "stmt": f"{r['id']}#1",
                           "order": k})
            after[var] = new
        monitors = [{"monitor": "m", "mode": "commit", "node": actions[0]["id"] if actions else "root",
                     "stmt": "m#1", "before": t % 5, "after": (t + 1) % 5,
                     "verdict": rng.choice(["safe", "unknown", "unsafe"]), "order": 9}]
        ticks.append({"index": t, "state": state, "choices": {f"pick#{t % 3}": rng.randint(0, 9)},
                      "ticked": True, "nodes": runs, "writes": writes, "monitors": monitors})
        state = after
    loop = max(0, n_ticks - 20)
    ticks[-1]["writes"] = []  # close the lasso: the state after the last tick is the loop start's
    return {"format": "btm-verify/tick-trace/1", "model": "synthetic", "file": "synthetic.bt",
            "spec": "live", "kind": "ltl", "verdict": "violated", "ticks": ticks,
            "final_state": ticks[loop]["state"], "final_choices": {}, "loop_start": loop,
            "without_monitors": [], "derived": [], "confirmed": True, "note": "synthetic benchmark trace"}


def synthetic_report(n_nodes: int, n_ticks: int, seed: int) -> tuple[str, int]:
    from btm_verify.report import html_text

    rng = random.Random(seed)
    tree = synthetic_tree(rng, n_nodes)
    trace = synthetic_trace(rng, tree, n_ticks)
    data = {"model": "synthetic", "file": "synthetic.bt", "engine": {"name": "none"}, "without_monitors": [],
            "results": [{"spec": "live", "kind": "ltl", "verdict": "violated", "method": "bdd", "seconds": 0.0,
                         "bound": None, "message": "", "trace": trace}]}
    return html_text(data), len({r["id"] for t in trace["ticks"] for r in t["nodes"]})


def drone_report(tmp: Path) -> tuple[str, int]:
    from btm_verify.cli import main

    page = tmp / "drone.html"
    rc = main(["check", str(ROOT / "models" / "drone_10x10.bt"), "-q", "--spec", "safety",
               "--without-monitor", "collision", "--html", str(page)])
    if rc != 1:
        raise SystemExit("the drone check did not find its counterexample")
    return page.read_text(encoding="utf-8"), 11


def browser(profile: str):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                f"--user-data-dir={profile}", "--window-size=1400,1000"):
        options.add_argument(arg)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


STEP_JS = """
const done = arguments[arguments.length - 1];
const t0 = performance.now();
document.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
void document.body.offsetHeight;  // style and layout of the new step, synchronously
const t1 = performance.now();
requestAnimationFrame(() => requestAnimationFrame(() => done([t1 - t0, performance.now() - t0])));
"""


def measure(driver, page: Path, steps: int) -> dict:
    driver.get(page.as_uri())
    time.sleep(0.3)  # let the first frames be painted and their timings recorded
    paint = driver.execute_script(
        "const p = performance.getEntriesByType('paint').find(e => e.name === 'first-contentful-paint');"
        "return p ? p.startTime : null")
    ready = driver.execute_script("return window.btmReport.ready")
    n_steps = int(driver.execute_script("return +document.getElementById('tick-slider').max")) + 1
    pairs = [driver.execute_async_script(STEP_JS) for _ in range(steps)]
    work = sorted(p[0] for p in pairs)
    frame = sorted(p[1] for p in pairs)

    def q(xs, f):
        return round(xs[int(f * (len(xs) - 1))], 2)

    return {"first_paint_ms": round(paint, 1) if paint is not None else "", "ready_ms": round(ready, 1),
            "steps_in_trace": n_steps, "step_ms_median": q(work, 0.5), "step_ms_p95": q(work, 0.95),
            "step_ms_max": q(work, 1.0), "to_frame_ms_median": q(frame, 0.5), "to_frame_ms_p95": q(frame, 0.95)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=200)
    ap.add_argument("--nodes", type=int, default=300)
    ap.add_argument("--steps", type=int, default=100, help="→ presses timed per page (default 100)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=OUT / "report_bench.csv")
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="bench-report-"))
    rows = []
    try:
        cases = []
        t = time.perf_counter()
        text, nodes = synthetic_report(args.nodes, args.ticks, args.seed)
        cases.append((f"synthetic {args.ticks} ticks", text, nodes, time.perf_counter() - t))
        t = time.perf_counter()
        text, nodes = drone_report(tmp)
        cases.append(("drone_10x10 safety", text, nodes, time.perf_counter() - t))
        driver = browser(str(tmp / "profile"))
        try:
            for name, text, nodes, build_s in cases:
                page = tmp / f"{len(rows)}.html"
                page.write_text(text, encoding="utf-8")
                row = {"report": name, "tree_nodes": nodes, "html_kb": round(len(text.encode()) / 1024),
                       "build_s": round(build_s, 2), **measure(driver, page, args.steps)}
                rows.append(row)
        finally:
            driver.quit()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cols = list(rows[0])
    print("  ".join(f"{c:>15}" for c in cols))
    for r in rows:
        print("  ".join(f"{str(r[c]):>15}" for c in cols))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, cols)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
