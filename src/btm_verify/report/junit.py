"""JUnit XML for CI (GitHub Actions, GitLab, Jenkins), written with junitparser.

One test suite per model (its name), one test case per (model, spec):

* holds: a passing case;
* violated: a failure; message = the trace summary (one line), type
  ``violated``, body = the tick trace as text (as `check` prints it, with the
  model's view);
* unknown (a bounded method found no counterexample): an error of type
  ``unknown``, like the exit code 2 of `check`;
* not checked because the engine failed: an error of type ``engine error``
  with the engine's message.

Case names are the spec names, class names the model's name, times the
engine's seconds. A lemma's case and a case checked under lemmas say so in
their system-out (``lemma: proved, assumed …``, ``assumes lemmas: a, b``). The suite carries the model file and engine as properties.
"""
from __future__ import annotations

import io
import re

from junitparser import Error, Failure, JUnitXml, TestCase, TestSuite


def plain_text(renderable, width: int = 120) -> str:
    """A rich renderable as plain text (no colours)."""
    from rich.console import Console

    console = Console(width=width, record=True, color_system=None, file=io.StringIO())
    console.print(renderable)
    return console.export_text()


def trace_summary(trace: dict) -> str:
    """One line: what the counterexample is and where it ends."""
    from ..traces.render import assignments

    n = len(trace["ticks"])
    shape = (f"lasso, ticks {trace['loop_start']}..{n - 1} repeat forever"
             if trace.get("loop_start") is not None else "finite path")
    words = [f"spec {trace['spec']} ({trace['kind']}) violated: counterexample of {n} tick{'s' if n != 1 else ''}, {shape}"]
    if trace.get("confirmed"):
        words.append("confirmed by the interpreter")
    if trace.get("without_monitors"):
        words.append(f"without monitor {', '.join(trace['without_monitors'])}")
    if trace.get("final_state") and trace.get("loop_start") is None:
        words.append(f"final state {assignments(trace['final_state'])}")
    return "; ".join(words)


def trace_text(trace: dict, model=None) -> str:
    """The tick trace as `check` prints it, plus the model's view if it has one."""
    from .. import views
    from ..traces.render import render
    from ..traces.ticktrace import from_dict

    tt = from_dict(trace)
    text = plain_text(render(tt))
    picture = views.render(model, tt.states(), loop_start=tt.loop_start) if model is not None and model.views else None
    return text + (plain_text(picture) if picture is not None else "")


def junit_suite(check_json: dict, model=None, not_checked=(), fault: str | None = None) -> TestSuite:
    """The suite of one `check` run: `check_json` as `check --json` writes it;
    `not_checked`: spec names the engine did not answer because of `fault`."""
    suite = TestSuite(check_json.get("model", "model"))
    suite.add_property("file", str(check_json.get("file", "")))
    engine = check_json.get("engine") or {}
    suite.add_property("engine", " ".join(str(engine.get(k, "")) for k in ("name", "version")).strip())
    for r in check_json.get("results", []):
        case = TestCase(r["spec"], classname=check_json.get("model", "model"), time=float(r.get("seconds") or 0))
        if r["verdict"] == "violated":
            trace = r.get("trace")
            if trace is not None:
                result = Failure(xml_text(trace_summary(trace)), "violated")
                result.text = xml_text(trace_text(trace, model))
            else:
                result = Failure(f"spec {r['spec']} violated (no counterexample printed)", "violated")
            case.result = [result]
        elif r["verdict"] == "timeout":
            result = Error(f"spec {r['spec']}: timeout, no verdict ({r.get('message') or 'timed out'})", "timeout")
            case.result = [result]
        elif r["verdict"] == "unknown":
            bound = f" up to bound {r['bound']}" if r.get("bound") else ""
            result = Error(f"spec {r['spec']}: unknown, no counterexample{bound} (not proven)", "unknown")
            if r.get("message"):
                result.text = xml_text(str(r["message"]))
            case.result = [result]
        lemma_note = _lemma_note(r)
        if lemma_note:
            case.system_out = lemma_note
        suite.add_testcase(case)
    for name in not_checked:
        case = TestCase(name, classname=check_json.get("model", "model"), time=0.0)
        case.result = [Error(xml_text(f"spec {name} not checked: {fault or 'the engine failed'}"), "engine error")]
        suite.add_testcase(case)
    suite.update_statistics()
    return suite


def _lemma_note(r: dict) -> str:
    """The case's lemma facts (lemmas.py): a lemma proved and assumed or not; the
    lemmas a spec assumed."""
    words = []
    if r.get("kind") == "lemma":
        words.append("lemma: proved, assumed by the specs after it" if r.get("assumed")
                     else f"lemma: {r['verdict']}, not assumed")
    if r.get("assumes"):
        words.append("assumes lemmas: " + ", ".join(r["assumes"]))
    return "\n".join(words)


_NOT_XML = re.compile("[^\u0009\u000a\u000d\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_text(text: str) -> str:
    """`text` without the characters XML 1.0 cannot carry (control characters)."""
    return _NOT_XML.sub("\ufffd", text)


def junit_text(suites) -> str:
    """The suites (a TestSuite or a list of them) as one JUnit XML document,
    marked as generated by btm-verify (so a rerun may replace the file)."""
    xml = JUnitXml()
    for s in suites if isinstance(suites, (list, tuple)) else [suites]:
        xml.add_testsuite(s)
    xml.update_statistics()
    buf = io.BytesIO()
    xml.write(buf, pretty=True)
    text = buf.getvalue().decode("utf-8")
    head, sep, rest = text.partition("?>")
    return f"{head}{sep}\n<!-- generated by btm-verify -->{rest}" if sep else text
