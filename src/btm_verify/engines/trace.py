"""Read NuSMV / nuXmv counterexample traces (text and XML) into :class:`Trace`.

Text (the default "basic trace explainer", which reprints only changed values)::

    Trace Description: LTL Counterexample
    Trace Type: Counterexample
      -> State: 1.1 <-
        x = 0
        ok = TRUE          <- DEFINEs are printed like variables
      -> Input: 1.2 <-
        i = 1
      -- Loop starts here
      -> State: 1.2 <-
        x = 1

XML (``show_traces -p 4 -o file.xml N``): ``<node>`` elements each holding a
``<state id=k>``, optional ``<combinatorial>`` and ``<input id=k>`` with
``<value variable="x">0</value>`` children; ``<loops> k </loops>`` lists the
(1-based) state ids where a loop starts.

Both readers forward-fill so every state (and input) is complete, convert
values (TRUE/FALSE -> bool, integers -> int, else str) and return plain data.
"""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from ..errors import EngineError
from .results import Trace, Value

_STATE = re.compile(r"^->\s*State:\s*(\d+)\.(\d+)\s*<-$")
_INPUT = re.compile(r"^->\s*Input:\s*(\d+)\.(\d+)\s*<-$")
_ASSIGN = re.compile(r"^(\S.*?)\s+=\s+(.*)$")
_LOOP = "-- Loop starts here"
_INT = re.compile(r"^-?\d+$")

#: lines that end a trace in the engine's output (the next verdict, a prompt, our markers)
_END = re.compile(r"^(--\s|\*\*\*|BTMV-|NuSMV >|nuXmv >|WARNING|Warning)")


def convert_value(text: str) -> Value:
    """SMV value text -> Python value (TRUE/FALSE -> bool, integer -> int, else str)."""
    t = text.strip()
    if t == "TRUE":
        return True
    if t == "FALSE":
        return False
    if _INT.match(t):
        return int(t)
    return t


def parse_text_trace(text: str) -> Trace:
    """Parse one trace printed by the basic trace explainer (``show_traces`` / a check)."""
    states: list[dict[str, Value]] = []
    inputs: list[dict[str, Value]] = []
    loop_start: int | None = None
    pending_loop = False
    description = ""
    current: dict[str, Value] | None = None
    started = False
    number = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line:
            continue
        if line.startswith("Trace Description:"):
            description = line.split(":", 1)[1].strip()
            continue
        if line.startswith("Trace Type:"):
            continue
        if line == _LOOP:
            pending_loop = True
            continue
        m = _STATE.match(line)
        if m:
            started = True
            number = int(m.group(1))
            new = dict(states[-1]) if states else {}
            # the NuSMV convention: the input block precedes the state it leads to
            states.append(new)
            current = new
            if pending_loop:
                loop_start = len(states) - 1
                pending_loop = False
            continue
        m = _INPUT.match(line)
        if m:
            started = True
            new = dict(inputs[-1]) if inputs else {}
            inputs.append(new)
            current = new
            continue
        if started and _END.match(line):
            break
        m = _ASSIGN.match(line)
        if m and current is not None:
            current[m.group(1)] = convert_value(m.group(2))
            continue
        if started:
            raise EngineError(f"cannot read the engine's trace: unexpected line {line!r}")
    if not states:
        raise EngineError("cannot read the engine's trace: no state in it")
    _check_first_state(states)
    return Trace(states=states, inputs=_align_inputs(inputs, len(states)),
                 loop_start=loop_start, description=description, number=number)


def _check_first_state(states: list[dict[str, Value]]) -> None:
    """The engine prints every symbol in the first state, later only changes: a first
    state without values, or a later state naming a symbol the first lacks, is a
    trace cut or garbled on the way (EngineError)."""
    if not states[0]:
        raise EngineError("cannot read the engine's trace: its first state has no values "
                          "(the output was cut)")
    for i, st in enumerate(states[1:], 2):
        extra = set(st) - set(states[0])
        if extra:
            raise EngineError(f"cannot read the engine's trace: state {i} sets {sorted(extra)[0]}, "
                              "which the first state lacks (the output was cut or garbled)")


def _align_inputs(inputs: list[dict[str, Value]], n_states: int) -> list[dict[str, Value]]:
    want = max(n_states - 1, 0)
    if len(inputs) > want:  # e.g. an input block before the first state (never seen in practice)
        inputs = inputs[len(inputs) - want:]
    while len(inputs) < want:  # model without IVARs: the engine prints no input blocks
        inputs.append(dict(inputs[-1]) if inputs else {})
    return inputs


def parse_xml_trace(source: str) -> Trace:
    """Parse an XML trace (the text of a file written by ``show_traces -p 4 -o F``)."""
    try:
        root = ET.fromstring(source.strip())
    except ET.ParseError as exc:
        raise EngineError(f"cannot read the engine's XML trace: {exc}") from None
    if root.tag != "counter-example":
        raise EngineError(f"cannot read the engine's XML trace: root element <{root.tag}>")
    states: list[dict[str, Value]] = []
    inputs: list[dict[str, Value]] = []
    state_ids: list[int] = []
    for node in root.iter("node"):
        for child in node:
            values = {v.get("variable"): convert_value(v.text or "") for v in child.iter("value")}
            if child.tag in ("state", "combinatorial"):
                if child.tag == "state":
                    base = dict(states[-1]) if states else {}
                    states.append(base)
                    state_ids.append(int(child.get("id", len(states))))
                if states:
                    states[-1].update(values)
            elif child.tag == "input":
                base = dict(inputs[-1]) if inputs else {}
                base.update(values)
                inputs.append(base)
    if not states:
        raise EngineError("cannot read the engine's XML trace: no state in it")
    loop_start = None
    loops = root.find("loops")
    if loops is not None and (loops.text or "").strip():
        first = int(re.split(r"[\s,]+", loops.text.strip())[0])
        if first in state_ids:
            loop_start = state_ids.index(first)
        elif 1 <= first <= len(states):
            loop_start = first - 1
    return Trace(states=states, inputs=_align_inputs(inputs, len(states)),
                 loop_start=loop_start, description=root.get("desc", ""))
