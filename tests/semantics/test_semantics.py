"""The shared expression semantics (src/btm_verify/semantics): operators,
intervals, domains, constants, visitor."""
import itertools

import pytest

from btm_verify.errors import InternalError
from btm_verify.semantics import (
    BINARY, PY_DIV_MOD_SOURCE, TICK_STATUSES, EvalError, ExprVisitor, Status, Verdict, apply_binary, c_div,
    c_mod, domain_size, in_domain, intervals,
)


def test_c_division_truncates_toward_zero():
    assert [c_div(-7, 2), c_mod(-7, 2), c_div(7, -2), c_mod(7, -2), c_div(-7, -2), c_mod(-7, -2)] == \
        [-3, -1, -3, 1, 3, -1]
    for a, b in itertools.product(range(-12, 13), range(-6, 7)):
        if b:
            assert c_div(a, b) * b + c_mod(a, b) == a
            assert abs(c_mod(a, b)) < abs(b) and (c_mod(a, b) == 0 or (c_mod(a, b) > 0) == (a > 0))


def test_zero_divisor_raises_like_the_interpreter():
    for f in (c_div, c_mod):
        with pytest.raises(EvalError):
            f(3, 0)


def test_generated_python_helpers_agree():
    ns: dict = {}
    exec(PY_DIV_MOD_SOURCE, ns)
    for a, b in itertools.product(range(-12, 13), range(-6, 7)):
        if b:
            assert (ns["_div"](a, b), ns["_mod"](a, b)) == (c_div(a, b), c_mod(a, b))


@pytest.mark.parametrize("op", ["+", "-", "*", "div", "mod", "min", "max"])
def test_intervals_sound_and_tight(op):
    r = range(-6, 7)
    for a in itertools.combinations_with_replacement(r, 2):
        for b in itertools.combinations_with_replacement(range(-4, 5), 2):
            vals = [apply_binary(op, x, y) for x in range(a[0], a[1] + 1) for y in range(b[0], b[1] + 1)
                    if y or op not in ("div", "mod")]
            if not vals:
                continue
            lo, hi = intervals.binary(op, a, b)
            assert lo <= min(vals) and max(vals) <= hi
            if op != "mod":
                assert (lo, hi) == (min(vals), max(vals))


def test_operator_table_has_both_spellings():
    assert BINARY["div"].ir == "div" and BINARY["=="].ir == "eq" and BINARY["min"].ir is None
    assert apply_binary("le", 2, 3) is True and apply_binary("<=", 3, 2) is False
    assert apply_binary("implies", False, False) is True


class _T:
    def __init__(self, lo=None, hi=None, members=None, sparse=None):
        if lo is not None:
            self.lo, self.hi, self.sparse = lo, hi, sparse
        if members is not None:
            self.members = members


def test_domains_never_enumerate():
    big = _T(0, 10**38)
    assert domain_size(big) == 10**38 + 1 and in_domain(big, 10**37) and not in_domain(big, -1)
    assert not in_domain(big, True)
    assert in_domain(_T(0, 9, sparse=(1, 5)), 5) and not in_domain(_T(0, 9, sparse=(1, 5)), 2)
    e = _T(members=("a", "b"))
    assert domain_size(e) == 2 and in_domain(e, "a") and not in_domain(e, 0)
    assert in_domain(object(), False) and not in_domain(object(), 0)


def test_constants_are_their_words():
    assert Status.SUCCESS == "success" and str(Status.RUNNING) == "running" and f"{Verdict.UNSAFE}" == "unsafe"
    assert TICK_STATUSES == ("success", "failure", "running")
    assert {"safe": 1}[Verdict.SAFE] == 1


class Leaf:
    pass


class SubLeaf(Leaf):
    pass


class Other:
    pass


def test_visitor_dispatches_by_class_and_default_raises():
    class V(ExprVisitor):
        def visit_Leaf(self, e):
            return "leaf"

    assert V().visit(SubLeaf()) == "leaf"
    with pytest.raises(InternalError):
        V().visit(Other())


def test_semantics_imports_no_layer_above_it():
    """semantics/ is the bottom layer: it imports nothing from dsl/, ir/, interp/ (or any other package module but errors)."""
    import ast
    from pathlib import Path

    import btm_verify.semantics as S

    bad = []
    for p in Path(S.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 2:
                if (node.module or "").split(".")[0] != "errors":
                    bad.append(f"{p.name}: from {'.' * node.level}{node.module}")
            if isinstance(node, ast.Import) and any(a.name.startswith("btm_verify") for a in node.names):
                bad.append(f"{p.name}: import {[a.name for a in node.names]}")
    assert not bad, bad
