#!/usr/bin/env python3
"""Verdicts and CPU time of btm-verify against BehaVerify's own .smv, spec by spec.

    .venv/bin/python scripts/compare_behaverify.py DIR_OR_TREE... [--timeout S] [--mem-mb M]

For every BehaVerify model (`*.tree`, recursively) under the given paths:

* ours: `btm-verify import TREE` (BehaVerify's parser, our translation), then
  `btm-verify check MODEL.bt --all --json J --emit-smv OURS.smv` (the product's
  verdicts, counterexamples replayed by the interpreter);
* theirs: `behaverify nuxmv TREE DIR --generate` (BehaVerify 1.0.0, in its own
  venv, installed on first use), nuXmv's max/min rewritten for NuSMV 2.5.4
  (`bench_behaverify.nusmv_compat`), its k-th specification named `spec_k`;
* each spec k of both .smv files on the same NuSMV, one process per spec,
  `go` then `check_invar|check_ltlspec|check_ctlspec -P spec_k`, one after the
  other: CPU seconds (user + sys) of that NuSMV process, build included.

BehaVerify's k-th specification is our `spec_k` (the import numbers them in
file order). The table gives model, spec, kind, our verdict (from `check`),
BehaVerify's verdict, both NuSMV CPU times and their ratio (ours / theirs);
the CSV goes to bench_results/compare_behaverify.csv with the load average
before each model. Exit 1 if any verdict differs, 2 if a model could not be
compared at all (import error, BehaVerify error), else 0.
"""
from __future__ import annotations

import argparse
import csv
import json
import re
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_behaverify as bench  # noqa: E402  (BehaVerify's venv, the max/min rewrite, the launcher)

ROOT = bench.ROOT
OUT = ROOT / "bench_results" / "compare_behaverify"
CSV_PATH = ROOT / "bench_results" / "compare_behaverify.csv"
KIND = {"INVARSPEC": "invariant", "LTLSPEC": "ltl", "CTLSPEC": "ctl", "SPEC": "ctl"}
COMMAND = {"invariant": "check_invar", "ltl": "check_ltlspec", "ctl": "check_ctlspec"}
COLUMNS = ["model", "spec", "kind", "ours", "theirs", "agree", "ours_cpu_s", "theirs_cpu_s", "cpu_ratio",
           "ours_check_s", "theirs_check_s", "ours_cli_cpu_s", "load", "note"]


def trees(paths) -> list[Path]:
    out = []
    for p in map(Path, paths):
        out += sorted(p.rglob("*.tree")) if p.is_dir() else [p]
    return out


def name_specs(smv: str) -> tuple[str, list[str]]:
    """BehaVerify's .smv with its k-th spec named spec_k; the kinds in order."""
    kinds = []

    def sub(m):
        kinds.append(KIND[m.group(1)])
        return f"{m.group(1)} NAME spec_{len(kinds)} := "
    return re.sub(r"^(INVARSPEC|LTLSPEC|CTLSPEC)\s+", sub, smv, flags=re.M), kinds


def our_kinds(smv: str) -> dict:
    return {m.group(2): KIND[m.group(1)]
            for m in re.finditer(r"^(INVARSPEC|LTLSPEC|CTLSPEC|SPEC)\s+NAME\s+(\w+)\s*:=", smv, re.M)}


def limit(mem_mb: int):
    def pre():
        resource.setrlimit(resource.RLIMIT_AS, (mem_mb << 20, mem_mb << 20))
    return pre


def nusmv_check(nusmv: Path, smv: Path, kind: str, name: str, timeout: float, mem_mb: int) -> dict:
    """One NuSMV process: go, one check of `name`; verdict, CPU s (build included), check wall s."""
    with tempfile.TemporaryDirectory(prefix="cmp-bv-") as tmpdir:
        tmp = Path(tmpdir)
        script = tmp / "check.cmd"
        script.write_text("\n".join(["set on_failure_script_quits 1", "go", f"echo {bench.MARK} check",
                                     f"{COMMAND[kind]} -P {name}", f"echo {bench.MARK} done", "quit", ""]))
        run = bench.run_marked([str(nusmv), "-source", str(script), str(smv)], tmp, timeout,
                               preexec_fn=limit(mem_mb))
    lines, marks, finished, cpu = run.lines, run.marks, run.finished, run.cpu
    found = [ln for ln in lines if re.match(r"-- (specification|invariant) .* is (true|false)$", ln)]
    if not finished:
        verdict = "timeout"
    elif len(found) != 1:
        verdict = "error"
    else:
        verdict = "holds" if found[0].endswith("true") else "violated"
    check_s = round(marks["done"] - marks["check"], 2) if {"done", "check"} <= marks.keys() else None
    err = "" if verdict != "error" else next((ln for ln in lines if "rror" in ln), lines[-1] if lines else "")
    return {"verdict": verdict, "cpu": cpu, "check_s": check_s, "error": err[:160]}


def theirs_smv(exe: Path, tree: Path, work: Path) -> tuple[Path | None, list[str], str]:
    r = subprocess.run([str(exe), "nuxmv", str(tree), str(work / "bv"), "--generate", "--overwrite"],
                       capture_output=True, text=True)
    raw = work / "bv" / "nuxmv" / (tree.stem + ".smv")
    if r.returncode != 0 or not raw.exists():
        last = (r.stderr.strip() or r.stdout.strip() or "no output").splitlines()[-1]
        return None, [], f"BehaVerify failed: {last[:160]}"
    text, _n = bench.nusmv_compat(raw.read_text())
    text, kinds = name_specs(text)
    smv = work / "theirs.smv"
    smv.write_text(text)
    return smv, kinds, ""


