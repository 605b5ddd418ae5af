"""Unit tests of the lowering (no engine): state vs definitions, provenance,
compact sets and tables (checked exhaustively with a small IR evaluator),
naming, and the NuSMV 2.5.4 restrictions of the emitted text."""
from __future__ import annotations

import itertools
import random
import re

import pytest

from btm_verify.dsl import model as M
from btm_verify.ir import ts as T
from btm_verify.ir.lower import LowerOptions, lower
from btm_verify.ir.names import KEYWORDS, Namer
from btm_verify.smv.emit import render
from randmodels import random_case
from test_smv_support import BOOL, I, b, inv, lit, make_model, ret, var, variable

X4 = I(0, 3)
x, y = var("x", X4), var("y", X4)


def action(aid, *body):
    return M.Action(aid, aid, tuple(body))


def plus1(v):
    return M.Binary("mod", M.Binary("+", var(v, X4), lit(1), I(1, 4)), lit(4), X4)


# --------------------------------------------------------------- a tiny IR evaluator


def ev(e, env):
    if isinstance(e, T.Const):
        return e.value
    if isinstance(e, T.Ref):
        return env[e.name]
    if isinstance(e, T.Ite):
        return ev(e.then, env) if ev(e.cond, env) else ev(e.other, env)
    if isinstance(e, T.Case):
        for c, v in e.arms:
            if ev(c, env):
                return ev(v, env)
        return ev(e.default, env)
    if isinstance(e, T.Member):
        return ev(e.arg, env) in e.values
    a = [ev(x, env) for x in e.args]
    return {
        "not": lambda: not a[0], "neg": lambda: -a[0], "and": lambda: all(a), "or": lambda: any(a),
        "implies": lambda: (not a[0]) or a[1], "iff": lambda: a[0] == a[1], "eq": lambda: a[0] == a[1],
        "ne": lambda: a[0] != a[1], "lt": lambda: a[0] < a[1], "le": lambda: a[0] <= a[1],
        "gt": lambda: a[0] > a[1], "ge": lambda: a[0] >= a[1], "add": lambda: a[0] + a[1],
        "sub": lambda: a[0] - a[1], "mul": lambda: a[0] * a[1], "div": lambda: T.c_div(*a),
        "mod": lambda: T.c_mod(*a),
    }[e.op]()


def defines_env(ts, base):
    env = dict(base)
    for d in ts.defines:
        env[d.name] = ev(d.expr, env)
    for a in ts.aux_vars:
        env[a.name] = ev(a.expr, env)
    return env


# --------------------------------------------------------------- state vs definitions


def test_liveness_classifies_variables():
    body = (
        M.Assign("a#1", "tmp", M.Binary("+", x, lit(0), X4)),  # written before any read: derived
        M.Assign("a#2", "x", plus1("x")),                 # read before written: state
        M.If("a#3", b("<", var("tmp", X4), lit(2)), (M.Assign("a#4", "half", lit(1)),), ()),  # maybe written
        M.Assign("a#5", "shown", var("tmp", X4)),          # written, read by a spec
    )
    m = make_model(action("a", *body), [variable("x", X4, 0), variable("tmp", X4, 0), variable("half", X4, 0),
                                        variable("shown", X4, 0), variable("k", X4, 2)],
                   specs=[inv("s", b("<", var("shown", X4), lit(4)))])
    ts = lower(m, {})
    kinds = {v: info.kind for v, info in ts.variables.items()}
    assert kinds == {"x": "state", "tmp": "derived", "half": "state", "shown": "state", "k": "constant"}
    assert {v.name for v in ts.state_vars} == {"x", "half", "shown"}
    # a derived variable's trace value comes from the previous state's final stage
    assert ts.variables["tmp"].final == "tmp_s1" and ts.provenance["tmp_s1"].detail == "final"
    # without the pass every written variable is state
    ts2 = lower(m, {}, LowerOptions(liveness=False))
    assert {v.name for v in ts2.state_vars} == {"x", "tmp", "half", "shown"}


def test_prerequisite_keeps_variables_state():
    m = make_model(action("a", M.Assign("a#1", "tmp", lit(1)), M.Assign("a#2", "x", var("tmp", X4))),
                   [variable("x", X4, 0), variable("tmp", X4, 0), variable("go", BOOL, True)],
                   prerequisite=var("go", BOOL))
    kinds = {v: info.kind for v, info in lower(m, {}).variables.items()}
    # with a false prerequisite nothing is written: tmp keeps its value, so it is state
    assert kinds["tmp"] == "state" and kinds["x"] == "state"
    m2 = make_model(m.root, list(m.variables.values()))
    assert lower(m2, {}).variables["tmp"].kind == "derived"


