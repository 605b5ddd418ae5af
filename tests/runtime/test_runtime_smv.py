"""The SMV monitor module (ir.lower + smv.emit, checked by real NuSMV) gives the same
verdict sequence as the generated Python and C monitors, on fixed random feeds.

A small .bt model feeds the monitor a fixed sequence of valuations through a
table indexed by a tick counter t; after tick i (t == i + 1) the verdict
variable must equal the generated monitor's verdict on the prefix. One
INVARSPEC states the whole sequence; a copy with one verdict changed must be
violated (so the check can fail)."""
from __future__ import annotations

import random

import pytest


from btm_verify.dsl import loads  # noqa: E402
from btm_verify.engines import Property  # noqa: E402
from btm_verify.ir.lower import lower  # noqa: E402
from btm_verify.monitors.build import build_monitor  # noqa: E402
from btm_verify.runtime.c_monitor import generate_c_driver, generate_c_monitor  # noqa: E402
from btm_verify.runtime.python_monitor import load_python_monitor, monitor_variables  # noqa: E402
from btm_verify.smv.emit import render  # noqa: E402

import runtime_support as rs  # noqa: E402

N = 12
FORMULAS = [
    "G (x < 3 -> X x != 0)",
    "F (x == 4 and y)",
    "(x != 2) U (x == 4 or y)",
    "G F y",
    "X X x == 1",
]


def model_text(formula: str, xs, ys, spec: str = "") -> str:
    fx = ", ".join(f"{i}: {v}" for i, v in enumerate(xs))
    fy = ", ".join(f"{i}: {'true' if v else 'false'}" for i, v in enumerate(ys))
    return f"""
model feed
blackboard {{ t: 0..{N} = 0; x: 0..5 = 0; y: bool = false; v: Verdict = unknown }}
table fx(t: 0..{N}) -> 0..5 {{ {fx}, else: 0 }}
table fy(t: 0..{N}) -> bool {{ {fy}, else: false }}
monitor mon = ltl "{formula}"
action feed {{
  x := fx(t)
  y := fy(t)
  v := commit mon no_reset
  t := min(t + 1, {N})
  return success
}}
tree feed
{spec}
"""


def spec_for(verdicts) -> str:
    parts = [f"(t == {i + 1} -> v == {v})" for i, v in enumerate(verdicts)]
    return "spec feed_ok = invariant " + " and ".join(parts)


@pytest.mark.engine
@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_smv_monitor_module_matches_generated_monitors(encoding, nusmv, tmp_path):
    r = random.Random(encoding)
    seen = set()
    for k, formula in enumerate(FORMULAS):
        xs = [r.randint(0, 5) for _ in range(N)]
        ys = [r.random() < 0.4 for _ in range(N)]
        base = loads(model_text(formula, xs, ys))
        decl = base.monitors["mon"]
        mon = build_monitor(decl, encoding=encoding)
        # the generated Python monitor
        pm = load_python_monitor(decl, mon)
        py_verdicts = [pm.step({"x": x, "y": y}) for x, y in zip(xs, ys)]
        # the generated C monitor
        d = tmp_path / f"c{k}"
        d.mkdir()
        h, c = generate_c_monitor(decl, mon)
        exe = rs.compile_c(d, {"mon_monitor.h": h, "mon_monitor.c": c, "driver.c": generate_c_driver(decl, mon)})
        order = monitor_variables(decl, mon)
        lines = "".join("s " + " ".join(str(int({"x": x, "y": y}[n])) for n in order) + "\n" for x, y in zip(xs, ys))
        import subprocess

        out = subprocess.run([str(exe)], input=lines, capture_output=True, text=True, check=True).stdout
        c_verdicts = [{"S": "safe", "U": "unsafe", "?": "unknown"}[ln.split()[0]] for ln in out.splitlines()]
        assert c_verdicts == py_verdicts, formula
        seen |= set(py_verdicts)
        # NuSMV on the lowered model: the right sequence holds, a wrong one is violated
        for name, verdicts, expect in (("ok", py_verdicts, "holds"),
                                       ("bad", _flip(py_verdicts, r), "violated")):
            model = loads(model_text(formula, xs, ys, spec_for(verdicts)))
            ts = lower(model, {"mon": build_monitor(model.monitors["mon"], encoding=encoding)})
            path = tmp_path / f"m{k}_{name}.smv"
            path.write_text(render(ts))
            (res,) = nusmv.check(path, [Property("feed_ok", "invariant")])
            assert res.verdict == expect, (formula, encoding, name, py_verdicts)
    assert seen == {"safe", "unsafe", "unknown"} or encoding == "subset" and seen >= {"unsafe", "unknown"}


def _flip(verdicts, r):
    i = r.randrange(len(verdicts))
    out = list(verdicts)
    out[i] = {"safe": "unknown", "unsafe": "safe", "unknown": "unsafe"}[out[i]]
    return out
