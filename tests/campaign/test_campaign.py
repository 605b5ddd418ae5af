"""Campaigns (`btm-verify matrix`): plans, the LocalCluster against serial `check`,
the result cache, timeouts. Real NuSMV throughout (the `nusmv` fixture).
The Dask cluster of separate processes, a killed worker and Ctrl-C are in
tests/campaign/test_campaign_distributed.py."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from btm_verify.campaign import expand, load_plan
from btm_verify.campaign.jobs import ModelFiles
from btm_verify.cli import main
from btm_verify.errors import BtmError

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
EXAMPLES = MODELS / "examples"
# slow_mult: NuSMV needs minutes for its BDD (a drone liveness spec is answered in 0.25 s on an idle machine)
SLOW = ROOT / "tests" / "fixtures" / "timeouts" / "slow_spec.bt"


def write_plan(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def jobs_of(report: Path) -> dict:
    """{(model stem, spec, removed monitors): job} from a `matrix --json` file."""
    data = json.loads(report.read_text())
    assert data["generator"] == "btm-verify"
    return {(Path(j["dimensions"]["model"]).stem, j["dimensions"]["spec"], tuple(j["dimensions"]["without"])): j
            for j in data["jobs"]}


# --- plans -----------------------------------------------------------------------------------

def test_plan_expands_globs_monitor_settings_and_spec_overrides(tmp_path):
    plan = write_plan(tmp_path / "p.toml", f"""
name = "demo"
models = ["{MODELS}/drone_1?x1?_sparse.bt", "{EXAMPLES}/monitors.bt"]
specs = ["safety"]
without_monitor = ["none", "each", ["collision", "loop"]]
methods = ["auto"]
timeout = 30
[spec.safety]
methods = ["bdd", "bmc"]
bound = 5
""")
    p = load_plan(plan)
    assert p.name == "demo"
    drones = [m.name for m in p.parts[0].models[:2]]
    assert drones == ["drone_10x10_sparse.bt", "drone_15x15_sparse.bt"]  # natural order
    p.parts[0].models = p.parts[0].models[:1]
    jobs = expand(p)
    # all monitors, -collision, -loop, -collision -loop; safety with bdd and bmc
    assert [(j.without, j.method) for j in jobs] == [
        ((), "bdd"), ((), "bmc"), (("collision",), "bdd"), (("collision",), "bmc"),
        (("loop",), "bdd"), (("loop",), "bmc"), (("collision", "loop"), "bdd"),
        (("collision", "loop"), "bmc")]
    assert {(j.bound, j.timeout, j.spec) for j in jobs} == {(5, 30, "safety")}
    # the drone's specs come from the spec file it imports: it travels with the job
    assert [ref for ref, _ in jobs[0].files.includes] == ["../specs/drone.spec"]


def test_plan_parts_and_all_specs_from_the_models(tmp_path):
    plan = write_plan(tmp_path / "p.toml", f"""
without_monitor = "none"
[[matrix]]
models = ["{EXAMPLES}/counter.bt"]
[[matrix]]
models = ["{EXAMPLES}/never_claim.bt"]
without_monitor = ["each"]
""")
    jobs = expand(load_plan(plan))
    assert [(j.model_name, j.spec, j.without) for j in jobs] == [
        ("counter", "bounded", ()), ("counter", "reaches_max", ()), ("counter", "never_max", ()),
        ("never_claim", "bounded", ("no_reversal",))]



def test_top_level_spec_tables_are_defaults_of_every_part(tmp_path):
    plan = write_plan(tmp_path / "p.toml", f"""
