"""Fuzz: mutated valid models are either accepted or rejected with a located BtmError.

Nothing else may escape `loads` (the path `btm-verify` takes through `load`):
no lark exception, no KeyError, no RecursionError, no traceback.
"""
from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btm_verify.dsl import loads
from btm_verify.dsl.model import Model
from btm_verify.errors import BtmError

EXAMPLES = Path(__file__).resolve().parents[2] / "models" / "examples"
SOURCES = {p.name: p.read_text() for p in sorted(EXAMPLES.glob("*.bt")) if p.name != "design_drone.bt"}
NAMES = sorted(SOURCES)
TOKEN = re.compile(r"\s+|[A-Za-z_][A-Za-z0-9_]*|[0-9]+|\"[^\"\n]*\"|:=|\.\.|->|<->|==|!=|<=|>=|.", re.S)
ALPHABET = "abxyz019_ (){}[],;:=.<>-+*!&|@#\"\n\t$?AEGFXUR"


def tokens(text):
    return TOKEN.findall(text)


@st.composite
def mutated(draw):
    name = draw(st.sampled_from(NAMES))
    toks = tokens(SOURCES[name])
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["delete", "duplicate", "swap", "insert", "replace", "truncate"]))
        if not toks:
            break
        i = draw(st.integers(0, len(toks) - 1))
        if kind == "delete":
            del toks[i]
        elif kind == "duplicate":
            toks.insert(i, toks[i])
        elif kind == "swap":
            j = draw(st.integers(0, len(toks) - 1))
            toks[i], toks[j] = toks[j], toks[i]
        elif kind == "insert":
            toks.insert(i, draw(st.text(ALPHABET, min_size=1, max_size=4)))
        elif kind == "replace":
            toks[i] = draw(st.sampled_from([t for t in toks if t.strip()] + ["0", "99", "-1", "true", "any"]))
        else:
            toks = toks[:i]
    return name, "".join(toks)


def _accepts_or_locates(name, text):
    try:
        model = loads(text, file=name, base_dir=EXAMPLES)
    except BtmError as exc:
        assert exc.loc is not None, exc.one_line()
        assert exc.loc.line >= 1 and exc.loc.col >= 1, exc.one_line()
        line = exc.one_line()
        assert "\n" not in line and re.match(r"^[^:]+:\d+:\d+: error: ", line), line
        return
    assert isinstance(model, Model)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_models(case):
    _accepts_or_locates(*case)


@settings(max_examples=100, deadline=None)
@given(st.text(ALPHABET, max_size=60))
def test_random_text(text):
    _accepts_or_locates("r.bt", text)


def test_deep_nesting_is_an_error_not_a_crash():
    text = "blackboard { x: 0..1 = 0 }\ncheck c = " + "(" * 3000 + "x == 0" + ")" * 3000 + "\ntree c\n"
    _accepts_or_locates("deep.bt", text)
