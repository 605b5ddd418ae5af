"""The HTML report (`check --html`, `replay --html`) in a real headless Chromium.

Every expectation is computed from the JSON report of the same run (real
NuSMV counterexamples): the node statuses of each tick, the variables that
change, the drone's cell. A screenshot of each report lands in
bench_results/report_screenshots/ (not committed) for people to look at.
"""
from __future__ import annotations

import json
import re
import shutil
import tempfile
from pathlib import Path

import pytest

from btm_verify.cli import main

ROOT = Path(__file__).resolve().parents[2]
MEMORY = ROOT / "models" / "examples" / "memory.bt"
ONE_SHOT = ROOT / "models" / "examples" / "one_shot.bt"
SHOTS = ROOT / "bench_results" / "report_screenshots"
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    if not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()):
        pytest.fail("the report tests need Debian's chromium and chromium-driver (scripts/_bootstrap.sh installs them)")
    profile = tempfile.mkdtemp(prefix="btm-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                f"--user-data-dir={profile}", "--window-size=1400,1000"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(20)
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def check_report(tmp_path, model, *args) -> tuple[Path, dict]:
    """Run `check … --json --html` for real; the page and the JSON report."""
    html, js = tmp_path / "report.html", tmp_path / "report.json"
    rc = main(["check", str(model), "-q", "--json", str(js), "--html", str(html), *args])
    assert rc == 1, "these models have a violated spec"
    return html, json.loads(js.read_text())


def open_page(driver, path: Path):
    driver.get(path.as_uri())
    assert driver.execute_script("return document.body.dataset.ready") == "true", driver.get_log("browser")
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == [], errors


def screenshot(driver, name: str):
    SHOTS.mkdir(parents=True, exist_ok=True)
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(1400, min(height + 40, 3000))
    assert driver.save_screenshot(str(SHOTS / f"{name}.png"))
    driver.set_window_size(1400, 1000)


def page_state(driver) -> dict:
    """What the page shows now: step, node statuses, changed variables, drone cell."""
    return driver.execute_script("""
        const grid = document.querySelector('svg.gridview');
        return {
          step: Number(document.body.dataset.step), kind: document.body.dataset.stepKind,
          status: Object.fromEntries([...document.querySelectorAll('#tree g.node')].map(g => [g.dataset.id, g.dataset.status])),
          changed: [...document.querySelectorAll('#vars tr[data-changed=true]')].map(r => r.dataset.var),
          shown: Object.fromEntries([...document.querySelectorAll('#vars tbody tr')].map(r => [r.dataset.var, r.querySelector('td.before').textContent])),
          drone: grid ? grid.dataset.drone : null, crash: grid ? grid.dataset.crash : null,
          choices: [...document.querySelectorAll('#choices tr')].map(r => r.dataset.key),
          verdicts: [...document.querySelectorAll('#monitors tbody tr td.mv')].map(td => td.textContent),
        };""")


def fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "{" + ", ".join(map(fmt, v)) + "}"
    return str(v)


def expected_steps(trace: dict) -> list[dict]:
    """Per step (each tick, then the end of a finite path): before, after, statuses."""
    ticks, loop = trace["ticks"], trace["loop_start"]
    out = []
    for i, t in enumerate(ticks):
        after = ticks[i + 1]["state"] if i + 1 < len(ticks) else (
            ticks[loop]["state"] if loop is not None else trace["final_state"] or None)
        out.append({"kind": "tick", "before": t["state"], "after": after,
                    "status": {n["id"]: n["status"] for n in t["nodes"]}, "tick": t})
    if loop is None and trace["final_state"]:
        out.append({"kind": "end", "before": trace["final_state"], "after": None, "status": {}, "tick": None})
    return out


def assert_step_matches(driver, exp: dict, all_nodes: set, view: dict | None):
    got = page_state(driver)
    assert got["kind"] == exp["kind"]
    assert set(got["status"]) == all_nodes
    assert {k: v for k, v in got["status"].items() if v != "none"} == exp["status"]
    changed = [] if exp["after"] is None else [v for v in exp["before"] if exp["before"][v] != exp["after"][v]]
    assert got["changed"] == changed
    assert got["shown"] == {k: fmt(v) for k, v in exp["before"].items()}
    if exp["tick"] is not None:
        assert got["choices"] == list(exp["tick"]["choices"])
        assert got["verdicts"] == [m["verdict"] for m in exp["tick"]["monitors"]]
    if view is not None:
        x, y = exp["before"][view["x"]], exp["before"][view["y"]]
        assert got["drone"] == f"{x},{y}"
        assert got["crash"] == ("true" if [x, y] in view["obstacles"] else "false")
    return got


def press(driver, key):
    from selenium.webdriver.common.by import By

    driver.find_element(By.TAG_NAME, "body").send_keys(key)


@pytest.mark.parametrize("name", ["drone_10x10", "drone_10x10_sparse"])  # crash after 1 tick / after 2 ticks
def test_drone_counterexample_statuses_changes_and_grid_match_the_json(browser, tmp_path, name):
    from selenium.webdriver.common.keys import Keys

    bt = ROOT / "models" / f"{name}.bt"
    html, report = check_report(tmp_path, bt, "--spec", "safety", "--without-monitor", "collision")
    trace = report["results"][0]["trace"]
    open_page(browser, html)
    data = browser.execute_script("return window.btmReport.data")
    view = data["views"][0]
    assert view["kind"] == "grid" and view["width"] == 10
    all_nodes = {n["id"] for n in data["tree"]["nodes"]}
    assert not data["tree"]["partial"] and len(all_nodes) == 11  # the whole tree, also nodes that did not run
    steps = expected_steps(trace)
    assert steps[-1]["kind"] == "end"  # a finite path: the last step is the crash state
    for k, exp in enumerate(steps):
        got = assert_step_matches(browser, exp, all_nodes, view)
        assert got["step"] == k
        press(browser, Keys.ARROW_RIGHT)
    assert page_state(browser)["crash"] == "true"  # the end: the drone on an obstacle
    screenshot(browser, f"{name}_safety")
    for k in reversed(range(len(steps) - 1)):
        press(browser, Keys.ARROW_LEFT)
        assert page_state(browser)["step"] == k
    # node names link to their line in the model
    links = browser.execute_script(
        "return [...document.querySelectorAll('#ticklog a.node-link')].map(a => [a.textContent, a.getAttribute('href')])")
    from btm_verify.dsl import load

    nodes = {n.name: n for n in load(bt).nodes()}
    assert [name for name, _ in links] == [n["name"] for n in trace["ticks"][0]["nodes"]]  # back at tick 0
    for name, href in links:
        url, line = href.rsplit("#L", 1)
        assert url == bt.as_uri() and int(line) == nodes[name].loc.line
    # the spec links to where it is written: the shared spec file the model imports
    safety = load(bt).specs["safety"].loc
    assert safety.file.endswith("specs/drone.spec")
    assert browser.execute_script("return [...document.querySelectorAll('#specs a.spec-name')]"
                                  ".find(a => a.textContent.trim() == 'safety').getAttribute('href')") == \
        f"{Path(safety.file).resolve().as_uri()}#L{safety.line}"  # (the lemma drone_free comes first)


def test_lasso_loop_is_marked_wraps_and_plays(browser, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait

    # G F p (not a safety spec: a safe one such as memory.bt's no_memory is a finite path)
    html, report = check_report(tmp_path, ONE_SHOT, "--spec", "work_forever")
    trace = report["results"][0]["trace"]
    loop, n = trace["loop_start"], len(trace["ticks"])
    assert loop is not None
    open_page(browser, html)
    all_nodes = {n["id"] for n in browser.execute_script("return window.btmReport.data.tree.nodes")}
    steps = expected_steps(trace)
    assert len(steps) == n  # a lasso has no end state of its own
    marked = browser.execute_script("return [...document.querySelectorAll('#strip .cell')].map(c => c.classList.contains('loop'))")
    assert marked == [i >= loop for i in range(n)]
    for exp in steps:
        assert_step_matches(browser, exp, all_nodes, None)
        press(browser, Keys.ARROW_RIGHT)
    assert page_state(browser)["step"] == loop  # after the last tick the run goes back to the loop start
    press(browser, Keys.END)
    browser.find_element(By.ID, "play-loop").click()
    seen = set()
    WebDriverWait(browser, 5, poll_frequency=0.05).until(
        lambda d: seen.add(page_state(d)["step"]) or len(seen) >= min(2, n - loop))
    assert seen <= set(range(loop, n))  # playing the loop stays in the loop
    screenshot(browser, "one_shot_work_forever_lasso")


def test_replay_html_without_the_model_rebuilds_the_tree(browser, tmp_path):
    html, report = check_report(tmp_path, MEMORY, "--spec", "no_memory")
    report["file"] = str(tmp_path / "gone.bt")
    for r in report["results"]:
        if r["trace"]:
            r["trace"]["file"] = report["file"]
    saved = tmp_path / "moved.json"
    saved.write_text(json.dumps(report))
    page = tmp_path / "replayed.html"
    assert main(["replay", str(saved), "--html", str(page)]) == 0
    open_page(browser, page)
    trace = report["results"][0]["trace"]
    ran = {n["id"] for t in trace["ticks"] for n in t["nodes"]}
    data = browser.execute_script("return window.btmReport.data")
    assert data["tree"]["partial"] is True and {n["id"] for n in data["tree"]["nodes"]} == ran
    assert_step_matches(browser, expected_steps(trace)[0], ran, None)


HOSTILE = "</script><script>window.__pwned = 1</script><!-- <img src=x onerror=\"window.__pwned=2\"> ' \" &amp; \u2028 \u2029 end"


def hostile_model(tmp_path) -> Path:
    folder = tmp_path / "a\"'<b>&"
    folder.mkdir()
    model = folder / "m<img src=x onerror=window.__pwned=3>.bt"
    model.write_text(f"""# {HOSTILE}
model hostile
blackboard {{ n: 0..3 = 0 }}
# {HOSTILE}
action bump {{ n := clamp(n + 1, 0, 3); return success }}  # {HOSTILE}
tree sequence {{ bump }}
spec small = invariant n < 2  # {HOSTILE}
""", encoding="utf-8")
    return model


def test_hostile_strings_in_the_model_are_shown_not_run(browser, tmp_path):
    from selenium.webdriver.common.by import By

    model = hostile_model(tmp_path)
    html, report = check_report(tmp_path, model)
    text = html.read_text(encoding="utf-8")
    assert "<script>window.__pwned" not in text and "\u2028" not in text
    assert len(re.findall(r"<script\b", text)) == 2  # the data element and our script, nothing else
    no_csp = tmp_path / "no_csp.html"  # the escaping must hold on its own, without the CSP's help
    no_csp.write_text(re.sub(r'<meta http-equiv="Content-Security-Policy"[^>]*>', "", text), encoding="utf-8")
    for page in (html, no_csp):
        open_page(browser, page)
        browser.find_element(By.CSS_SELECTOR, "#tree g.node[data-id=bump]").click()
        assert browser.execute_script("return window.__pwned") is None
        assert browser.execute_script("return document.querySelectorAll('img, script:not([id=report-data])').length") == 1
        source = browser.execute_script("return document.querySelector('#node-info pre.source').textContent")
        assert HOSTILE in source  # shown verbatim, as text
        facts = browser.execute_script("return document.querySelector('header dl').textContent")
        assert str(model) in facts
    screenshot(browser, "hostile_model")


def test_a_run_where_every_spec_holds_has_no_viewer(browser, tmp_path):
    page, js = tmp_path / "ok.html", tmp_path / "ok.json"
    assert main(["check", str(MEMORY), "-q", "--spec", "first_tick_runs", "--spec", "memory_resumes",
                 "--html", str(page), "--json", str(js)]) == 0
    report = json.loads(js.read_text())
    open_page(browser, page)
    rows = browser.execute_script(
        "return [...document.querySelectorAll('#specs tbody tr')].map(r => [...r.cells].map(c => c.textContent))")
    engine = f"{report['engine']['name']} {report['engine']['version']}"
    assert rows == [[r["spec"], r["kind"], r["verdict"], engine, r["method"], f"{r['seconds']:.2f}", "\u2014", r["message"]]
                    for r in report["results"]]
    assert browser.execute_script("return document.querySelector('#viewer .empty').textContent") == "none: no spec is violated"