models = ["{MODELS}/drone_10x10_sparse.bt"]
specs = ["safety", "liveness"]
[spec.safety]
engines = ["abc"]
[spec.liveness]
engines = ["portfolio"]
[[matrix]]
without_monitor = ["none"]
[matrix.spec.liveness]
engines = ["nusmv"]
methods = ["bdd"]
[[matrix]]
without_monitor = ["each"]
""")
    got = [(j.without, j.spec, j.engine, j.method) for j in expand(load_plan(plan))]
    assert got == [((), "safety", "abc", "auto"), ((), "liveness", "nusmv", "bdd"),
                   (("collision",), "safety", "abc", "auto"), (("collision",), "liveness", "portfolio", "auto"),
                   (("loop",), "safety", "abc", "auto"), (("loop",), "liveness", "portfolio", "auto")]

@pytest.mark.parametrize("text, where, words", [
    ('models = ["nothing/*.bt"]\n', ":1:1:", "matches no file"),
    ('models = ["x.bt"]\nspecz = 1\n', ":2:1:", "unknown key 'specz'"),
    ('models = [\n', ":", "not valid TOML"),
    ('models = ["{m}"]\nmethods = ["magic"]\n', ":2:1:", "'magic' is not one of"),
    ('models = ["{m}"]\ntimeout = -1\n', ":2:1:", "timeout must be a positive number"),
    ('models = ["{m}"]\nwithout_monitor = [3]\n', ":2:1:", "without_monitor"),
])
def test_bad_plans_are_one_line_errors_exit_2(tmp_path, capsys, text, where, words):
    plan = write_plan(tmp_path / "bad.toml", text.format(m=EXAMPLES / "counter.bt"))
    assert main(["matrix", str(plan)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith(f"{plan}{where}") and words in err


def test_model_files_carry_includes_above_the_model_folder(tmp_path):
    files = ModelFiles.read(MODELS / "drone_10x10_sparse.bt")
    model = files.write(tmp_path)
    assert model.read_bytes() == (MODELS / "drone_10x10_sparse.bt").read_bytes()
    assert (model.parent / "../specs/drone.spec").resolve().read_bytes() == (ROOT / "specs/drone.spec").read_bytes()
    assert tmp_path in (model.parent / "../specs/drone.spec").resolve().parents


# --- LocalCluster against serial check --------------------------------------------------------

def test_matrix_on_a_local_cluster_gives_the_verdicts_of_serial_check_runs(nusmv, tmp_path, capsys, monkeypatch):
    examples = ["counter", "monitors", "never_claim", "table_csv"]
    plan = write_plan(tmp_path / "plan.toml", f"""
name = "equal"
[[matrix]]
models = ["{MODELS}/drone_10x10_dense.bt", "{MODELS}/drone_10x10_sparse.bt"]
specs = ["safety"]
without_monitor = ["none", "each"]
[[matrix]]
models = ["{MODELS}/drone_10x10_sparse.bt"]
specs = ["liveness"]
[[matrix]]
models = [{", ".join(f'"{EXAMPLES}/{e}.bt"' for e in examples)}]
without_monitor = ["none", "each"]
""")
    report, junit = tmp_path / "m.json", tmp_path / "m.xml"
    cache = tmp_path / "cache"
    code = main(["matrix", str(plan), "--workers", "2", "--cache-dir", str(cache),
                 "--json", str(report), "--junit", str(junit)])
    out = capsys.readouterr()
    got = jobs_of(report)
    assert len(got) == len(json.loads(report.read_text())["jobs"]) > 30
    assert len({j["worker"] for j in got.values()}) == 2  # both workers did some
    assert code == 1 and "violated" in out.out

    # the same checks, one `btm-verify check --json` per model and monitor setting
    expected, runs = {}, {}
    for model, spec, without in got:
        runs.setdefault((model, without), []).append(spec)
    for n, ((model, without), specs) in enumerate(runs.items()):
        path = next(p for p in [MODELS / f"{model}.bt", EXAMPLES / f"{model}.bt"] if p.exists())
        one = tmp_path / f"check{n}.json"
        argv = ["check", str(path), "-q", "--json", str(one)]
        argv += [a for m in without for a in ("--without-monitor", m)]
        argv += [a for s in specs for a in ("--spec", s)]
        main(argv)
        for r in json.loads(one.read_text())["results"]:
            if r["spec"] in specs:  # not the lemmas `check` reports first
                expected[(model, r["spec"], without)] = r["verdict"]
    capsys.readouterr()
    assert {k: j["verdict"] for k, j in got.items()} == expected
    assert {"holds", "violated"} <= set(expected.values())
    xml = junit.read_text()
    assert xml.count("<testcase") == len(got)
    assert xml.count("<failure") == list(expected.values()).count("violated")

    # rerun: everything comes from the cache, no cluster is even started
    from btm_verify.campaign import execute

    def no_cluster(*a, **k):
        raise AssertionError("a cached campaign started a cluster")

    monkeypatch.setattr(execute, "_connect", no_cluster)
    assert main(["matrix", str(plan), "--cache-dir", str(cache), "--json", str(report)]) == code
    again = jobs_of(report)
    assert all(j["cached"] for j in again.values())
    assert {k: j["verdict"] for k, j in again.items()} == expected


def test_plan_engines_are_chosen_as_check_chooses_them(nusmv, tmp_path, capsys):
    """engines = ["abc"] / ["portfolio"] in a plan are `check --engine abc/portfolio`:
    the same verdicts, the engine named in the method, and the spec's own result
    although the drone's lemma is checked before it."""
    plan = write_plan(tmp_path / "plan.toml", f"""
models = ["{MODELS}/drone_10x10_sparse.bt"]
specs = ["safety", "liveness"]
without_monitor = ["none", "each"]
[spec.safety]
engines = ["abc"]
[spec.liveness]
engines = ["portfolio"]
""")
    main(["matrix", str(plan), "--serial", "--no-cache", "--json", str(tmp_path / "r.json")])
    got = jobs_of(tmp_path / "r.json")
    assert len(got) == 6 and all(j["cpu"] > 0 for j in got.values())
    for (model, spec, without), job in got.items():
        argv = ["check", str(MODELS / f"{model}.bt"), "--spec", spec, "-q", "--json", str(tmp_path / "c.json"),
                "--engine", "abc" if spec == "safety" else "portfolio"]
        main(argv + [a for m in without for a in ("--without-monitor", m)])
        want = next(r for r in json.loads((tmp_path / "c.json").read_text())["results"] if r["spec"] == spec)
        assert job["verdict"] == want["verdict"], (spec, without)
        assert job["kind"] != "lemma" and job["engine"].startswith("abc" if spec == "safety" else "portfolio")
    assert got[("drone_10x10_sparse", "liveness", ("loop",))]["verdict"] == "violated"
    assert got[("drone_10x10_sparse", "safety", ())]["verdict"] == "holds"
    capsys.readouterr()


