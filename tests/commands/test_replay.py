"""`btm-verify replay` on hostile reports: every malformed input is one line with exit 2,
and a report is not drawn over a model that changed since it was written."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from btm_verify.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "models" / "examples"
pytestmark = pytest.mark.engine


@pytest.fixture(scope="module")
def report(tmp_path_factory, nusmv):
    """A real report of the drone-like example with a view, and the model it came from."""
    d = tmp_path_factory.mktemp("replay")
    for name in ("design_drone.bt", "design_drone.policy.csv"):
        shutil.copy(EXAMPLES / name, d / name)
    out = d / "r.json"
    rc = main(["check", str(d / "design_drone.bt"), "--spec", "safety", "--without-monitor", "collision",
               "--json", str(out), "-q"])
    assert rc == 1
    return d, json.loads(out.read_text())


def _replay(tmp_path, capsys, content, *extra) -> tuple[int, str]:
    path = tmp_path / "bad.json"
    path.write_bytes(content if isinstance(content, bytes) else json.dumps(content).encode())
    rc = main(["replay", str(path), *extra])
    return rc, capsys.readouterr().err


def test_the_report_replays(report, tmp_path, capsys):
    d, doc = report
    rc, err = _replay(tmp_path, capsys, doc)
    assert rc == 0 and err == ""


def _trace(doc):
    return next(r["trace"] for r in doc["results"] if r["trace"])


def _mutants(doc):
    def edit(f):
        new = json.loads(json.dumps(doc))
        f(_trace(new))
        return new

    yield "a list", [doc]
    yield "a number", 42
    yield "a string", "report"
    yield "null", None
    yield "not UTF-8", b'{"results": ["\xff\xfe"]}'
    yield "not JSON", b"{not json"
    yield "results not a list", {**doc, "results": {"a": 1}}
    yield "a result not an object", {**doc, "results": [3]}
    yield "state null", edit(lambda t: t["ticks"][0].__setitem__("state", None))
    yield "state value an object", edit(lambda t: t["ticks"][0]["state"].__setitem__("x", {"a": 1}))
    yield "string depth", edit(lambda t: t["ticks"][0]["nodes"][0].__setitem__("depth", "1"))
    yield "boolean index", edit(lambda t: t["ticks"][0].__setitem__("index", True))
    yield "ticks missing", edit(lambda t: t.pop("ticks"))
    yield "loop_start out of range", edit(lambda t: t.__setitem__("loop_start", 99))
    yield "node not an object", edit(lambda t: t["ticks"][0]["nodes"].__setitem__(0, "root"))
    yield "huge depth", edit(lambda t: t["ticks"][0]["nodes"][0].__setitem__("depth", 10 ** 30))
    yield "nested too deeply", ("[" * 100_000 + "]" * 100_000).encode()


CASES = ["a list", "a number", "a string", "null", "not UTF-8", "not JSON", "results not a list",
         "a result not an object", "state null", "state value an object", "string depth", "boolean index",
         "ticks missing", "loop_start out of range", "node not an object", "huge depth", "nested too deeply"]


@pytest.mark.parametrize("case", CASES)
def test_malformed_reports_are_one_line(case, report, tmp_path, capsys):
    mutants = dict(_mutants(report[1]))
    assert sorted(mutants) == sorted(CASES)
    content = mutants[case]
    rc, err = _replay(tmp_path, capsys, content)
    assert rc == 2, case
    assert err.count("\n") == 1 and "Traceback" not in err and "bad.json" in err, err


def test_a_changed_model_is_named(report, tmp_path, capsys):
    d, doc = report
    csv = d / "design_drone.policy.csv"
    before = csv.read_text()
    try:
        csv.write_text(before.replace("left", "right", 1))  # the obstacles / policy changed
        rc, err = _replay(tmp_path, capsys, doc)
        assert rc == 2 and "changed since the report" in err and err.count("\n") == 1
        rc, err = _replay(tmp_path, capsys, doc, "--no-view")  # the saved trace alone still shows
        assert rc == 0
    finally:
        csv.write_text(before)


def test_a_renamed_variable_is_a_clear_error(report, tmp_path, capsys):
    d, doc = report
    doc = json.loads(json.dumps(doc))
    doc.pop("model_sha256")  # an older report: no hash, so the variable names are compared
    for t in [r["trace"] for r in doc["results"] if r["trace"]]:
        for tick in t["ticks"]:
            tick["state"]["xpos"] = tick["state"].pop("x")
        t["final_state"]["xpos"] = t["final_state"].pop("x")
    rc, err = _replay(tmp_path, capsys, doc)
    assert rc == 2 and "'xpos'" in err and "does not have" in err and err.count("\n") == 1


def test_replay_html_never_writes_over_its_inputs(report, capsys):
    d, doc = report
    rpt = d / "r.json"
    before = rpt.read_bytes()
    for target in (rpt, d / "design_drone.bt", d / "design_drone.policy.csv"):
        for force in ([], ["--force"]):
            assert main(["replay", str(rpt), "--html", str(target), *force]) == 2
            assert "refusing" in capsys.readouterr().err
    assert rpt.read_bytes() == before


def test_a_byte_order_mark_is_accepted(report, tmp_path, capsys):
    rc, err = _replay(tmp_path, capsys, b"\xef\xbb\xbf" + json.dumps(report[1]).encode())
    assert rc == 0 and err == ""
