"""The py_trees oracle at scale: many more and bigger random trees than the CI test.

    .venv/bin/python scripts/bench_pytrees_oracle.py [--trees 5000] [--ticks 12] [--nodes 22]
        [--smv-trees 400]

Every tree of tests/randmodels.py `oracle_case` (all node kinds py_trees has)
runs on real py_trees and in the interpreter, every node's status in every
tick compared; the first `--smv-trees` of them (plus btm-verify's own
success_on_one_or_all_fail) are also checked on NuSMV in batches of 40, as
tests/interp/test_pytrees_oracle.py does. Prints a table and writes
bench_results/pytrees_oracle.csv.
"""
from __future__ import annotations

import argparse
import csv
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import py_trees  # noqa: E402
import test_pytrees_oracle as oracle  # noqa: E402
from randmodels import ORACLE_KINDS, oracle_case  # noqa: E402

from btm_verify.engines import Property, find_engine  # noqa: E402
from btm_verify.ir.lower import lower  # noqa: E402
from btm_verify.smv.emit import render  # noqa: E402


def interpreter_vs_pytrees(n, ticks, nodes):
    bad, node_ticks = 0, 0
    for seed in range(n):
        case = oracle_case(100_000 + seed, ticks, prefix=f"t{seed}_", kinds=oracle.PY_KINDS, max_nodes=nodes)
        want = oracle.run_pytrees(case)
        bad += oracle._diff(case, oracle.run_interpreter(case), want) is not None
        node_ticks += sum(s is not None for tick in want for s in tick.values())
    return bad, node_ticks


def nusmv_vs_interpreter(n, nodes):
    nusmv = find_engine("nusmv")
    bad = []
    for start in range(0, n, oracle.BATCH):
        cases = [oracle_case(200_000 + s, oracle.TICKS, prefix=f"t{s}_", kinds=ORACLE_KINDS, max_nodes=nodes)
                 for s in range(start, min(n, start + oracle.BATCH))]
        expected = [oracle.run_interpreter(c) for c in cases]
        ts = lower(oracle.batch_model(cases, expected), {})
        with tempfile.TemporaryDirectory() as d:
            smv = Path(d) / "oracle.smv"
            smv.write_text(render(ts))
            res = {r.name: r.verdict for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
        verdicts = {p.spec: res[p.name] for p in ts.specs}
        if verdicts.pop("control") != "violated":
            bad.append("control")
        bad += [k for k, v in verdicts.items() if v != "holds"]
    return bad


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trees", type=int, default=5000)
    p.add_argument("--ticks", type=int, default=12)
    p.add_argument("--nodes", type=int, default=22)
    p.add_argument("--smv-trees", type=int, default=400)
    a = p.parse_args(argv)
    py_trees.decorators.time = oracle._CLOCK  # py_trees' Timeout on the tick clock
    rows = []
    t0 = time.perf_counter()
    bad, node_ticks = interpreter_vs_pytrees(a.trees, a.ticks, a.nodes)
    rows.append(("interpreter vs py_trees", a.trees, node_ticks, bad, round(time.perf_counter() - t0, 1)))
    t0 = time.perf_counter()
    smv_bad = nusmv_vs_interpreter(a.smv_trees, a.nodes)
    rows.append(("NuSMV vs interpreter", a.smv_trees, "", len(smv_bad), round(time.perf_counter() - t0, 1)))
    head = ("comparison", "trees", "node-ticks", "disagreeing trees", "seconds")
    print(" | ".join(head))
    for r in rows:
        print(" | ".join(map(str, r)))
    out = ROOT / "bench_results" / "pytrees_oracle.csv"
    out.parent.mkdir(exist_ok=True)
    with out.open("w", newline="") as f:
        csv.writer(f).writerows([head, *rows])
    print(f"wrote {out}")
    return 1 if bad or smv_bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
