"""Generated C and Python monitors with hostile model names (issue 11 item 4).

The model below uses legal DSL names that are C keywords (`for`, `sizeof`,
`int`), reserved C identifiers (`_Bool`, `__init__`), macros of the included
headers (`INT8_MAX`, `EOF`), btm-verify's own names (`BTM_SAFE`, `bt_for`),
Python keywords and builtins (`None`, `class`, `self`, `values`) and enum
members whose C macros collide (`Up`/`UP`; `a_b.c`/`a.b_c`). Every artefact is
compiled with gcc -Wall -Wextra -Werror -pedantic (C) or imported (Python)
and run against the monitor object, as test_runtime_monitors does.
"""
from __future__ import annotations

import importlib.util
import keyword
import random
import subprocess

import pytest

from btm_verify.cli import main
from btm_verify.dsl import load
from btm_verify.dsl.model import BoolType, EnumType, IntType
from btm_verify.errors import InternalError
from btm_verify.monitors.build import build_monitor
from btm_verify.runtime import c_monitor
from btm_verify.runtime.c_names import C_KEYWORDS, c_ident, enum_macros
from btm_verify.runtime.predicates import variables_read
from btm_verify.runtime.python_monitor import check_python_monitor, class_name

import runtime_support as rs
from test_runtime_monitors import c_run, python_run, reference_run

HOSTILE = """\
model hostile
enum Dir { Up, UP, down }
enum a_b { c, d }
enum a { b_c, e }
blackboard {
  for: 0..3 = 0
  sizeof: bool = false
  int: Dir = Up
  _Bool: a_b = c
  __init__: a = b_c
  bt_for: 0..2 = 0
  x_: 0..2 = 0
  INT8_MAX: 0..1 = 0
  EOF: 0..1 = 0
  BTM_SAFE: 0..1 = 0
  unused: 0..1 = 0
  v: 0..1 = 0
  L: bool = false
  None: bool = false
  class: 0..1 = 0
  self: 0..1 = 0
  values: 0..1 = 0
  verdict: Verdict = unknown
}
monitor __for = ltl G (for != 3 or sizeof) and ((int == UP or _Bool == d) U (__init__ == e or bt_for == 2)) and G (x_ + INT8_MAX + EOF < 4 or BTM_SAFE == unused) and G F (v == 1 or L or None or class + self + values == 3 or int == Up)
monitor while = ltl G (int != UP or _Bool != c)
action step {
  for := (for + 1) mod 4
  verdict := commit __for reset
  verdict := commit while reset
  return success
}
tree step
spec ok = invariant for <= 3
"""

MONITORS = ("__for", "while")


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    path = tmp_path_factory.mktemp("hostile") / "hostile.bt"
    path.write_text(HOSTILE)
    return path, load(path)


def _random_values(decl):
    types = {v.name: v.type for v in variables_read(list(decl.atoms.values()))}

    def make(r):
        out = {}
        for name, t in types.items():
            if isinstance(t, IntType):
                out[name] = r.randint(t.lo, t.hi)
            elif isinstance(t, BoolType):
                out[name] = r.random() < 0.5
            elif isinstance(t, EnumType):
                out[name] = r.choice(t.members)
        return out
    return make


def _ops(decl, seed, n=200):
    r = random.Random(seed)
    make = _random_values(decl)
    ops = []
    for _ in range(n):
        x = r.random()
        ops.append(("r" if x < 0.05 else "t" if x < 0.3 else "s", make(r)))
    return ops


def test_c_names_are_safe_and_one_to_one():
    names = ["for", "sizeof", "int", "_Bool", "__init__", "bt_for", "bt_bt_for", "x_", "x",
             "INT8_MAX", "UINT_LEAST16_C", "EOF", "NULL", "stdin", "linux", "BTM_SAFE", "btm",
             "btm_min", "class", "bool", "true", "_", "a", "A"]
    out = [c_ident(n) for n in names]
    assert len(set(out)) == len(out)
    for n, c in zip(names, out):
        assert c.isidentifier() and c not in C_KEYWORDS and not c.startswith("_"), (n, c)
        assert not c.lower().startswith("btm"), (n, c)
    assert c_ident("x") == "x" and c_ident("no_reversal") == "no_reversal"  # plain names unchanged


