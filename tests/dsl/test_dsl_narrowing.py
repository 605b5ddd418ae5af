"""Guard narrowing in the range check (issue 11 item 8, dsl/check/narrowing.py).

Examples of accepted guarded idioms and of real overflows still caught, then
soundness against the interpreter: for random guarded actions, whenever the
checker accepts a model, exhaustive exploration with the interpreter (which
raises EvalError on a write outside a domain or a division by zero) finds no
such run.
"""
from __future__ import annotations

import random

import pytest

from btm_verify.dsl import loads
from btm_verify.errors import BtmError
from btm_verify.interp.explore import explore
from btm_verify.interp.interpreter import Interpreter


def check(body: str, decl: str = "n: 0..5 = 0  m: 0..5 = 0  b: bool = false"):
    text = f"blackboard {{ {decl} }}\naction a {{ {body} return success }}\ntree a\n"
    return loads(text, file="t.bt")


ACCEPTED = [
    "if n < 5 { n := n + 1 }",  # the bounded counter of the issue
    "if 5 > n { n := n + 1 }",
    "if not (n >= 5) { n := n + 1 }",
    "if n != 5 { n := n + 1 }",
    "if n > 0 and m < 5 { n := n - 1  m := m + 1 }",
    "if n < m { n := n + 1 }",
    "if n >= 5 { n := 0 } else { n := n + 1 }",
    "if n in {0..3} { n := n + 2 }",
    "if n < 5 { if m < 2 { n := n + 1 } }",
    "if n < 5 { if true { n := 0 } n := n + 1 }",
    "if not (n < 5 -> b) { n := n + 1 }",
    "if n > 0 { m := 5 div n }",
    "if n != 0 { m := 5 mod n }",
    "n := if n < 5 then n + 1 else 0",
    "n := case { n < 5: n + 1, else: 0 }",
    "n := case { n >= 5: 0, else: n + 1 }",
    "if n < 3 { n := n + 1  n := n + 1 }",  # the interval follows the assignments
]

REJECTED = [
    ("n := n + 1", "1..6"),
    ("if n <= 5 { n := n + 1 }", "1..6"),
    ("if n < 5 { n := n + 1  n := n + 1 }", "2..6"),
    ("if n > 0 or m > 0 { n := n - 1 }", "-1..4"),
    ("if n != 0 { n := n + 1 }", "2..6"),
    ("if n < 5 { } else { n := n + 1 }", "6..6"),
    ("if n < 5 { b := true } n := n + 1", "1..6"),
    ("if n < 5 { n := any  n := n + 1 }", "1..6"),
    ("if n < 5 -> m > 2 { n := n + 1 }", "1..6"),
    ("if n in {0..4} { n := n + 2 }", "2..6"),
    ("if n < 5 { n := 5  n := n + 1 }", "6..6"),
    ("m := 5 div n", "contains 0"),
    ("if n < 4 { m := 5 div n }", "contains 0"),
    ("n := if n < 5 then n + 2 else 0", "0..6"),
    ("if n <= 2 or n >= 1 { n := n + 2 }", "2..7"),  # a disjunction narrows to the hull
    ("if not (n > 2 and n < 4) { n := n + 1 }", "1..6"),
]


@pytest.mark.parametrize("body", ACCEPTED)
def test_guarded_assignment_is_accepted(body):
    check(body)


@pytest.mark.parametrize("body,words", REJECTED)
def test_real_overflow_is_still_rejected(body, words):
    with pytest.raises(BtmError) as exc:
        check(body)
    assert words in exc.value.one_line() and exc.value.loc.line == 2


def test_nodes_keep_their_declared_types():
    model = check("if n < 5 { n := n + 1 }")
    assign = model.node("a").body[0].then[0]
    assert assign.expr.left.type == model.variables["n"].type  # the Var: declared 0..5
    assert (assign.expr.type.lo, assign.expr.type.hi) == (1, 5)  # the sum: narrowed