def ours(tree: Path, work: Path, timeout: float) -> tuple[dict, Path | None, float | None, str]:
    """({spec: verdict}, our .smv, CPU s of `check`, error) from import + check --all."""
    bt = work / "ours.bt"
    r = subprocess.run([str(bench.BTMV), "import", str(tree), "-o", str(bt), "--force"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return {}, None, None, (r.stderr.strip().splitlines() or ["import failed"])[-1]
    js, smv = work / "ours.json", work / "ours.smv"
    for p in (js, smv):
        p.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="cmp-bv-") as tmpdir:
        m = bench.Measured([str(bench.BTMV), "check", str(bt), "--all", "-q", "--json", str(js),
                            "--timeout", f"{timeout:g}", "--emit-smv", str(smv)], Path(tmpdir),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        out = m.proc.communicate()[0].decode("utf-8", "replace")
        _rc, _wall, cpu, _rss = m.finish()
    if not js.exists():
        return {}, smv if smv.exists() else None, cpu, (out.strip().splitlines() or ["check failed"])[-1]
    verdicts = {x["spec"]: x["verdict"] for x in json.loads(js.read_text())["results"]}
    return verdicts, smv if smv.exists() else None, cpu, ""


def compare(tree: Path, exe: Path, nusmv: Path, args) -> list[dict]:
    work = OUT / re.sub(r"\W", "_", str(tree.resolve().relative_to(tree.resolve().anchor)))[-80:]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    load = bench.loadavg()
    base = {"model": tree.stem, "load": load}
    verdicts, our_smv, cli_cpu, err = ours(tree, work, args.timeout)
    if err:
        return [{**base, "spec": "-", "note": f"ours: {err}"}]
    their_smv, kinds, berr = theirs_smv(exe, tree, work)
    if berr:
        return [{**base, "spec": "-", "note": berr}]
    mine = our_kinds(our_smv.read_text()) if our_smv else {}
    rows = []
    for k, kind in enumerate(kinds, 1):
        name = f"spec_{k}"
        row = {**base, "spec": name, "kind": kind, "ours": verdicts.get(name, "missing"),
               "ours_cli_cpu_s": cli_cpu if k == 1 else ""}
        t = nusmv_check(nusmv, their_smv, kind, name, args.timeout, args.mem_mb)
        row.update(theirs=t["verdict"], theirs_cpu_s=t["cpu"], theirs_check_s=t["check_s"])
        if name in mine:
            o = nusmv_check(nusmv, our_smv, mine[name], name, args.timeout, args.mem_mb)
            row.update(ours_cpu_s=o["cpu"], ours_check_s=o["check_s"])
            if o["verdict"] in ("holds", "violated") and o["verdict"] != row["ours"]:
                row["note"] = f"our .smv on its own says {o['verdict']}"
        if t["verdict"] == "error":
            row["note"] = f"their .smv: {t['error']}"
        if isinstance(row.get("ours_cpu_s"), float) and t["verdict"] != "timeout" \
                and min(row["ours_cpu_s"], t["cpu"]) >= 0.05:  # the rusage clock ticks in 0.01 s
            row["cpu_ratio"] = round(row["ours_cpu_s"] / t["cpu"], 2)
        both = {row["ours"], row["theirs"]} <= {"holds", "violated"}
        row["agree"] = ("yes" if row["ours"] == row["theirs"] else "NO") if both else "-"
        rows.append(row)
        print(fmt(row), flush=True)
    return rows


def fmt(r: dict) -> str:
    def cell(k, w):
        v = r.get(k, "")
        return f"{'' if v is None else v!s:<{w}}"
    return " ".join(cell(k, w) for k, w in (("model", 22), ("spec", 8), ("kind", 9), ("ours", 9),
                                              ("theirs", 9), ("agree", 5), ("ours_cpu_s", 10),
                                              ("theirs_cpu_s", 12), ("cpu_ratio", 9), ("note", 0)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="directories (searched for *.tree) or .tree files")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per NuSMV check (default 600)")
    ap.add_argument("--mem-mb", type=int, default=8000, help="address-space cap per NuSMV (default 8000)")
    ap.add_argument("--csv", type=Path, default=CSV_PATH)
    args = ap.parse_args(argv)
    exe = bench.ensure_behaverify()
    nusmv = bench.nusmv_path(None)
    header = {k: k for k in ("model", "spec", "kind", "ours", "theirs", "agree", "ours_cpu_s",
                             "theirs_cpu_s", "cpu_ratio", "note")}
    print(fmt(header))
    rows = []
    for tree in trees(args.paths):
        got = compare(tree, exe, nusmv, args)
        for r in got:
            if r["spec"] == "-":
                print(fmt(r), flush=True)
        rows += got
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    with args.csv.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    bad = [r for r in rows if r.get("agree") == "NO"]
    failed = [r for r in rows if r["spec"] == "-"]
    agree = sum(1 for r in rows if r.get("agree") == "yes")
    print(f"{agree} specs agree, {len(bad)} disagree, {len(failed)} models not compared; csv: {args.csv}",
          file=sys.stderr)
    return 1 if bad else 2 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