def test_local_cluster_workers_get_their_share_of_the_cores(monkeypatch):
    """Two workers on this machine: each job may use cores // 2, so a portfolio job runs
    its engines in turn instead of racing on a core another job uses."""
    import os

    from btm_verify.campaign.execute import _connect
    from btm_verify.engines import portfolio

    monkeypatch.setenv(portfolio.JOB_CORES_ENV, "")  # what the workers get comes from the cluster
    with _connect(None, 2) as client:
        shares = client.run(portfolio.cores)
    assert sorted(shares.values()) == [max(1, len(os.sched_getaffinity(0)) // 2)] * 2


@pytest.mark.parametrize("share, want", [("1", 1), ("0", 1), ("64", None), ("", None), ("x", None)])
def test_job_cores_caps_the_affinity(monkeypatch, share, want):
    import os

    from btm_verify.engines import portfolio

    monkeypatch.setenv(portfolio.JOB_CORES_ENV, share)
    assert portfolio.cores() == (want or len(os.sched_getaffinity(0)))

# --- cache and timeouts (serial: the cache logic is the same for every executor) -----------------

@pytest.fixture
def small_models(tmp_path):
    """counter.bt, table_csv.bt (+ its CSV) and never_claim.bt (+ its claim) in a temp folder."""
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ["counter.bt", "table_csv.bt", "table_csv.csv", "never_claim.bt", "no_reversal.never"]:
        shutil.copy(EXAMPLES / name, folder / name)
    plan = write_plan(tmp_path / "plan.toml", 'models = ["models/*.bt"]\n')
    return folder, plan


def run_counting(monkeypatch, argv) -> tuple[int, list]:
    """main(argv) in serial mode, recording every engine check a job makes."""
    from btm_verify.campaign import verify

    calls, real = [], verify.check_spec

    def counting(path, spec, *args, **kwargs):
        calls.append((Path(path).stem, spec))
        return real(path, spec, *args, **kwargs)

    monkeypatch.setattr(verify, "check_spec", counting)
    return main(argv), calls


def test_cache_reruns_only_what_changed(nusmv, small_models, tmp_path, capsys, monkeypatch):
    folder, plan = small_models
    argv = ["matrix", str(plan), "--serial", "--cache-dir", str(tmp_path / "cache"),
            "--json", str(tmp_path / "r.json")]
    code, calls = run_counting(monkeypatch, argv)
    assert code == 1 and len(calls) == 6  # counter 3 specs, table_csv 2, never_claim 1
    first = jobs_of(tmp_path / "r.json")

    code, calls = run_counting(monkeypatch, argv)
    assert code == 1 and calls == []  # a second run does no engine work
    assert all(j["cached"] for j in jobs_of(tmp_path / "r.json").values())

    (folder / "counter.bt").touch()  # a new time, the same content: still cached
    assert run_counting(monkeypatch, argv)[1] == []

    with (folder / "counter.bt").open("a") as fh:
        fh.write("\n# edited\n")
    code, calls = run_counting(monkeypatch, argv)
    assert sorted(calls) == [("counter", "bounded"), ("counter", "never_max"), ("counter", "reaches_max")]

    csv = folder / "table_csv.csv"  # an included file is part of the key too
    csv.write_text(csv.read_text() + "\n")
    code, calls = run_counting(monkeypatch, argv)
    assert sorted(calls) == [("table_csv", "below_3"), ("table_csv", "wraps")]
    last = jobs_of(tmp_path / "r.json")
    assert {k: j["verdict"] for k, j in last.items()} == {k: j["verdict"] for k, j in first.items()}

    code, calls = run_counting(monkeypatch, argv + ["--no-cache"])
    assert len(calls) == 6
    capsys.readouterr()


def test_cache_keeps_verdicts_and_bounded_unknowns_only(tmp_path):
    from btm_verify.campaign.cache import Cache
    from btm_verify.campaign.results import JobResult

    cache = Cache(tmp_path)
    cases = [("holds", None), ("violated", None), ("unknown", 20), ("unknown", None), ("timeout", None), ("error", None)]
    for i, (verdict, bound) in enumerate(cases):
        cache.put(JobResult(index=i, key=f"k{i}", verdict=verdict, bound=bound))
    # an unknown without a bound is a time budget running out (the portfolio's ABC side): rerun it
    assert [cache.get(f"k{i}") is not None for i in range(len(cases))] == [True, True, True, False, False, False]

def test_a_job_over_its_timeout_is_reported_as_timeout_exit_2(nusmv, tmp_path, capsys):
    plan = write_plan(tmp_path / "plan.toml", f"""
models = ["{SLOW}"]
specs = ["fast_first", "slow_mult"]
[spec.slow_mult]
timeout = 0.3
""")
    code = main(["matrix", str(plan), "--serial", "--no-cache", "--json", str(tmp_path / "r.json")])
    out = capsys.readouterr()
    got = jobs_of(tmp_path / "r.json")
    assert got[("slow_spec", "slow_mult", ())]["verdict"] == "timeout"
    # the check's step, or on a loaded machine already the model build, hit the 0.3 s
    message = got[("slow_spec", "slow_mult", ())]["message"]
    assert "no verdict within 0.3 s" in message or "took longer than 0.3 s building the model" in message
    assert got[("slow_spec", "fast_first", ())]["verdict"] == "holds"
    assert code == 2 and "1 timeout" in out.out


def test_matrix_timeout_option_overrides_the_plans_timeouts(nusmv, tmp_path, capsys):
    plan = write_plan(tmp_path / "plan.toml", f"""
models = ["{SLOW}"]
specs = ["slow_mult"]
timeout = 3600
""")
    code = main(["matrix", str(plan), "--serial", "--no-cache", "--timeout", "0.3", "--json", str(tmp_path / "r.json")])
    job = jobs_of(tmp_path / "r.json")[("slow_spec", "slow_mult", ())]
    assert code == 2 and job["verdict"] == "timeout" and "0.3 s" in job["message"]
    capsys.readouterr()

def test_check_short_form_runs_each_monitor_removed(nusmv, tmp_path, capsys):
    report = tmp_path / "c.json"
    code = main(["check", str(EXAMPLES / "never_claim.bt"), str(EXAMPLES / "counter.bt"),
                 "--without-monitor", "none", "--without-monitor", "each", "--serial", "--no-cache",
                 "--json", str(report)])
    got = jobs_of(report)
    assert set(got) == {("never_claim", "bounded", ()), ("never_claim", "bounded", ("no_reversal",)),
                        ("counter", "bounded", ()), ("counter", "reaches_max", ()), ("counter", "never_max", ())}
    assert code == 1 and got[("counter", "never_max", ())]["verdict"] == "violated"
    trace = got[("counter", "never_max", ())]["trace"]
    assert trace["confirmed"] is True and trace["file"] == str(EXAMPLES / "counter.bt")
    capsys.readouterr()


def test_check_short_form_refuses_single_model_options_in_one_line(tmp_path, capsys):
    code = main(["check", str(EXAMPLES / "counter.bt"), str(EXAMPLES / "ctl.bt"), "--html", str(tmp_path / "r.html")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and err.startswith("error: --html takes a single model") and len(err.splitlines()) == 1
    assert not (tmp_path / "r.html").exists()
