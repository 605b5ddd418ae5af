"""The output-path policy (outputs.py) on every output option of every model command:
never over an input of the run, never two outputs on one path, never over a file
btm-verify did not write (unless --force), every OS error one line with exit 2."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from btm_verify.cli import build_parser, main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "models" / "examples"
FIXTURES = ROOT / "tests" / "fixtures"
NAV2_NODES = ROOT / "src" / "btm_verify" / "btcpp" / "data" / "nav2_tree_nodes.xml"
MODEL_COMMANDS = ("check", "smv", "simulate", "monitor", "build")
NOT_OUTPUTS = {"translator_path", "cache_dir"}  # an input binary; the campaign's own result cache
OUTPUT_DESTS = {"output", "json", "html", "junit", "emit_smv", "provenance"}


def is_output(action) -> bool:
    """An option that names a file or folder to write: by its name, or a PATH / DIR metavar."""
    if not action.option_strings or action.nargs == 0 or action.dest in NOT_OUTPUTS:
        return False
    return action.dest in OUTPUT_DESTS or action.metavar in ("PATH", "DIR")


def _subparsers():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices


def output_options(commands=MODEL_COMMANDS) -> list[tuple[str, str, bool]]:
    """(command, option, is_directory) for every option that names a file or folder to write,
    found in the parser itself, so an option added later is walked too."""
    found = []
    for cmd in commands:
        for action in _subparsers()[cmd]._actions:
            if is_output(action):
                found.append((cmd, action.option_strings[-1], action.metavar == "DIR"))
    return found


def _required(cmd: str, model: Path, tmp: Path) -> list[str]:
    """The smallest argv of `cmd` on `model`, with its required -o aimed at a fresh folder."""
    extra = {"simulate": ["--ticks", "2", "-q"], "check": ["-q"], "smv": [],
             "monitor": ["--name", _monitor_of(model), "--lang", "python", "-o", str(tmp / "mon")],
             "build": ["-o", str(tmp / "pkg")]}[cmd]
    return [cmd, str(model), *extra]


def _monitor_of(model: Path) -> str:
    return {"design_drone.bt": "collision", "never_claim.bt": "no_reversal"}[model.name]


@pytest.fixture
def models(tmp_path):
    """Copies of two example models with every kind of input: .bt, CSV table, never claim."""
    d = tmp_path / "models"
    d.mkdir()
    for name in ("design_drone.bt", "design_drone.policy.csv", "never_claim.bt", "no_reversal.never"):
        shutil.copy(EXAMPLES / name, d / name)
    return d


def test_the_walk_finds_every_known_output_option():
    got = {(c, o) for c, o, _ in output_options()}
    for known in [("check", "--emit-smv"), ("check", "--json"), ("smv", "--output"), ("smv", "--provenance"),
                  ("simulate", "--json"), ("monitor", "--output"), ("build", "--output")]:
        assert known in got


INPUTS = [("design_drone.bt", "design_drone.bt"), ("design_drone.bt", "design_drone.policy.csv"),
          ("never_claim.bt", "never_claim.bt"), ("never_claim.bt", "no_reversal.never")]


@pytest.mark.parametrize("cmd,option,is_dir", output_options())
def test_no_output_option_writes_over_an_input(cmd, option, is_dir, models, tmp_path, capsys):
    for model_name, input_name in INPUTS:
        model, target = models / model_name, models / input_name
        before = {p.name: p.read_bytes() for p in models.iterdir()}
        argv = _required(cmd, model, tmp_path)
        if option in argv:  # the required -o: aim it at the input instead
            argv[argv.index(option) + 1] = str(target)
        else:
            argv += [option, str(target)]
        for variant in (argv, argv + ["--force"]):
            assert main(variant) == 2, (variant, capsys.readouterr())
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and "Traceback" not in err
            assert {p.name: p.read_bytes() for p in models.iterdir()} == before, variant


def test_simulate_json_over_the_model_is_refused(models, capsys):
    model = models / "never_claim.bt"
    before = model.read_text()
    assert main(["simulate", str(model), "--json", str(model)]) == 2
    assert "refusing to overwrite the input file" in capsys.readouterr().err
    # the same file by another spelling
    assert main(["simulate", str(model), "--json", str(models / "." / "never_claim.bt")]) == 2
    assert model.read_text() == before


def test_a_hard_link_to_an_input_is_an_input(models, capsys):
    link = models / "link.csv"
    link.hardlink_to(models / "design_drone.policy.csv")
    assert main(["smv", str(models / "design_drone.bt"), "-o", str(link), "--force"]) == 2
    assert "refusing" in capsys.readouterr().err


def test_two_outputs_on_one_path(models, tmp_path, capsys):
    out = tmp_path / "x.out"
    assert main(["smv", str(models / "never_claim.bt"), "-o", str(out), "--provenance", str(out)]) == 2
    assert "both write" in capsys.readouterr().err
    assert not out.exists()
    assert main(["check", str(models / "never_claim.bt"), "--emit-smv", str(out), "--json", str(out)]) == 2
    assert "both write" in capsys.readouterr().err
    assert not out.exists()


def test_a_file_we_did_not_write_needs_force(models, tmp_path, capsys):
    mine = tmp_path / "notes.smv"
    mine.write_text("my own notes\n")
    model = str(models / "never_claim.bt")
    assert main(["smv", model, "-o", str(mine)]) == 2
    assert "pass --force" in capsys.readouterr().err
    assert mine.read_text() == "my own notes\n"
    assert main(["smv", model, "-o", str(mine), "--force"]) == 0
    assert "generated by btm-verify" in mine.read_text()
    # now it is ours: replaced without --force; so is JSON we wrote
    assert main(["smv", model, "-o", str(mine)]) == 0
    js = tmp_path / "sim.json"
    assert main(["simulate", model, "--ticks", "2", "-q", "--json", str(js)]) == 0
    assert main(["simulate", model, "--ticks", "3", "-q", "--json", str(js)]) == 0
    # an empty file holds nothing to lose
    empty = tmp_path / "empty.smv"
    empty.write_text("")
    assert main(["smv", model, "-o", str(empty)]) == 0


def test_directory_outputs_keep_foreign_files(models, tmp_path, capsys):
    out = tmp_path / "mon"
    out.mkdir()
    hand = out / "no_reversal_monitor.py"
    hand.write_text("# my monitor\n")
    argv = ["monitor", str(models / "never_claim.bt"), "--name", "no_reversal", "--lang", "python", "-o", str(out)]
    assert main(argv) == 2
    assert "btm-verify did not write it" in capsys.readouterr().err and hand.read_text() == "# my monitor\n"
    assert main(argv + ["--force"]) == 0 and "generated by btm-verify" in hand.read_text()
    assert main(argv) == 0  # regenerating over our own output is fine
    pkg = tmp_path / "pkg"
    (pkg / "never_claim_demo_bt").mkdir(parents=True)
    (pkg / "never_claim_demo_bt" / "tree.py").write_text("# mine\n")
    assert main(["build", str(models / "never_claim.bt"), "-o", str(pkg)]) == 2
    assert (pkg / "never_claim_demo_bt" / "tree.py").read_text() == "# mine\n"
    capsys.readouterr()


@pytest.mark.parametrize("where", ["missing-folder", "a-directory", "/dev/full", "under-a-file"])
def test_os_errors_are_one_line(where, models, tmp_path, capsys):
    path = {"missing-folder": str(tmp_path / "no" / "such" / "x.smv"), "a-directory": str(tmp_path),
            "/dev/full": "/dev/full", "under-a-file": str(models / "never_claim.bt" / "x")}[where]
    model = str(models / "never_claim.bt")
    for argv in (["smv", model, "-o", path], ["smv", model, "--provenance", path],
                 ["simulate", model, "--ticks", "1", "-q", "--json", path]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("error: "), err
    if where == "under-a-file":  # (-o DIR creates missing folders; a directory is what it wants)
        argv = ["monitor", model, "--name", "no_reversal", "--lang", "c", "-o", path]
        assert main(argv) == 2
        assert capsys.readouterr().err.count("\n") == 1


def test_dev_null_is_written_to(models, capsys):
    assert main(["smv", str(models / "never_claim.bt"), "-o", "/dev/null"]) == 0


def test_build_into_a_fresh_folder_and_again(models, tmp_path, capsys):
    model = str(models / "never_claim.bt")
    out = tmp_path / "new" / "pkg"
    assert main(["build", model, "-o", str(out)]) == 0
    tree = out / "never_claim_demo_bt" / "tree.py"
    assert "generated by btm-verify" in tree.read_text()
    assert main(["build", model, "-o", str(out)]) == 0  # over its own files: no --force needed
    capsys.readouterr()


OTHER_COMMANDS = ("replay", "matrix", "import", "export")


def test_every_command_with_outputs_is_walked():
    """A new command with an output option must get a walk here (model commands above, these below)."""
    with_outputs = {c for c, _, _ in output_options(tuple(_subparsers()))}
    assert with_outputs <= set(MODEL_COMMANDS) | set(OTHER_COMMANDS), with_outputs


def _assert_refused(argv, files, capsys):
    before = {p: p.read_bytes() for p in files}
    for variant in (argv, argv + ["--force"]):
        assert main(variant) == 2, (variant, capsys.readouterr())
        err = capsys.readouterr().err
        assert "refusing" in err and err.count("\n") == 1, err
    assert {p: p.read_bytes() for p in files} == before


@pytest.mark.engine
@pytest.mark.parametrize("option", [o for c, o, _ in output_options(("replay",))])
def test_replay_outputs_never_write_over_the_report_or_the_model(option, models, tmp_path, capsys, nusmv):
    model = models / "design_drone.bt"
    report = tmp_path / "r.json"
    assert main(["check", str(model), "--spec", "safety", "--without-monitor", "collision",
                 "--json", str(report), "-q"]) == 1
    capsys.readouterr()
    files = [report, model, models / "design_drone.policy.csv"]
    for target in files:
        _assert_refused(["replay", str(report), option, str(target)], files, capsys)


@pytest.mark.parametrize("option", [o for c, o, _ in output_options(("matrix",))])
def test_matrix_outputs_never_write_over_the_plan_or_its_models(option, models, capsys):
    plan = models / "plan.toml"
    plan.write_text('name = "p"\nmodels = ["never_claim.bt"]\nspecs = ["bounded"]\n'
                    'without_monitor = ["none"]\nengines = ["nusmv"]\n')
    files = [plan, models / "never_claim.bt", models / "no_reversal.never"]
    for target in files:
        _assert_refused(["matrix", str(plan), "--serial", "--no-cache", option, str(target)], files, capsys)


@pytest.mark.parametrize("option", [o for c, o, _ in output_options(("import",))])
def test_import_outputs_never_write_over_the_xml_or_its_libraries(option, models, capsys):
    xml, nodes = models / "tree.xml", models / "nodes.xml"
    shutil.copy(FIXTURES / "nav2_bts" / "follow_point.xml", xml)
    shutil.copy(NAV2_NODES, nodes)
    files = [xml, nodes]
    for target in files:
        _assert_refused(["import", str(xml), "--nodes", str(nodes), option, str(target)], files, capsys)


@pytest.mark.parametrize("option", [o for c, o, _ in output_options(("export",))])
def test_export_outputs_never_write_over_the_model(option, models, capsys):
    xml, bt = models / "tree.xml", models / "tree.bt"
    shutil.copy(FIXTURES / "nav2_bts" / "follow_point.xml", xml)
    assert main(["import", str(xml), "-o", str(bt)]) == 0
    capsys.readouterr()
    for model in (bt, xml):  # a .bt model, and an XML tree imported on the fly
        _assert_refused(["export", str(model), option, str(model)], [xml, bt], capsys)


def test_check_outputs_never_write_over_its_spec_and_xml_files(models, tmp_path, capsys):
    specs = models / "extra.spec"
    specs.write_text("spec trivially = invariant true\n")
    xml, nodes = models / "tree.xml", models / "nodes.xml"
    shutil.copy(FIXTURES / "nav2_bts" / "follow_point.xml", xml)
    shutil.copy(NAV2_NODES, nodes)
    for model, extra, target in [(models / "design_drone.bt", ["--specs", str(specs)], specs),
                                 (xml, ["--nodes", str(nodes), "--specs", str(specs)], nodes),
                                 (xml, ["--nodes", str(nodes), "--specs", str(specs)], xml)]:
        _assert_refused(["check", str(model), *extra, "--emit-smv", str(target)], [specs, nodes, xml], capsys)
