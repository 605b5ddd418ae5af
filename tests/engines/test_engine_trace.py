"""Trace parser: text and XML samples captured from the real NuSMV 2.5.4, and live traces."""
from __future__ import annotations

import pytest

from btm_verify.engines import Property, parse_text_trace, parse_xml_trace
from btm_verify.engines.output import parse_check
from btm_verify.engines.trace import convert_value
from btm_verify.errors import EngineError

# NuSMV 2.5.4, `check_invar -P low` on tests/fixtures/smv/counter.smv (basic trace explainer)
TEXT_LOW = """\
-- invariant x < 3  is false
-- as demonstrated by the following execution sequence
Trace Description: AG alpha Counterexample 
Trace Type: Counterexample 
-> State: 1.1 <-
  x = 0
  mode = idle
  high = FALSE
-> Input: 1.2 <-
  step = TRUE
-> State: 1.2 <-
  x = 1
  mode = busy
-> Input: 1.3 <-
-> State: 1.3 <-
  x = 2
-> Input: 1.4 <-
-> State: 1.4 <-
  x = 3
  high = TRUE
"""

# NuSMV 2.5.4, `show_traces -p 4 -o low.xml 1` after the check above
XML_LOW = """\
<?xml version="1.0" encoding="UTF-8"?>
<counter-example type="0" desc="AG alpha Counterexample" >
	<node>
		<state id="1">
			<value variable="x">0</value>
			<value variable="mode">idle</value>
			<value variable="high">FALSE</value>
		</state>
		<input id="2">
			<value variable="step">TRUE</value>
		</input>
	</node>
	<node>
		<state id="2">
			<value variable="x">1</value>
			<value variable="mode">busy</value>
			<value variable="high">FALSE</value>
		</state>
		<input id="3">
			<value variable="step">TRUE</value>
		</input>
	</node>
	<node>
		<state id="3">
			<value variable="x">2</value>
			<value variable="mode">busy</value>
			<value variable="high">FALSE</value>
		</state>
		<input id="4">
			<value variable="step">TRUE</value>
		</input>
	</node>
	<node>
		<state id="4">
			<value variable="x">3</value>
			<value variable="mode">busy</value>
			<value variable="high">TRUE</value>
		</state>
	</node>
	<loops> </loops>
</counter-example>"""

# NuSMV 2.5.4, `check_ltlspec -P back_to_zero` on tests/fixtures/smv/lasso.smv
TEXT_LASSO = """\
-- specification  G ( F x = 0)  is false
-- as demonstrated by the following execution sequence
Trace Description: LTL Counterexample 
Trace Type: Counterexample 
-> State: 1.1 <-
  x = 0
  odd = FALSE
-> State: 1.2 <-
  x = 1
  odd = TRUE
-- Loop starts here
-> State: 1.3 <-
  x = 2
  odd = FALSE
-> State: 1.4 <-
  x = 3
  odd = TRUE
-> State: 1.5 <-
  x = 2
  odd = FALSE
-- specification  G (x = 1 ->  X ( G x != 1))  is true
"""

XML_LASSO = """\
<?xml version="1.0" encoding="UTF-8"?>
<counter-example type="0" desc="LTL Counterexample" >
	<node>
		<state id="1">
			<value variable="x">0</value>
			<value variable="odd">FALSE</value>
		</state>
	</node>
	<node>
		<state id="2">
			<value variable="x">1</value>
			<value variable="odd">TRUE</value>
		</state>
	</node>
	<node>
		<state id="3">
			<value variable="x">2</value>
			<value variable="odd">FALSE</value>
		</state>
	</node>
	<node>
		<state id="4">
			<value variable="x">3</value>
			<value variable="odd">TRUE</value>
		</state>
	</node>
	<node>
		<state id="5">
			<value variable="x">2</value>
			<value variable="odd">FALSE</value>
		</state>
	</node>
	<loops> 3 </loops>
</counter-example>"""

LOW_STATES = [
    {"x": 0, "mode": "idle", "high": False},
    {"x": 1, "mode": "busy", "high": False},
    {"x": 2, "mode": "busy", "high": False},
    {"x": 3, "mode": "busy", "high": True},
]


def test_text_trace_forward_fills_states_and_inputs():
    t = parse_text_trace(TEXT_LOW)
    assert t.states == LOW_STATES
    assert t.inputs == [{"step": True}] * 3
    assert t.loop_start is None and t.number == 1
    assert t.description == "AG alpha Counterexample"


def test_text_lasso_loop_start_and_stop_at_next_verdict():
    t = parse_text_trace(TEXT_LASSO)
    assert [s["x"] for s in t.states] == [0, 1, 2, 3, 2]
    assert t.loop_start == 2 and t.states[-1] == t.states[2]
    assert t.inputs == [{}] * 4


def test_xml_trace_matches_text_trace():
    a, b = parse_text_trace(TEXT_LOW), parse_xml_trace(XML_LOW)
    assert (b.states, b.inputs, b.loop_start) == (a.states, a.inputs, a.loop_start)
    c, d = parse_text_trace(TEXT_LASSO), parse_xml_trace(XML_LASSO)
    assert (d.states, d.inputs, d.loop_start) == (c.states, c.inputs, c.loop_start)
    assert d.loop_start == 2 and d.description == "LTL Counterexample"


def test_value_conversion():
    assert convert_value("TRUE") is True and convert_value("FALSE") is False
    assert convert_value("-3") == -3 and convert_value(" 42 ") == 42
    assert convert_value("left") == "left" and convert_value("0ud8_5") == "0ud8_5"


def test_garbage_is_an_engine_error():
    with pytest.raises(EngineError, match="no state"):
        parse_text_trace("Trace Type: Counterexample\n")
    with pytest.raises(EngineError, match="unexpected line"):
        parse_text_trace("-> State: 1.1 <-\n  x = 0\n%%% garbage\n")
    with pytest.raises(EngineError, match="XML"):
        parse_xml_trace("<counter-example><node>")
    with pytest.raises(EngineError, match="no verdict"):
        parse_check("Segmentation fault?\n", "invariant", "bdd", None)


def test_spurious_trace_is_not_a_counterexample():
    # nuXmv's abstraction engines (text as reported by kieler/semantics and pyxmv users)
    text = ("-- invariant x < 3  is false\n-- as demonstrated by the following execution sequence\n"
            "Trace Description: AG alpha Counterexample\n-> State: 1.1 <-\n  x = 0\n"
            "-- Trace could not be completed.\n")
    out = parse_check(text, "invariant", "ic3", None)
    assert out.verdict == "violated" and out.trace is None


def test_cannot_prove_is_unknown_without_trace():
    text = ("-- cannot prove the invariant x < 3 is true or false : the induction fails\n"
            "-- as demonstrated by the following execution sequence\n-> State: 1.1 <-\n  x = 2\n")
    out = parse_check(text, "invariant", "bmc", 1)
    assert out.verdict == "unknown" and out.trace is None


@pytest.mark.engine
def test_live_text_and_xml_traces_agree(nusmv, smv_dir):
    for model, prop in (("counter.smv", Property("low", "invariant")),
                        ("lasso.smv", Property("back_to_zero", "ltl"))):
        with nusmv.session(smv_dir / model) as s:
            r = s.check(prop)
            x = s.xml_trace(r.trace.number)
        assert (x.states, x.inputs, x.loop_start) == (r.trace.states, r.trace.inputs,
                                                      r.trace.loop_start)
