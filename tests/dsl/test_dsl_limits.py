"""Big domains and sets stay symbolic (issue 11 item 2): huge bounds are either
handled without enumerating them or refused with a located error that gives
the size and the limit (dsl/limits.py), never a MemoryError or OverflowError.

Every case runs in one child process under a 1.5 GB address-space cap, so a
regression that enumerates `0..1000000000` fails at once instead of eating
the machine's memory.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from btm_verify.dsl.limits import INT_MAX, MAX_DOMAIN

SKIP = "blackboard { y: 0..1 = 0 }\naction a { return success }\n"
BIG = 1_000_000_000

# name -> (model text, expected: ("ok", members or None) | ("error", line, col, words))
CASES = {
    "domain": (f"blackboard {{ x: 0..{BIG} = 0 }}\naction a {{ return success }}\ntree a\n",
               ("error", 1, 17, f"has {BIG + 1} values, more than the limit of {MAX_DOMAIN}")),
    "domain_at_limit": (f"blackboard {{ x: 0..{MAX_DOMAIN - 1} = any }}\naction a {{ x := any return success }}\n"
                        "tree a\n", ("ok", None)),
    "domain_over_limit": (f"blackboard {{ x: 0..{MAX_DOMAIN} = 0 }}\naction a {{ return success }}\ntree a\n",
                          ("error", 1, 17, f"{MAX_DOMAIN + 1} values")),
    "const_set": (f"const S = {{0..{BIG}}}\nblackboard {{ x: 0..10 = 0 }}\ncheck c = x in S\ntree c\n",
                  ("ok", 11)),
    "const_set_named_type": (f"const S = {{0..{BIG}}}\nblackboard {{ x: S = 0 }}\ncheck c = x == 0\ntree c\n",
                             ("error", 2, 17, f"the type S has {BIG + 1} values")),
    "tuple_set": (f"const S = {{(0..{BIG}, 0..{BIG}), (3, 4)}}\nblackboard {{ x: 0..10 = 0  y: 0..10 = 0 }}\n"
                  "check c = (x, y) in S\ntree c\n", ("ok", 121)),
    "set_union_overlap": (f"const S = {{0..{BIG}, 5..{2 * BIG}, 7}}\nblackboard {{ x: -3..10 = 0 }}\n"
                          "check c = x in S\ntree c\n", ("ok", 11)),
    "repeat": (f"{SKIP}tree repeat {BIG} a\n", ("error", 3, 13, f"{BIG + 1} values")),
    "retry": (f"{SKIP}tree retry {BIG} a\n", ("error", 3, 12, "values, more than the limit")),
    "digits_bound": ("blackboard { x: 0..12345678901234567890123456789012345678 = 0 }\n"
                     "action a { return success }\ntree a\n", ("error", 1, 20, "a 38-digit number")),
    "digits_const": ("const N = 99999999999999999999999999999999999999\n" + SKIP + "tree a\n",
                     ("error", 1, 11, f"outside the integers an engine can encode (-{INT_MAX}..{INT_MAX})")),
    "folded_const": ("const N = 65536 * 65536\nblackboard { x: 0..N = 0 }\naction a { return success }\ntree a\n",
                     ("error", 2, 20, "4294967296")),
    "any_big_set": (f"blackboard {{ x: 0..10 = any {{0..{BIG}}} }}\naction a {{ return success }}\ntree a\n",
                    ("error", 1, 29, "11 is outside the domain 0..10")),
    "choose_big_set": (f"blackboard {{ x: 0..10 = 0 }}\naction a {{ x := any {{3..{BIG}}} return success }}\n"
                       "tree a\n", ("error", 2, 21, "11 is outside the domain 0..10")),
    "case_arm_range": (f"blackboard {{ x: 0..10 = 0  y: 0..3 = 0 }}\n"
                       f"action a {{ y := case x {{ 0..{BIG}: 1 }} return success }}\ntree a\n", ("ok", None)),
    "table_key_range": (f"table f(k: 0..10) -> 0..1 {{ 0..{BIG}: 1 }}\nblackboard {{ x: 0..10 = 0 }}\n"
                        "check c = f(x) == 1\ntree c\n", ("error", 1, 29, "outside the parameter's domain")),
    "view_set": (f"const S = {{(0..{BIG}, 0)}}\n{SKIP}tree a\nview grid {{ obstacles = S }}\n",
                 ("error", 5, 13, "view key 'obstacles'")),
}

CHILD = r"""
import json, sys
from btm_verify.dsl import loads
from btm_verify.errors import BtmError
cases = json.loads(sys.stdin.read())
out = {}
for name, text in cases.items():
    try:
        model = loads(text, file="m.bt")
    except BtmError as exc:
        out[name] = ["error", exc.loc.line if exc.loc else None, exc.loc.col if exc.loc else None, exc.one_line()]
        continue
    except BaseException as exc:  # MemoryError, OverflowError: the regression this test is for
        out[name] = ["crash", type(exc).__name__, str(exc)[:200]]
        continue
    insets = [n.cond for n in model.nodes() if hasattr(n, "cond") and hasattr(n.cond, "members")]
    out[name] = ["ok", len(insets[0].members) if insets else None]
    if insets:  # the lowering must not enumerate beyond the clipped set either
        from btm_verify.ir.lower import lower
        lower(model, {})
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def results():
    cmd = [sys.executable, "-c", CHILD]
    if shutil.which("prlimit"):
        cmd = ["prlimit", "--as=1500000000", "--"] + cmd
    r = subprocess.run(cmd, input=json.dumps({k: v[0] for k, v in CASES.items()}), capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout)


@pytest.mark.parametrize("name", sorted(CASES))
def test_big_domain(results, name):
    expected = CASES[name][1]
    got = results[name]
    assert got[0] != "crash", got
    if expected[0] == "ok":
        assert got[0] == "ok", got
        if expected[1] is not None:
            assert got[1] == expected[1], got
        return
    assert got[0] == "error", got
    _, line, col, words = expected
    assert (got[1], got[2]) == (line, col), got[3]
    assert got[3].startswith(f"m.bt:{line}:{col}: error: ") and words in got[3], got[3]
    assert "\n" not in got[3]
