"""Shared helpers for the lowering/SMV tests: tiny Model builders and a NuSMV runner.

Models are built directly from dsl/model.py dataclasses (no parser needed).
The NuSMV runner uses the engine layer when it is importable, otherwise
runs the binary in batch mode with a -source script.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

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

def nusmv_path() -> str | None:
    try:
        from btm_verify.engines.discovery import find_engine  # written by the engine helper

        eng = find_engine()
        return str(eng.path)
    except Exception:
        pass
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    for cand in (cache / "btm-verify/nusmv-2.5.4/bin/NuSMV", Path("/tmp/nusmv_build/inst/bin/NuSMV")):
        if cand.exists():
            return str(cand)
    return shutil.which("NuSMV")


_VERDICT = re.compile(r"^-- (?:specification|invariant) (.*?)\s+is (true|false)\s*$")


def run_nusmv(smv_text: str, timeout=60) -> dict:
    """Check every property of the text; returns {property name: True/False}
    (names are recovered from `NAME n :=` declarations in order)."""
    path = nusmv_path()
    if path is None:
        pytest.skip("NuSMV not available (btm-verify engine install)")
    names = re.findall(r"^(INVARSPEC|LTLSPEC|SPEC) NAME (\w+) :=", smv_text, re.M)
    with tempfile.TemporaryDirectory() as d:
        smv = Path(d) / "m.smv"
        smv.write_text(smv_text)
        cmds = ["set on_failure_script_quits 1", "go"]
        for kw, n in names:
            cmd = {"INVARSPEC": "check_invar", "LTLSPEC": "check_ltlspec", "SPEC": "check_ctlspec"}[kw]
            cmds.append(f"{cmd} -P {n}")
        cmds.append("quit")
        script = Path(d) / "s.cmd"
        script.write_text("\n".join(cmds) + "\n")
        p = subprocess.run([path, "-source", str(script), str(smv)], stdin=subprocess.DEVNULL,
                           capture_output=True, text=True, timeout=timeout)
    out = p.stdout + p.stderr
    verdicts = [m.group(2) == "true" for line in out.splitlines() if (m := _VERDICT.match(line))]
    if p.returncode != 0 or len(verdicts) != len(names):
        raise AssertionError(f"NuSMV failed (rc {p.returncode}):\n{out[-3000:]}\n--- model ---\n{smv_text}")
    return {n: v for (_, n), v in zip(names, verdicts)}


def test_support_runner_sees_false_and_true():
    text = "MODULE main\nVAR x : 0..3;\nASSIGN init(x) := 0; next(x) := (x + 1) mod 4;\n" \
           "INVARSPEC NAME a := x < 4;\nINVARSPEC NAME b := x < 3;\n"
    assert run_nusmv(text) == {"a": True, "b": False}