def test_sequence_without_running_child_needs_no_memory():
    kids = (action("a", ret("a#1", "success")), M.Check("c", "c", b("<", x, lit(2))))
    m = make_model(M.Sequence("s", "s", kids, memory=True), [variable("x", X4, 0)])
    ts = lower(m, {})
    assert not any(p.kind == "memory" for p in ts.provenance.values())
    kids2 = (action("a", ret("a#1", "running")), M.Check("c", "c", b("<", x, lit(2))))
    ts2 = lower(make_model(M.Sequence("s", "s", kids2, memory=True), [variable("x", X4, 0)]), {})
    mem = [s for s, p in ts2.provenance.items() if p.kind == "memory" and p.detail == "index"]
    assert mem == ["mem_s"]


# --------------------------------------------------------------- provenance and names


@pytest.mark.parametrize("seed", range(12))
def test_every_symbol_has_provenance(seed):
    case = random_case(seed)
    for enc in ("dfa", "subset"):
        ts = lower(case.model, case.monitors(enc))
        text = render(ts)
        main = text[text.index("MODULE main"):]
        declared = set(re.findall(r"^\s+(\w+) :(?!=)", main, re.M)) | set(re.findall(r"^\s+(\w+) :=", main, re.M))
        assert declared, text
        declared -= {"TRUE"} | {i.name for i in ts.instances}  # case arms; module instances hold no value
        missing = declared - set(ts.provenance)
        assert not missing, (missing, text)
        for inst in ts.instances:
            for sym in [s for s in ts.provenance if s.startswith(inst.name + ".")]:
                assert ts.provenance[sym].kind in ("verdict", "monitor_state")
        for node in case.model.nodes():
            st, act = ts.nodes[node.id]
            assert ts.provenance[st].kind == "status" and ts.provenance[act].kind == "active"
            assert ts.provenance[st].node == node.id
        for v, info in ts.variables.items():
            for sid, nid, sym in info.stages:
                p = ts.provenance[sym]
                assert (p.kind, p.var, p.stmt) == ("stage", v, sid)