# ----------------------------------------------------------------- soundness against the interpreter

VARS = {"n": (0, 4), "m": (-2, 3)}
OPS = ["<", "<=", ">", ">=", "==", "!="]


def _atom(r: random.Random) -> str:
    v = r.choice(list(VARS))
    rhs = r.choice([str(r.randint(-3, 5)), r.choice(list(VARS)), f"{r.choice(list(VARS))} + {r.randint(-2, 2)}"])
    cond = f"{v} {r.choice(OPS)} {rhs}" if r.random() < 0.8 else f"{v} in {{{r.randint(-2, 1)}..{r.randint(1, 4)}}}"
    return cond if r.random() < 0.5 else f"{rhs} {r.choice(OPS)} {v}" if " in " not in cond else cond


def _cond(r: random.Random, depth=0) -> str:
    if depth < 2 and r.random() < 0.35:
        op = r.choice(["and", "or", "->"])
        return f"({_cond(r, depth + 1)} {op} {_cond(r, depth + 1)})"
    if r.random() < 0.15:
        return f"not ({_cond(r, depth + 1)})"
    return _atom(r)


def _value(r: random.Random, target: str, depth=0) -> str:
    x = target if r.random() < 0.7 else r.choice(list(VARS))
    k = r.choices([
        f"{x} + 1", f"{x} - 1", f"{x} + {r.randint(-2, 2)}", f"{x} - {r.choice(list(VARS))}",
        str(r.randint(-3, 5)), f"6 div {x}", f"{x} mod {r.choice(list(VARS))}",
    ], weights=[4, 4, 2, 1, 2, 1, 1])[0]
    if depth < 1 and r.random() < 0.25:
        return f"(if {_cond(r)} then {_value(r, target, 1)} else {_value(r, target, 1)})"
    return k


def _stmts(r: random.Random, depth=0, guarded=None) -> str:
    out = []
    for _ in range(r.randint(1, 2)):
        kind = r.random()
        target = guarded if guarded and r.random() < 0.7 else r.choice(list(VARS))
        if kind < 0.3:  # the guarded counter idiom, with a right or a wrong bound
            lo, hi = VARS[target]
            op, bound = r.choice([("<", hi), ("<=", hi), (">", lo), (">=", lo), ("!=", hi), ("!=", lo)])
            step = r.choice([1, -1, 2])
            out.append(f"if {target} {op} {bound + r.randint(-1, 1)} {{ {target} := {target} + {step} }}")
        elif kind < 0.55 and depth < 2:
            cond = _cond(r)
            inner = next((v for v in VARS if cond.lstrip("(not ").startswith(v)), None)
            other = f" else {{ {_stmts(r, depth + 1, inner)} }}" if r.random() < 0.5 else ""
            out.append(f"if {cond} {{ {_stmts(r, depth + 1, inner)} }}{other}")
        elif kind < 0.6:
            out.append(f"{target} := any")
        elif guarded is None and r.random() < 0.6:  # unguarded: mostly constants
            out.append(f"{target} := {r.randint(VARS[target][0] - 1, VARS[target][1])}")
        else:
            out.append(f"{target} := {_value(r, target)}")
    return "  ".join(out)


def _model(r: random.Random) -> str:
    decl = "  ".join(f"{v}: {lo}..{hi} = any" for v, (lo, hi) in VARS.items())
    return f"blackboard {{ {decl} }}\naction a {{ {_stmts(r)}  return success }}\ntree a\n"


def test_accepted_models_never_leave_a_domain_in_the_interpreter():
    r = random.Random(11)
    accepted = rejected = 0
    for _ in range(400):
        text = _model(r)
        try:
            model = loads(text, file="r.bt")
        except BtmError as exc:
            assert exc.loc is not None, text
            rejected += 1
            continue
        accepted += 1
        explore(Interpreter(model, {}))  # an EvalError here is a false acceptance: the test fails
    assert accepted >= 60 and rejected >= 60, (accepted, rejected)
