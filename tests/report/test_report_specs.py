"""Spec files (specs/*.spec): `import specs "…"`, `check --specs FILE`, errors located in the spec file."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from btm_verify.cli import main
from btm_verify.dsl import load

ROOT = Path(__file__).resolve().parents[2]
DRONE_SPECS = ROOT / "specs" / "drone.spec"

MODEL = """model counter
blackboard { n: 0..3 = 0 }
action bump { n := clamp(n + 1, 0, 3); return success }
tree sequence { bump }
"""


def model_text(extra: str) -> str:
    return MODEL + extra + "\n"


def write(folder: Path, name: str, text: str) -> Path:
    p = folder / name
    p.write_text(text, encoding="utf-8")
    return p


def test_every_drone_model_imports_the_shared_specs():
    models = sorted((ROOT / "models").glob("drone_*.bt"))
    assert len(models) == 19
    for path in models:
        text = path.read_text()
        assert 'import specs "../specs/drone.spec"' in text
        assert not re.search(r"^spec ", text, re.M), f"{path.name} carries its own copy of a spec"
    model = load(ROOT / "models" / "drone_10x10.bt")
    assert list(model.specs) == ["safety", "liveness", "liveness_ctl", "drone_free"]
    lemma = model.specs["drone_free"]  # the generator's lemma is the model's own (scripts/gen_drone.py)
    assert lemma.lemma and Path(lemma.loc.file).resolve() == (ROOT / "models" / "drone_10x10.bt").resolve()
    for spec in (s for s in model.specs.values() if not s.lemma):
        assert Path(spec.loc.file).resolve() == DRONE_SPECS
        assert DRONE_SPECS.read_text().splitlines()[spec.loc.line - 1].startswith(f"spec {spec.name}")


def test_check_specs_adds_a_files_specs_checked_by_nusmv(tmp_path, capsys):
    model = write(tmp_path, "m.bt", model_text("spec own = invariant n <= 3"))
    specs = write(tmp_path, "extra.spec", "# shared\nspec small = invariant n < 2\nspec ends = ltl F G n == 3\n")
    assert main(["check", str(model), "-q"]) == 0  # only its own spec
    assert main(["check", str(model), "-q", "--specs", str(specs)]) == 1
    out = capsys.readouterr().out
    verdicts = dict(re.findall(r"^(\w+)\s+│ \w+\s+│ (\w+)", out, re.M))
    assert verdicts == {"own": "holds", "small": "violated", "ends": "holds"}
    # the same file imported by the model and given again counts once
    importing = write(tmp_path, "imp.bt", model_text('import specs "extra.spec"'))
    assert main(["check", str(importing), "-q", "--specs", str(specs), "--spec", "small"]) == 1


ERRORS = [
    # (spec file text, expected line:col in the spec file, words of the message)
    ("spec ok = invariant n < 3\nspec bad = invariant m < 2\n", "2:22", "undefined name 'm'"),
    ("spec cut = invariant n <\n", "2:1", "unexpected end"),
    ("spec own = invariant n < 2\n", "1:6", "spec 'own' is already declared at"),
    ("\nconst C = 3\n", "2:7", "a const declaration in a spec file"),
    ("model other\nspec a = invariant n < 2\n", "1:1", "no `model` header"),
    ("spec t = invariant X n < 2\n", "1:20", "invariant is a condition without temporal operators"),
]


@pytest.mark.parametrize("text,where,words", ERRORS)
def test_errors_in_a_spec_file_are_located_in_it(tmp_path, capsys, text, where, words):
    model = write(tmp_path, "m.bt", model_text("spec own = invariant n <= 3"))
    specs = write(tmp_path, "s.spec", text)
    assert main(["check", str(model), "--specs", str(specs)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    assert err.startswith(f"{specs}:{where}: error: "), err
    assert words in err


def test_a_missing_import_is_located_at_its_string_in_the_model(tmp_path, capsys):
    model = write(tmp_path, "m.bt", model_text('\nimport specs "nowhere.spec"'))
    assert main(["check", str(model)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"{model}:6:14: error: no such spec file: {tmp_path / 'nowhere.spec'}")
    write(tmp_path, "n.bt", model_text('import tables "x"'))
    assert main(["check", str(tmp_path / "n.bt")]) == 2
    assert "only spec files can be imported" in capsys.readouterr().err


def test_a_spec_file_is_an_input_never_an_output_and_part_of_the_model_hash(tmp_path, capsys):
    model = write(tmp_path, "m.bt", model_text('import specs "s.spec"'))
    specs = write(tmp_path, "s.spec", "spec small = invariant n < 2\n")
    assert main(["check", str(model), "-q", "--json", str(specs)]) == 2
    assert specs.read_text() == "spec small = invariant n < 2\n"
    report = tmp_path / "r.json"
    assert main(["check", str(model), "-q", "--json", str(report)]) == 1
    assert main(["replay", str(report)]) == 0
    specs.write_text("spec small = invariant n < 3\n")  # the model's specs changed since the report
    capsys.readouterr()
    assert main(["replay", str(report)]) == 2
    assert "changed since the report" in capsys.readouterr().err


def test_replay_loads_the_model_with_the_spec_files_check_used(tmp_path, capsys):
    import json

    model = write(tmp_path, "m.bt", model_text("spec own = invariant n <= 3"))
    specs = write(tmp_path, "extra.spec", "spec small = invariant n < 2\n")
    report, page = tmp_path / "r.json", tmp_path / "r.html"
    assert main(["check", str(model), "-q", "--specs", str(specs), "--json", str(report)]) == 1
    assert json.loads(report.read_text())["spec_files"] == [str(specs)]
    capsys.readouterr()
    assert main(["replay", str(report), "--html", str(page)]) == 0  # same model hash: the spec file is loaded too
    assert "tick 0" in capsys.readouterr().out and page.exists()