def test_enum_macros_never_collide():
    enums = [EnumType("Dir", ("Up", "UP", "down")), EnumType("a_b", ("c", "d")),
             EnumType("a", ("b_c", "e")), EnumType("VERDICT", ("DEFINED",))]
    macros = enum_macros(enums)
    assert len(set(macros.values())) == len(macros) == 8
    assert macros[("Dir", "down")] == "BTM_DIR_DOWN"  # the usual spelling where it is unique
    assert "BTM_VERDICT_DEFINED" not in macros.values()  # the header's own guard macro


def test_python_class_names_one_to_one():
    names = ["a_b", "aB", "ab", "AB", "__init__", "a__b", "a_1", "a1", "None", "class", "no_reversal"]
    out = [class_name(n) for n in names]
    assert len(set(out)) == len(out)
    assert all(c.isidentifier() and not keyword.iskeyword(c) for c in out)
    assert class_name("no_reversal") == "NoReversalMonitor"


@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_hostile_monitors_python_c_object_agree(hostile, encoding, tmp_path):
    _, model = hostile
    for i, name in enumerate(MONITORS):
        decl = model.monitors[name]
        mon = build_monitor(decl, encoding)
        ops = _ops(decl, i)
        ref = reference_run(mon, decl, ops)
        assert len({v for v, _ in ref}) > 1 or name == "while"  # the trace moves the verdict
        assert python_run(mon, decl, ops) == ref
        d = tmp_path / f"{i}"
        d.mkdir()
        assert c_run(mon, decl, ops, d) == ref  # gcc -Wall -Wextra -Werror -pedantic


def test_monitor_command_artefacts_compile_import_and_agree(hostile, tmp_path):
    path, model = hostile
    decl = model.monitors["__for"]
    mon = build_monitor(decl, "dfa")
    ops = _ops(decl, 7)
    ref = reference_run(mon, decl, ops)
    # C: the files the command wrote, compiled strictly, driven through stdin
    out_c = tmp_path / "c"
    assert main(["monitor", str(path), "--name", "__for", "--lang", "c", "--driver", "-o", str(out_c)]) == 0
    p = c_ident("__for")
    files = {f.name: f.read_text() for f in out_c.iterdir()}
    assert set(files) == {f"{p}_monitor.h", f"{p}_monitor.c", f"{p}_driver.c"}
    assert "int for;" not in files[f"{p}_monitor.h"] and "int bt_for;" in files[f"{p}_monitor.h"]
    exe = rs.compile_c(tmp_path, files)
    names = [v.name for v in variables_read([decl.atoms[a] for a in mon.atoms])]
    names.sort(key=list(model.variables).index)
    types = {v.name: v.type for v in variables_read(list(decl.atoms.values()))}
    lines = ["r" if op == "r" else op + " " + " ".join(str(rs.c_value(vals[n], types[n])) for n in names)
             for op, vals in ops]
    res = subprocess.run([str(exe)], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    code = {"S": "safe", "U": "unsafe", "?": "unknown"}
    got = [(code[c], int(s)) for c, s in (ln.split() for ln in res.stdout.splitlines())]
    assert got == ref
    # Python: import the written module and step it
    out_py = tmp_path / "py"
    assert main(["monitor", str(path), "--name", "__for", "--lang", "python", "-o", str(out_py)]) == 0
    (py_file,) = out_py.iterdir()
    spec = importlib.util.spec_from_file_location("hostile_monitor", py_file)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    m = getattr(module, class_name("__for"))()
    py = []
    for op, vals in ops:
        if op == "r":
            m.reset()
            py.append((m.verdict, m.state))
        else:
            v = (m.step if op == "s" else m.test)({k: vals[k] for k in m.VARIABLES})
            py.append((v, m.state))
    assert py == ref


def test_monitor_command_refuses_broken_output(hostile, tmp_path, monkeypatch, capsys):
    path, _ = hostile
    real = c_monitor.generate_c_monitor

    def broken(*a, **kw):  # what the generator emitted before names were escaped
        h, c = real(*a, **kw)
        return h.replace("int bt_for;", "int for;"), c

    monkeypatch.setattr(c_monitor, "generate_c_monitor", broken)
    out = tmp_path / "c"
    assert main(["monitor", str(path), "--name", "__for", "--lang", "c", "-o", str(out)]) == 2
    assert "does not compile" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())  # nothing broken is written
    with pytest.raises(InternalError, match="does not load"):
        check_python_monitor("class M:\n    def verdict(self:\n", "M")
