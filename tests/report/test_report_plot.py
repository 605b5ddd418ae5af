"""scripts/plot_bench.py: the scaling figure drawn from benchmark CSVs (matplotlib)."""
from __future__ import annotations

import csv
import importlib.util
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def plot_bench():
    spec = importlib.util.spec_from_file_location("plot_bench", ROOT / "scripts" / "plot_bench.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def write_csv(path: Path, rows: list[dict]):
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def test_figure_from_both_benchmarks(tmp_path, capsys):
    design = [
        {"grid": f"drone_{n}x{n}_dense", "family": "dense", "n": n, "spec": "safety", "source": src,
         "verdict": "holds", "wall_s": s, "peak_mb": mb, "note": ""}
        for n, src, s, mb in [(10, "btm-verify", 0.8, 45), (15, "btm-verify", 5.8, 79), (20, "btm-verify", 30, 200),
                              (10, "hand", 1.1, 48), (15, "hand", 11.2, 124), (20, "hand", "", "")]
    ]
    design[-1]["verdict"] = "timeout"
    write_csv(tmp_path / "design_time.csv", design)
    write_csv(tmp_path / "behaverify_side_by_side.csv", [
        {"grid": "10x10_dense", "spec": "safety", "bv_s": 2.5, "bv_mb": 60, "bv_verdict": "holds",
         "ours_s": 0.9, "ours_mb": 44, "ours_verdict": "holds"}])
    assert plot_bench().main(["--dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "left out: drone_20x20_dense safety hand: timeout" in out
    svg = (tmp_path / "scaling.svg").read_text()
    ET.fromstring(svg)  # well-formed
    for label in ("safety dense: ours, NuSMV bdd", "safety dense: hand-written .smv, NuSMV",
                  "safety dense: BehaVerify .smv, NuSMV", "grid size N"):
        assert label in svg
    assert (tmp_path / "scaling.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_no_results_is_a_plain_error(tmp_path, capsys):
    assert plot_bench().main(["--dir", str(tmp_path)]) == 2
    assert "no benchmark results" in capsys.readouterr().err
