"""Shared helpers for the lowering/SMV tests: tiny Model builders and a NuSMV runner.

Models are built directly from dsl/model.py dataclasses (no parser needed).
Engine checks go through the engine layer (fixture `nusmv`).
"""
from __future__ import annotations

import tempfile
from pathlib import Path

from btm_verify.dsl import model as M
from btm_verify.ltl import formula as L

STATUS, VERDICT, BOOL = M.STATUS, M.VERDICT, M.BOOL


def I(lo, hi):
    return M.IntType(lo, hi)


def lit(v, t=None):
    if t is None:
        t = BOOL if isinstance(v, bool) else (I(v, v) if isinstance(v, int) else STATUS)
    return M.Lit(v, t)


def var(name, t):
    return M.Var(name, t)


def b(op, l, r, t=BOOL):
    return M.Binary(op, l, r, t)


def ret(sid, status):
    return M.Return(sid, lit(status, STATUS))


def variable(name, t, init, env=False, choices=()):
    return M.Variable(name, t, env, init, tuple(choices))


def make_model(root, variables, specs=(), environment=(), prerequisite=None, tables=None, monitors=None,
               enums=None, name="t"):
    return M.Model(
        name=name, file="<test>", enums=enums or {}, variables={v.name: v for v in variables},
        tables=tables or {}, monitors=monitors or {}, root=root, environment=tuple(environment),
        prerequisite=prerequisite, specs={s.name: s for s in specs},
    )


def inv(name, expr):
    return M.Spec(name, "invariant", expr=expr)


def ltl(name, f):
    return M.Spec(name, "ltl", formula=f)


def ctl(name, f):
    return M.Spec(name, "ctl", formula=f)


def atom(e):
    return L.Atom(e)


def G(f):
    return L.UnOp("G", f)


def F(f):
    return L.UnOp("F", f)


def Xf(f):
    return L.UnOp("X", f)


def status(s, node):
    return M.NodeStatus(s, node)


# ------------------------------------------------------------------ engine

def lower_render(model, monitors=None, **opts):
    from btm_verify.ir.lower import LowerOptions, lower
    from btm_verify.smv.emit import render

    ts = lower(model, monitors or {}, LowerOptions(**opts))
    return ts, render(ts)


def check_all(engine, smv_text: str, properties, timeout=60) -> dict:
    """Check `properties` [(name, kind)] of the text with the real engine: {name: True/False}."""
    from btm_verify.engines import Property

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "m.smv"
        path.write_text(smv_text)
        results = engine.check(path, [Property(n, k) for n, k in properties], method="bdd", timeout=timeout)
    out = {}
    for r in results:
        assert r.verdict in ("holds", "violated"), (r, smv_text)
        out[r.name] = r.verdict == "holds"
    return out


def verdicts(engine, model, monitors=None, **opts) -> dict:
    ts, text = lower_render(model, monitors, **opts)
    return check_all(engine, text, ts.properties)


def test_support_engine_sees_false_and_true(nusmv):
    text = "MODULE main\nVAR x : 0..3;\nASSIGN init(x) := 0; next(x) := (x + 1) mod 4;\n" \
           "INVARSPEC NAME a := x < 4;\nINVARSPEC NAME b := x < 3;\n"
    assert check_all(nusmv, text, [("a", "invariant"), ("b", "invariant")]) == {"a": True, "b": False}
