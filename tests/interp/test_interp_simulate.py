"""The simulate command and the interpreter's tick rendering."""
from __future__ import annotations

import json

import pytest
from randmodels import (BOOL, T, action, assign, binop, catalogue_monitor, clamp, lit, make_model,
                        random_case, ret, seq, var, check)
from rich.console import Console

from btm_verify import cli
from btm_verify.commands.simulate import simulate
from btm_verify.dsl import model as m
from btm_verify.interp import Interpreter
from btm_verify.interp.render import print_tick, tick_json, tick_lines

X = T(0, 3)
x = var("x", X)
V = m.VERDICT


def counting_model():
    """x counts up to 3; the monitor G (x < 2) says unsafe from x = 2 on; the spec x <= 2 fails at x = 3."""
    decl = m.MonitorDecl("low", None, {"p0": binop("<", x, lit(2))})
    tree = seq("root",
               check("ok", binop("<=", x, lit(3))),
               action("inc", assign("inc#0", "x", clamp(binop("+", x, lit(1)), 0, 3)),
                      m.MonitorStmt("inc#1", "verdict", "low", "commit", "no_reset"),
                      ret("inc#2", "success")))
    model = make_model(tree, [("x", X, 0), ("verdict", V, "unknown")], monitors=[decl],
                       specs=[m.Spec("small", "invariant", binop("<=", x, lit(2)))])
    return model, {"low": catalogue_monitor("always", "low", "dfa")}


def test_simulate_counts_interventions_and_violations():
    model, mons = counting_model()
    res = simulate(model, mons, ticks=5, seed=0)
    assert [s["x"] for s in res.states] == [0, 1, 2, 3, 3, 3]
    # monitor steps on the new x: 1 (ok), 2, 3, 3, 3 → unsafe from the second tick on
    assert res.unsafe == {"low": 4} and res.monitor_steps == {"low": 5}
    # spec judged on the pre-tick state: x = 3 before ticks 3 and 4
    assert res.violations == {"small": [3, 4]}


def test_simulate_is_seeded():
    case = random_case(5)
    a = simulate(case.model, case.dfa, 15, seed=3)
    b = simulate(case.model, case.dfa, 15, seed=3)
    assert a.states == b.states and [r.events for r in a.results] == [r.events for r in b.results]


def test_tick_lines_show_tree_writes_and_monitor():
    model, mons = counting_model()
    it = Interpreter(model, mons)
    s = next(iter(it.initial_states()))
    r = it.tick(s, {})
    text = [t.plain for t in tick_lines(model, r)]
    assert text[0].startswith("  root") and "✓ success" in text[0]
    assert text[1] == "    ok check  ✓ success"
    assert text[2].startswith("    inc") and "success" in text[2]
    assert text[3] == "      x: 0 → 1"
    assert "commit low [p0=1] 0 → 0 unknown" in text[4]
    assert text[5] == "      verdict: unknown (unchanged)"
    doc = tick_json(0, s, r)
    json.dumps(doc)
    assert doc["statuses"] == {"root": "success", "ok": "success", "inc": "success"}
    assert doc["events"][0] == {"event": "NodeEnter", "node": "root", "depth": 0}


def test_render_random_models_without_error():
    console = Console(file=open("/dev/null", "w"), width=100)
    for seed in range(40):
        case = random_case(seed)
        for enc in ("dfa", "subset"):
            res = simulate(case.model, case.monitors(enc), ticks=8, seed=seed,
                           on_tick=lambda i, s, r, v, u: print_tick(console, case.model, i, r, v, u))
            assert len(res.states) == 9
            for i, r in enumerate(res.results):
                json.dumps(tick_json(i, res.states[i], r))


def test_cli_simulate(monkeypatch, tmp_path, capsys):
    """The command end to end; the model comes from randmodels instead of a .bt file (the
    parser is not what is tested here), monitors from the real monitors.build."""

    import btm_verify.dsl as dsl
    case = next(c for c in map(random_case, range(100)) if c.dfa)
    monkeypatch.setattr(dsl, "load", lambda path: case.model, raising=False)
    out = tmp_path / "trace.json"
    rc = cli.main(["simulate", "model.bt", "--ticks", "6", "--seed", "2", "--json", str(out)])
    printed = capsys.readouterr().out
    assert "tick 0" in printed and "tick 5" in printed and "interventions" in printed
    doc = json.loads(out.read_text())
    assert len(doc["trace"]) == 6 and doc["seed"] == 2
    assert rc == (1 if any(doc["summary"]["violations"].values()) else 0)
    rc = cli.main(["simulate", "model.bt", "--without-monitor", "nope"])
    assert rc == 2 and "no monitor named 'nope'" in capsys.readouterr().err
