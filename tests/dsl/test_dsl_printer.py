"""dsl.printer.expr_text: a checked condition printed and parsed back (as a spec
of the same model) is the same expression."""
from __future__ import annotations

from pathlib import Path

import pytest

from btm_verify.dsl import loads
from btm_verify.dsl import model as m
from btm_verify.dsl.printer import expr_text

EXAMPLES = Path(__file__).resolve().parents[2] / "models" / "examples"
FILES = sorted(p for p in EXAMPLES.glob("*.bt") if p.name != "design_drone.bt"
               and ("check " in p.read_text() or "invariant" in p.read_text()))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_check_conditions_print_back(path):
    text = path.read_text()
    model = loads(text, file=str(path))
    conds = [n.cond for n in model.nodes() if isinstance(n, m.Check)] + \
        [s.expr for s in model.specs.values() if s.expr is not None]
    assert conds
    extra = "".join(f"\nspec printed_{i} = invariant {expr_text(c)}" for i, c in enumerate(conds))
    again = loads(text + extra + "\n", file=str(path))
    assert [again.specs[f"printed_{i}"].expr for i in range(len(conds))] == conds


def test_big_sets_print_as_ranges():
    model = loads("blackboard { x: 0..2000 = 0  y: 0..10 = 0  b: bool = false }\n"
                  "check k = (x, y) in {(0..1000000000, 0..5000), (3, 4)} and b in {true}\ntree k\n")
    # as written, clipped to what x and y can take
    assert expr_text(model.node("k").cond) == "(((x, y) in {(0..2000, 0..10), (3, 4)}) and (b in {true}))"
