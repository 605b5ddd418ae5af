"""Files a model reads (issue 11 item 7): byte order marks, folders given as
files, paths that leave the model's folder (allowed, docs/language.md)."""
from __future__ import annotations

import pytest

from btm_verify.dsl import load, loads
from btm_verify.errors import BtmError

BOM = "\ufeff"
TABLE_MODEL = 'blackboard {{ x: 0..3 = 0 }}\ntable step(x) -> 0..3 from "{path}"\n' \
              "action move {{ x := step(x); return success }}\ntree move\n"
CSV = "x,next\n0,1\n1,2\n2,3\n3,0\n"
NEVER_MODEL = ('enum Dir {{ left, right }}\nblackboard {{ dir: Dir = left; v: Verdict = unknown }}\n'
               'monitor m = never "{path}" where p0 = dir == left, p1 = dir == right\n'
               'action a {{ dir := any; v := test m; return success }}\ntree a\n')
NEVER = "never {\nT0_init:\n  if\n  :: (1) -> goto T0_init\n  :: (p0) -> goto accept_S2\n  fi;\n" \
        "accept_S2:\n  if\n  :: (!p1) -> goto accept_S2\n  fi;\n}\n"


def test_bom_in_model_file_and_text(tmp_path):
    p = tmp_path / "m.bt"
    p.write_text(BOM + "blackboard { x: 0..1 = 0 }\naction a { return success }\ntree a\n", encoding="utf-8")
    assert load(p).variables["x"].init == 0
    assert loads(BOM + "blackboard { x: 0..1 = 1 }\naction a { return success }\ntree a\n").variables["x"].init == 1


def test_bom_in_csv_table_and_never_claim(tmp_path):
    (tmp_path / "t.csv").write_text(BOM + CSV, encoding="utf-8")
    (tmp_path / "m.bt").write_text(TABLE_MODEL.format(path="t.csv"))
    assert load(tmp_path / "m.bt").tables["step"].rows[(3,)] == 0
    (tmp_path / "m.never").write_text(BOM + NEVER, encoding="utf-8")
    (tmp_path / "n.bt").write_text(NEVER_MODEL.format(path="m.never"))
    assert load(tmp_path / "n.bt").monitors["m"].never_file.endswith("m.never")


@pytest.mark.parametrize("model", [TABLE_MODEL, NEVER_MODEL])
def test_a_folder_given_as_a_file_says_so(tmp_path, model):
    (tmp_path / "data").mkdir()
    (tmp_path / "m.bt").write_text(model.format(path="data"))
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    line = exc.value.one_line()
    assert "is a folder, not a file" in line and "not found" not in line
    assert exc.value.loc.line == 2 if model is TABLE_MODEL else exc.value.loc.line == 3


def test_paths_may_leave_the_models_folder(tmp_path):
    (tmp_path / "shared").mkdir()
    (tmp_path / "models").mkdir()
    (tmp_path / "shared" / "step.csv").write_text(CSV)
    (tmp_path / "models" / "m.bt").write_text(TABLE_MODEL.format(path="../shared/step.csv"))
    assert load(tmp_path / "models" / "m.bt").tables["step"].rows[(0,)] == 1
    (tmp_path / "models" / "abs.bt").write_text(TABLE_MODEL.format(path=tmp_path / "shared" / "step.csv"))
    assert load(tmp_path / "models" / "abs.bt").tables["step"].rows[(2,)] == 3


def test_a_file_outside_that_is_not_a_table_is_a_located_error(tmp_path):
    (tmp_path / "m.bt").write_text(TABLE_MODEL.format(path="../../../../../../../../etc/passwd"))
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    assert exc.value.loc is not None and "\n" not in exc.value.one_line()
