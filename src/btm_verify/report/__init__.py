"""Reports of a `check` run for people and for CI.

* HTML (`check --html R.html`, `replay R.json --html R.html`): one
  self-contained page, an interactive counterexample viewer (report/data.py
  gathers the data, report/layout.py lays out the tree, report/html.py embeds
  it safely into assets/page.html with assets/report.js and report.css).
* JUnit XML (`check --junit R.xml`): report/junit.py, with junitparser.

Both start from the dict `check --json` writes (traces/report_file.py), so a
saved JSON report gives the same HTML page as the run itself. Files are
written through the run's `outputs.Outputs` (never over an input).

    from btm_verify.report import html_text
    page = html_text(json.load(open("r.json")), model)   # model optional
"""
from __future__ import annotations

__all__ = ["html_text", "junit_report", "write_check_reports", "saved_report_html"]


def html_text(check_json: dict, model=None) -> str:
    """The HTML page of `check_json` (with the checked `model` if at hand)."""
    from .data import report_data
    from .html import render_html

    return render_html(report_data(check_json, model))


def not_checked(check_json: dict, specs) -> list[str]:
    """The names of `specs` without a result in `check_json` (the engine failed first)."""
    answered = {r["spec"] for r in check_json.get("results", [])}
    return [s.name for s in specs if s.name not in answered]


def junit_report(check_json: dict, model, specs, fault=None) -> str:
    """JUnit XML of one `check` run; `specs`: the specs it was asked to check
    (those without a result were stopped by `fault`, an EngineError)."""
    from .junit import junit_suite, junit_text

    message = fault.one_line() if fault is not None else None
    return junit_text(junit_suite(check_json, model, not_checked(check_json, specs), message))


def write_check_reports(outputs, html_path, junit_path, check_json: dict, model, specs, fault=None) -> None:
    """The --html and --junit files of `check` (paths already claimed in `outputs`).
    The page lists the specs the engine did not answer, with its message."""
    if html_path is not None:
        message = fault.one_line() if fault is not None else ""
        missing = [{"spec": name, "message": message} for name in not_checked(check_json, specs)]
        outputs.write_text(html_path, html_text({**check_json, "not_checked": missing}, model))
    if junit_path is not None:
        outputs.write_text(junit_path, junit_report(check_json, model, specs, fault))


def saved_report_html(data: dict, model=None, spec: str | None = None) -> str:
    """`replay --html`: the page of a saved `check --json` report `data` (or a
    single saved trace), for one spec or all. `model`: the report's model, if
    it is still there unchanged (replay checks that); without it the tree is
    rebuilt from the nodes that ran and no view is drawn."""
    from ..traces.ticktrace import FORMAT

    if data.get("format") == FORMAT:  # a bare tick trace
        data = {"model": data.get("model"), "file": data.get("file"), "engine": {},
                "without_monitors": data.get("without_monitors", []),
                "results": [{"spec": data.get("spec"), "kind": data.get("kind"), "verdict": data.get("verdict"),
                             "method": "", "seconds": None, "bound": None, "message": "", "trace": data}]}
    if spec:
        data = {**data, "results": [r for r in data.get("results", []) if r.get("spec") == spec]}
    return html_text(data, model)
