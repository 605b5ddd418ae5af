"""Every kind of model error is one BtmError with file:line:col, a message and a hint."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from btm_verify.dsl import load, loads
from btm_verify.errors import BtmError

BASE = """blackboard { x: 0..3 = 0; v: Verdict = unknown; b: bool = false }
action a { x := 1; return success }
tree a
"""

# name -> (model text, (line, col), words the message must contain)
CASES = {
    "syntax": ("blackboard { x: 0..3 = }\naction a { return success }\ntree a\n", (1, 24),
               "unexpected '}'"),
    "syntax_eof": ("action a { return success \n", (2, 1), "unexpected end of the file"),
    "bad_character": ("action a { x := 1 $ }\ntree a\n", (1, 19), "unexpected character '$'"),
    "reserved_word": ("enum E { a }\nblackboard { e: E = a }\naction q { return success }\ntree q\n",
                      (1, 6), "'E' is a reserved word"),  # at the declaration, not where E is read
    "reserved_var": ("blackboard { x: 0..1 = 0\n  G: 0..1 = 0 }\ncheck c = G == 0\ntree c\n",
                     (2, 3), "'G' is a reserved word"),
    "reserved_const": ("const N = 1\nconst tree = 5\n\nblackboard { y: 0..1 = 0 }\ncheck c = y == 0\ntree c\n",
                       (2, 7), "'tree' is a reserved word"),
    "missing_after": ("const x = 1\nconst y\n\nblackboard { z: 0..1 = 0 }\n", (2, 8),
                      "unexpected 'blackboard' (line 4) after 'y'"),
    "undefined": (BASE.replace("x := 1", "x := y + 1"), (2, 17), "undefined name 'y'"),
    "undefined_suggests": (BASE.replace("x := 1", "x := xx"), (2, 17), "did you mean 'x'?"),
    "duplicate": (BASE + "check a = true\n", (4, 7), "'a' is already declared as an action at m.bt:2:8"),
    # members are scoped per enum (issue 13): the same member in two enums is ambiguous only unqualified
    "duplicate_member": ("enum A1 { l }\nenum B1 { l }\nblackboard { q: bool = l == l }\naction a { return success }\ntree a\n",
                         (3, 29), "'l' is a member of A1 and B1"),
    "type_mismatch": (BASE.replace("x := 1", "x := b"), (2, 17), "'x' is 0..3 but the value is a boolean"),
    "condition_type": (BASE.replace("x := 1", "if x { x := 1 }"), (2, 15), "expected a condition"),
    "compare_types": (BASE.replace("x := 1", "b := x == b"), (2, 17), "cannot compare"),
    "init_out_of_domain": (BASE.replace("x: 0..3 = 0", "x: 0..3 = 7"), (1, 24), "is 7, outside the domain 0..3"),
    "const_assign_out_of_domain": (BASE.replace("x := 1", "x := 4"), (2, 17), "the constant 4 is outside"),
    "interval_leaves_domain": (BASE.replace("x := 1", "x := x + 1"), (2, 17), "clamp("),
    "division_by_zero_range": (BASE.replace("x := 1", "x := 3 div x"), (2, 17), "contains 0"),
    "unused_monitor": (BASE + "monitor m = ltl G x < 3\n", (4, 9), "monitor 'm' is never used"),
    "monitor_needs_verdict": (BASE.replace("x := 1", "b := test m") + "monitor m = ltl G x < 3\n",
                              (2, 12), "writes a Verdict but 'b' is bool"),
    "unknown_monitor": (BASE.replace("x := 1", "v := commit mm reset"), (2, 24), "undefined monitor 'mm'"),
    "missing_table_file": (BASE + 'table t(x) -> 0..3 from "nope.csv"\n', (4, 25), "not found"),
    "missing_never_file": (BASE.replace("x := 1", "v := test m") + 'monitor m = never "no.never" where p0 = x == 1\n',
                           (4, 19), "not found"),
    "node_used_twice": ("check c = true\naction a { return success }\ntree sequence { c; a; c }\n", (3, 23),
                        "node 'c' is used twice"),
    "return_type": (BASE.replace("return success", "return 3"), (2, 27), "return needs a status"),
    "no_tree": ("action a { return success }\n", (1, 1), "no `tree`"),
    "unknown_node_in_spec": (BASE + "spec s = invariant success(zz)\n", (4, 28), "undefined node 'zz'"),
    "node_not_in_tree": (BASE + "check c = true\nspec s = invariant success(c)\n", (5, 28), "not part of the tree"),
    "temporal_in_invariant": (BASE + "spec s = invariant G x < 3\n", (4, 20), "without temporal operators"),
    "temporal_in_check": ("blackboard { b: bool = true }\ncheck c = G b\ntree c\n", (2, 11), "outside an LTL/CTL"),
    "ctl_needs_quantifier": (BASE + "spec s = ctl G x < 3\n", (4, 14), "path quantifier"),
    "ctl_in_ltl": (BASE + "spec s = ltl AG x < 3\n", (4, 14), "CTL path quantifier in an LTL formula"),
    "temporal_inside_condition": (BASE + "spec s = ltl (G b) == b\n", (4, 15), "temporal operator inside a condition"),
    "case_not_exhaustive": (BASE.replace("x := 1", "x := case x { 0: 1 }"), (2, 17), "does not cover"),
    "status_outside_spec": (BASE.replace("x := 1", "b := success(a)"), (2, 17), "only be used in specs"),
    "env_var_in_check": ("environment { e: bool = any }\ncheck c = e\ntree c\n", (2, 11), "use an `env_check`"),
    "set_arity": (BASE.replace("x := 1", "b := (x, x) in {1, 2}"), (2, 17), "2-tuple with a set of 1-tuples"),
    "set_mixed_arity": ("const S = {1, (2, 3)}\naction a { return success }\ntree a\n", (1, 15), "mixes"),
    "define_cycle": (BASE + "define d = d + 1\n", (4, 12), "refers to itself"),
    "const_cycle": ("const A1 = B1\nconst B1 = A1\naction a { return success }\ntree a\n", (2, 12),
                    "defined in terms of itself"),
    "subtree_cycle": ("action a { return success }\nsubtree s = sequence { a; s }\ntree s\n", (2, 27), "contains itself"),
    "policy_on_sequence": ("action a { return success }\ntree sequence success_on_one { a }\n", (2, 15),
                           "parallel policy"),
    "enum_member_unknown": ("enum M { l, r }\nblackboard { m: M = up }\naction a { return success }\ntree a\n",
                            (2, 21), "'up' is not a member of M"),
    "table_incomplete": (BASE + "table t(q: 0..2) -> bool { 0: true, 1: false }\n", (4, 7), "has no row for 2"),
    "table_row_twice": (BASE + "table t(q: 0..1) -> bool { 0: true, 0: false, else: true }\n", (4, 37),
                        "given twice"),
    "table_key_domain": (BASE + "table t(q: 0..1) -> bool { 5: true, else: true }\n", (4, 28), "outside the parameter"),
    "table_arg_range": (BASE.replace("x := 1", "b := t(x)") + "table t(q: 0..1) -> bool { 0: true, 1: false }\n",
                        (2, 19), "outside the parameter's domain"),
    "table_untyped_param": (BASE + "table t(q) -> bool { else: true }\n", (4, 9), "has no type"),
    "duplicate_spec": (BASE + "spec s = invariant true\nspec s = invariant true\n", (5, 6), "already declared"),
    "quoted_formula_syntax": (BASE + 'spec s = ltl "G (x <)"\n', (4, 21), "unexpected ')'"),
    "assign_to_constant": ("const K = 1\naction a { K := 2 }\ntree a\n", (2, 12), "cannot assign to 'K'"),
    "repeat_count": ("action a { return success }\ntree repeat 0 a\n", (2, 13), "at least 1"),
    "empty_composite": ("tree sequence { }\n", (1, 6), "has no children"),
    "set_used_as_value": ("const S = {1}\nblackboard { x: 0..3 = 0 }\naction a { x := S }\ntree a\n", (3, 17),
                          "is a set"),
    "choice_out_of_domain": (BASE.replace("x := 1", "x := any {1, 7}"), (2, 21), "7 is outside the domain"),
    "two_trees": (BASE + "tree a\n", (4, 1), "a second `tree`"),
    "not_a_node": (BASE.replace("tree a", "tree x"), (3, 6), "not a node"),
}


def _check(text):
    with pytest.raises(BtmError) as exc:
        loads(text, file="m.bt")
    return exc.value


@pytest.mark.parametrize("name", sorted(CASES))
def test_error_kind(name):
    text, (line, col), words = CASES[name]
    err = _check(text)
    out = err.one_line()
    assert "\n" not in out
    assert err.loc is not None, out
    assert (err.loc.file, err.loc.line, err.loc.col) == ("m.bt", line, col), out
    assert out.startswith(f"m.bt:{line}:{col}: error: "), out
    assert words in out, out


def test_every_error_has_a_hint():
    missing = [n for n, (t, _, _) in CASES.items() if not _check(t).hint]
    assert missing == [], missing


def test_csv_row_out_of_domain_points_into_the_csv(tmp_path):
    (tmp_path / "p.csv").write_text("x,r\n0,1\n1,9\n")
    (tmp_path / "m.bt").write_text('blackboard { x: 0..1 = 0 }\ntable t(x) -> 0..3 from "p.csv"\n'
                                   'action a { x := t(x) - t(x) + 0 * 0 + min(t(x), 1); return success }\ntree a\n')
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    err = exc.value
    assert err.loc.file == str(tmp_path / "p.csv")
    assert (err.loc.line, err.loc.col) == (3, 3)
    assert "r = '9' is outside the domain 0..3" in err.one_line()


def test_csv_bad_header_and_duplicate(tmp_path):
    (tmp_path / "p.csv").write_text("x\n0\n")
    (tmp_path / "m.bt").write_text('blackboard { x: 0..1 = 0 }\ntable t(x) -> 0..1 from "p.csv"\n'
                                   'action a { x := t(x) }\ntree a\n')
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    assert exc.value.loc.line == 1 and "header has 1 columns" in exc.value.message
    (tmp_path / "p.csv").write_text("x,r\n0,1\n0,0\n")
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    assert exc.value.loc.line == 3 and "given twice" in exc.value.message


def test_missing_model_file(tmp_path):
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "none.bt")
    assert "no such model file" in exc.value.message


# --------------------------------------------------------------------------- through a process

CLI_CASES = ["syntax", "undefined_suggests", "interval_leaves_domain", "unused_monitor",
             "node_used_twice", "monitor_needs_verdict"]


def _run(args, cwd):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("name", CLI_CASES)
def test_error_through_a_process(name, tmp_path):
    text, (line, col), words = CASES[name]
    (tmp_path / "m.bt").write_text(text)
    r = _run([sys.executable, "-m", "btm_verify.dsl", "m.bt"], tmp_path)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"m.bt:{line}:{col}: error: ") and words in lines[0]


def _btm_verify():
    exe = Path(sys.executable).parent / "btm-verify"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "btm_verify.cli"]


@pytest.mark.parametrize("name", ["syntax", "duplicate", "table_incomplete"])
def test_error_through_the_cli(name, tmp_path):
    text, (line, col), words = CASES[name]
    (tmp_path / "m.bt").write_text(text)
    r = _run(_btm_verify() + ["check", "m.bt", "--spec", "s"], tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    assert re.search(rf"^m\.bt:{line}:{col}: error: .*{re.escape(words)}", r.stderr, re.M), r.stderr


def test_never_claim_checked_at_load(tmp_path):
    claim = (Path(__file__).resolve().parents[2] / "models" / "examples" / "no_reversal.never").read_text()
    (tmp_path / "c.never").write_text(claim)
    model = ('enum Dir { left, right }\nblackboard { dir: Dir = left; v: Verdict = unknown }\n'
             'monitor nr = never "c.never" where p0 = dir == left\naction g { v := test nr }\ntree g\n')
    (tmp_path / "m.bt").write_text(model)
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    assert (exc.value.loc.line, exc.value.loc.col) == (3, 9)
    assert "undeclared atom(s) p1" in exc.value.message and exc.value.hint
    (tmp_path / "c.never").write_text("never {\n  accept_init: if :: (p0) -> goto nowhere fi;\n}\n")
    (tmp_path / "m.bt").write_text(model.replace("p0 = dir == left", "p0 = dir == left, p1 = true"))
    with pytest.raises(BtmError) as exc:
        load(tmp_path / "m.bt")
    assert exc.value.loc.file == str(tmp_path / "c.never") and exc.value.loc.line == 2
