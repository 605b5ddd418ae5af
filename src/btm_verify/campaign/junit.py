"""JUnit XML of a campaign, built with the report package's JUnit helpers
(report/junit.py, junitparser) so that `check --junit` and `matrix --junit`
read the same in CI.

One test suite per model; one case per job, named `spec [monitor setting]`
(plus the encoding/engine/method when not the defaults). holds -> passed;
violated -> <failure type="violated"> with the trace summary and the tick
trace as text; unknown -> <error type="unknown"> (like `check`'s exit code 2);
timeout -> <error type="timeout">; error -> <error type="error">.
"""
from __future__ import annotations

OPTIONAL = ("encoding", "engine", "method")
DEFAULTS = ("dfa", "auto")


def campaign_junit(plan_name: str, jobs, results) -> str:
    """The JUnit XML document of `results` (one per job, in order)."""
    from junitparser import TestSuite

    from ..report.junit import junit_text

    suites: dict[str, TestSuite] = {}
    for job, res in zip(jobs, results):
        suite = suites.get(job.model)
        if suite is None:
            suite = suites[job.model] = TestSuite(job.model_name)
            suite.add_property("file", job.model)
            suite.add_property("campaign", plan_name)
        suite.add_testcase(_case(job, res))
    for suite in suites.values():
        suite.update_statistics()
    return junit_text(list(suites.values()))


def _case(job, res):
    from junitparser import Error, Failure, TestCase

    from ..report.junit import trace_summary, trace_text, xml_text

    dims = job.dimensions()
    extra = [f"{c}={dims[c]}" for c in OPTIONAL if dims[c] not in DEFAULTS]
    name = f"{job.spec} [{job.variant}]" + (" " + " ".join(extra) if extra else "")
    case = TestCase(name, classname=job.model_name, time=round(res.seconds, 3))
    if res.verdict == "violated":
        if res.trace is not None:
            result = Failure(xml_text(trace_summary(res.trace)), "violated")
            result.text = xml_text(trace_text(res.trace))
        else:
            result = Failure(f"spec {job.spec} violated (no counterexample printed)", "violated")
        case.result = [result]
    elif res.verdict == "unknown":
        bound = f" up to bound {res.bound}" if res.bound else ""
        case.result = [Error(f"spec {job.spec}: unknown, no counterexample{bound} (not proven)", "unknown")]
    elif res.verdict in ("timeout", "error"):
        case.result = [Error(xml_text(res.message or res.verdict), res.verdict)]
    return case
