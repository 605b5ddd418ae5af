"""Reports of a `check` run for people and for CI.

* HTML (`check --html R.html`, `replay R.json --html R.html`): one
  self-contained page, an interactive counterexample viewer (report/data.py
  gathers the data, report/layout.py lays out the tree, report/html.py embeds
  it safely into assets/page.html with assets/report.js and report.css).
* JUnit XML (`check --junit R.xml`): report/junit.py, with junitparser.

Both start from the dict `check --json` writes (see commands/check.py), so a
saved JSON report gives the same HTML page as the run itself.

    from btm_verify.report import write_html
    write_html("r.html", json.load(open("r.json")), model)   # model optional
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["write_html", "write_check_reports", "html_from_saved"]


def write_html(path, check_json: dict, model=None) -> None:
    """The HTML report of `check_json` (with the checked `model` if at hand)."""
    from .data import report_data
    from .html import render_html

    Path(path).write_text(render_html(report_data(check_json, model)), encoding="utf-8")


def write_check_reports(html_path, junit_path, check_json: dict, model, specs, fault=None) -> None:
    """The --html and --junit outputs of `check`; `specs` are the specs it was
    asked to check (those without a result were stopped by `fault`)."""
    if html_path:
        write_html(html_path, check_json, model)
    if junit_path:
        from .junit import junit_suite, write_junit

        answered = {r["spec"] for r in check_json.get("results", [])}
        missing = [s.name for s in specs if s.name not in answered]
        message = fault.one_line() if fault is not None else None
        write_junit(junit_path, junit_suite(check_json, model, missing, message))


def html_from_saved(data: dict, html_path, spec: str | None = None) -> None:
    """`replay --html`: the page of a saved `check --json` report (or a single
    saved trace), for one spec or all; the model is loaded from the trace's
    file when it is still there."""
    from ..traces.ticktrace import FORMAT

    if data.get("format") == FORMAT:  # a bare tick trace
        data = {"model": data.get("model"), "file": data.get("file"), "engine": {},
                "without_monitors": data.get("without_monitors", []),
                "results": [{"spec": data.get("spec"), "kind": data.get("kind"), "verdict": data.get("verdict"),
                             "method": "", "seconds": None, "bound": None, "message": "", "trace": data}]}
    if spec:
        data = {**data, "results": [r for r in data.get("results", []) if r.get("spec") == spec]}
    write_html(html_path, data, _model(data.get("file")))


def _model(file):
    import os

    from ..dsl import load
    from ..errors import BtmError

    try:
        return load(file) if file and os.path.isfile(file) else None
    except BtmError:
        return None
