"""`check --junit`: JUnit XML from real NuSMV runs, checked by parsing it back."""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from junitparser import Error, Failure, JUnitXml

from btm_verify.cli import main

ROOT = Path(__file__).resolve().parents[2]
MEMORY = ROOT / "models" / "examples" / "memory.bt"
ONE_SHOT = ROOT / "models" / "examples" / "one_shot.bt"
DRONE = ROOT / "models" / "drone_10x10.bt"
SLOW = ROOT / "tests" / "fixtures" / "timeouts" / "slow_spec.bt"


def cases(path: Path) -> dict:
    xml = JUnitXml.fromfile(str(path))
    (suite,) = list(xml)
    return suite, {c.name: c for c in suite}


def test_one_case_per_spec_violation_is_a_failure_with_the_text_trace(tmp_path):
    out, js = tmp_path / "results.xml", tmp_path / "r.json"
    # one violated spec, G F p: a lasso (memory.bt's safe no_memory would be a finite path)
    assert main(["check", str(ONE_SHOT), "-q", "--junit", str(out), "--json", str(js)]) == 1
    ET.parse(out)  # well-formed XML
    report = json.loads(js.read_text())
    suite, by_name = cases(out)
    assert suite.name == report["model"] and suite.tests == len(report["results"])
    assert suite.failures == 1 and suite.errors == 0
    for r in report["results"]:
        case = by_name[r["spec"]]
        assert case.classname == report["model"]
        assert abs(case.time - r["seconds"]) < 1e-3
        if r["verdict"] == "holds":
            assert case.is_passed
            continue
        (failure,) = case.result
        assert isinstance(failure, Failure) and failure.type == "violated"
        trace = r["trace"]
        n, loop = len(trace["ticks"]), trace["loop_start"]
        assert failure.message.startswith(f"spec {r['spec']} (ltl) violated: counterexample of {n} ticks, "
                                          f"lasso, ticks {loop}..{n - 1} repeat forever")
        body = failure.text.splitlines()
        assert [line for line in body if line.startswith("tick ")] == [
            f"tick {i}" + ("   ↺ loop starts here" if i == loop else "") for i in range(n)]
        for tick in trace["ticks"]:
            for w in tick["writes"]:
                assert any(line.strip() == f"{w['var']}: {w['old']} → {w['new']}" for line in body)
        assert body[-1] == f"↺ back to tick {loop}"


def test_the_drone_crash_carries_the_grid_picture(tmp_path):
    out = tmp_path / "drone.xml"
    assert main(["check", str(DRONE), "--engine", "nusmv", "-q", "--spec", "safety", "--without-monitor",
                 "collision", "--junit", str(out)]) == 1  # NuSMV's counterexample (the race may pick ABC's)
    _, by_name = cases(out)
    (failure,) = by_name["safety"].result
    assert "final state x=2  y=4" in failure.message
    assert "ON AN OBSTACLE" in failure.text and "✗" in failure.text


def test_an_engine_timeout_is_an_error_and_earlier_results_stay(tmp_path):
    """slow_mult's BDD (a 10-bit product) takes NuSMV far longer than the 3 s --timeout;
    the specs before and after it are instant (tests/fixtures/timeouts/slow_spec.bt)."""
    out = tmp_path / "timeout.xml"
    page = tmp_path / "timeout.html"
    rc = main(["check", str(SLOW), "--engine", "nusmv", "-q", "--spec", "fast_first", "--spec", "slow_mult",
               "--spec", "fast_last", "--timeout", "3", "--junit", str(out), "--html", str(page)])
    assert rc == 2
    suite, by_name = cases(out)
    assert list(by_name) == ["fast_first", "slow_mult", "fast_last"]
    assert by_name["fast_first"].is_passed and by_name["fast_last"].is_passed
    (error,) = by_name["slow_mult"].result
    assert isinstance(error, Error) and error.type == "timeout"  # per-spec timeouts: the run went on
    assert "timeout" in error.message and "3 s" in error.message
    assert suite.errors == 1 and suite.failures == 0
    # the HTML page lists the spec the engine did not answer as a timeout
    data = json.loads(re.search(r'id="report-data">(.*?)</script>', page.read_text(), re.S).group(1))
    assert [(r["spec"], r["verdict"]) for r in data["results"]] == [("fast_first", "holds"), ("slow_mult", "timeout"),
                                                                   ("fast_last", "holds")]
    assert data["not_checked"] == []


def test_a_rerun_replaces_its_own_file_but_never_a_foreign_one(tmp_path):
    out = tmp_path / "r.xml"
    args = ["check", str(MEMORY), "-q", "--spec", "first_tick_runs", "--junit", str(out)]
    assert main(args) == 0
    assert main(args) == 0  # our own file: replaced
    foreign = tmp_path / "notes.xml"
    foreign.write_text("<notes>mine</notes>")
    assert main(["check", str(MEMORY), "-q", "--spec", "first_tick_runs", "--junit", str(foreign)]) == 2
    assert foreign.read_text() == "<notes>mine</notes>"