def test_namer_avoids_keywords_and_constants():
    n = Namer()
    n.reserve("success")
    got = [n.fresh(s) for s in ("count", "X", "success", "a@2", "guard#2", "__hidden", "x-y", "9lives", "count")]
    assert got[0] == "count_v" and got[1] == "X_v" and got[2] != "success"
    assert all(re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", g) and g not in KEYWORDS for g in got)
    assert len(set(got)) == len(got)


# --------------------------------------------------------------- sets and tables


def _inset_model(elems_vars, members):
    m = make_model(action("a", ret("a#1", "success")), [variable(n, t, None) for n, t in elems_vars],
                   specs=[inv("s", M.InSet(tuple(var(n, t) for n, t in elems_vars), frozenset(members)))])
    return m


@pytest.mark.parametrize("seed", range(6))
def test_inset_is_exact_and_compact(seed):
    rnd = random.Random(seed)
    P = I(0, 7)
    k = 2 + seed % 2
    names = [(f"v{i}", P) for i in range(k)]
    members = {tuple(rnd.randrange(8) for _ in range(k)) for _ in range(20 + 10 * seed)}
    ts = lower(_inset_model(names, members), {})
    e = ts.specs[0].expr
    assert T.size(e) < 3 * k * len(members)  # smaller than one conjunction per member
    for vals in itertools.product(range(8), repeat=k):
        env = defines_env(ts, {n: v for (n, _), v in zip(names, vals)})
        assert ev(e, env) == (vals in members)


@pytest.mark.parametrize("seed", range(6))
def test_inset_from_overlapping_boxes_equals_the_per_member_formula(seed):
    """A set given as written boxes (overlaps allowed, never enumerated by the
    lowering) gives exactly the formula of the same set given member by member."""
    from btm_verify.dsl.valueset import Span, ValueSet

    rnd = random.Random(seed)
    k = 2 + seed % 2
    names = [(f"v{i}", I(0, 7)) for i in range(k)]
    boxes = []
    for _ in range(6 + 3 * seed):
        cols = []
        for _ in range(k):
            lo = rnd.randrange(10) - 1  # some boxes stick out of the variables' range
            cols.append(Span(lo, lo + rnd.randrange(4)))
        boxes.append(tuple(cols))
    points = {tuple(rnd.randrange(8) for _ in range(k)) for _ in range(5)}
    written = ValueSet.build(k, boxes, points)
    members = {t for t in itertools.product(*[range(-1, 13)] * k)
               if t in points or any(all(c.lo <= v <= c.hi for v, c in zip(t, b)) for b in boxes)}
    by_box = lower(_inset_model(names, written), {}).specs[0].expr
    by_member = lower(_inset_model(names, members), {}).specs[0].expr
    assert by_box == by_member
    ts = lower(_inset_model(names, written), {})
    for vals in itertools.product(range(8), repeat=k):
        env = defines_env(ts, {n: v for (n, _), v in zip(names, vals)})
        assert ev(ts.specs[0].expr, env) == (vals in members)


def test_inset_ranges_and_complements():
    P = I(0, 20)
    ts = lower(_inset_model([("v", P)], {(i,) for i in range(3, 15)}), {})
    assert ts.specs[0].expr == T.Op("and", (T.Op("ge", (T.Ref("v"), T.Const(3))), T.Op("le", (T.Ref("v"), T.Const(14)))))
    ts = lower(_inset_model([("v", P)], {(i,) for i in range(21) if i != 7}), {})
    assert ts.specs[0].expr == T.Op("ne", (T.Ref("v"), T.Const(7)))


def test_table_is_grouped_by_value_and_exact():
    P = I(0, 9)
    rows = {(i, j): ("a" if (i + j) % 3 == 0 else "b" if i < 5 else "c") for i in range(10) for j in range(10)}
    E = M.EnumType("R", ("a", "b", "c"))
    tab = M.Table("pol", (P, P), E, rows, None)
    call = M.TableCall("pol", (var("i", P), var("j", P)), E)
    m = make_model(action("a", ret("a#1", "success")), [variable("i", P, None), variable("j", P, None)],
                   tables={"pol": tab}, enums={"R": E}, specs=[inv("s", b("==", call, lit("a", E)))])
    ts = lower(m, {})
    aux = ts.aux_vars[0]  # 100 rows: one VAR pinned by an INVAR
    assert isinstance(aux.expr, T.Case) and len(aux.expr.arms) == 2  # the biggest group is the default
    for i, j in itertools.product(range(10), repeat=2):
        env = defines_env(ts, {"i": i, "j": j})
        assert env[aux.name] == rows[(i, j)]


# --------------------------------------------------------------- emitted text


@pytest.mark.parametrize("seed", range(12, 24))
def test_text_obeys_nusmv_254_restrictions(seed):
    case = random_case(seed)
    text = render(lower(case.model, case.monitors("dfa")))
    code = re.sub(r"--.*", "", text)
    assert not re.search(r"\b(max|min|abs)\s*\(", code)
    assert not re.search(r"\bin\s+-?\d+\s*\.\.", code)
    for line in code.splitlines():
        if line.startswith("INVAR "):
            assert "next(" not in line
    assert not re.search(r"\w-\w", code.replace(" - ", " ")), "minus must be spaced"
    assert "__" not in code


def test_const_equality_keeps_bool_and_int_apart():
    assert T.Const(True) != T.Const(1) and T.Const(0) != T.FALSE
    assert T.eq(T.Ref("q"), T.Const(0)) == T.Op("eq", (T.Ref("q"), T.Const(0)))


def test_c_division_folding():
    assert [T.c_div(-7, 5), T.c_mod(-7, 5), T.c_div(7, -5), T.c_mod(7, -5), T.c_div(-7, -5), T.c_mod(-7, -5)] == \
        [-1, -2, -1, 2, 1, -2]
    assert T.binop("mod", T.Const(-7), T.Const(5)) == T.Const(-2)


def test_defines_are_topologically_ordered():
    case = random_case(3)
    ts = lower(case.model, case.monitors("subset"))
    seen = set()
    names = {d.name for d in ts.defines}
    for d in ts.defines:
        assert not (T.refs(d.expr) & names) - seen, d.name
        seen.add(d.name)


# --------------------------------------------------------------- big domains stay intervals (issue 11 item 2)

_BIG_DOMAIN_SCRIPT = r"""
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, (1_500_000_000, 1_500_000_000))
sys.path.insert(0, sys.argv[1])
from btm_verify.dsl import model as M
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render
from test_smv_support import BOOL, I, b, inv, lit, make_model, ret, var, variable
HUGE = I(0, 10**38)
x = var("x", HUGE)
step = M.Action("a", "a", (
    M.If("a#0", b("<", x, lit(10**37)), (M.Assign("a#1", "x", M.Binary("+", x, lit(1), I(1, 10**38))),), ()),
    M.Assign("a#2", "f", M.InSet((x,), frozenset({(5,), (7,), (10**20,)}))),
    ret("a#3", "success")))
m = make_model(step, [variable("x", HUGE, 0), variable("f", BOOL, False)],
               specs=[inv("small", b("<=", x, lit(10**30)))])
text = render(lower(m, {}))
assert "x : 0..100000000000000000000000000000000000000;" in text, text
print("ok")
"""


def test_huge_domains_are_never_expanded(tmp_path):
    """A domain of 10^38 values is lowered and printed as an interval under a
    1.5 GB address-space cap (expanding it would need far more)."""
    import subprocess
    import sys
    from pathlib import Path

    p = subprocess.run([sys.executable, "-c", _BIG_DOMAIN_SCRIPT, str(Path(__file__).parents[1])],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stdout + p.stderr


def test_int_type_of_checks_contiguity_without_a_range():
    assert T.int_type_of([3, 1, 2]) == T.IntT(1, 3)
    t = T.int_type_of([0, 10**30])
    assert t.sparse == (0, 10**30) and T.domain_size(t) == 2
    assert T.domain_size(T.IntT(0, 10**38)) == 10**38 + 1 and 10**37 in T.domain(T.IntT(0, 10**38))
