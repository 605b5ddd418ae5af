"""The node kinds of issue 10 written in .bt: parsed, checked (located errors)
and ticked by the interpreter, hand-computed per tick (docs/semantics.md)."""
from __future__ import annotations

import pytest

from btm_verify.dsl import loads
from btm_verify.dsl import model as m
from btm_verify.errors import BtmError
from btm_verify.interp import Interpreter, replay

# an action whose status follows the tick number n (n counts its own runs)
COUNTER = """
blackboard {{ n: 0..9 = 0 }}
action a {{ n := min(n + 1, 9); return {ret} }}
"""


def run(text, ticks):
    model = loads(text)
    it = Interpreter(model, {})
    return model, replay(it, next(iter(it.initial_states())), [{}] * ticks)


def statuses(results, node):
    return [r.statuses[node] for r in results]


def test_retry_runs_until_the_nth_failure():
    text = COUNTER.format(ret="if n == 4 then success else failure") + "tree retry 2 a\n"
    model, rs = run(text, 5)
    assert isinstance(model.root, m.Retry) and model.root.n == 2
    assert statuses(rs, "a") == ["failure", "failure", "failure", "success", "failure"]
    assert statuses(rs, "retry1") == ["running", "failure", "running", "success", "running"]
    assert [r.next_state.mem("retry1") for r in rs] == [1, 0, 1, 0, 1]


def test_timeout_counts_ticks_and_stops_the_child():
    inner = "blackboard { n: 0..9 = 0 }\naction a { n := min(n + 1, 9); return running }\n"
    text = inner + "tree timeout 2 sequence memory s { a; a2 }\naction a2 { return success }\n"
    model, rs = run(text, 4)
    assert isinstance(model.root, m.Timeout) and model.root.n == 2
    assert statuses(rs, "timeout1") == ["running", "running", "failure", "running"]
    assert [r.next_state.mem("timeout1") for r in rs] == [1, 2, 0, 1]


@pytest.mark.parametrize("word,policy,expect", [
    ("", "on_completion", ["failure", "failure", "failure"]),
    ("on_completion", "on_completion", ["failure", "failure", "failure"]),
    ("success_failure", "on_completion", ["failure", "failure", "failure"]),
    ("on_successful_completion", "on_successful_completion", ["failure", "success", "success"]),
    ("success_only", "on_successful_completion", ["failure", "success", "success"]),
    ("failure_only", "failure_only", ["failure", "failure", "failure"]),
])
def test_one_shot_policies(word, policy, expect):
    text = COUNTER.format(ret="if n == 1 then failure else success") + f"tree one_shot {word} a\n"
    model, rs = run(text, 3)
    assert model.root.policy == policy
    assert statuses(rs, "one_shot1") == expect
    ticked = [r.statuses["a"] is not None for r in rs]
    assert ticked == ([True, False, False] if policy != "on_successful_completion" else [True, True, False])


def test_one_shot_failure_only_ticks_again_after_success():
    text = COUNTER.format(ret="if n == 3 then failure else success") + "tree one_shot failure_only a\n"
    _, rs = run(text, 5)
    assert statuses(rs, "one_shot1") == ["success", "success", "failure", "failure", "failure"]
    assert statuses(rs, "a") == ["success", "success", "failure", None, None]


def test_success_on_selected_waits_for_the_named_children_only():
    text = """
    blackboard { n: 0..9 = 0 }
    action slow { n := min(n + 1, 9); return if n >= 2 then success else running }
    action forever { return running }
    action quick { return success }
    tree parallel success_on_selected(slow, quick) { slow; forever; quick }
    """
    model, rs = run(text, 2)
    assert model.root.selected == (0, 2)
    assert statuses(rs, "parallel1") == ["running", "success"]


def test_eternal_guard_checks_every_tick_and_stops_the_child():
    text = """
    blackboard { n: 0..9 = 0 }
    check ok = n < 2
    action a { n := min(n + 1, 9); return running }
    tree eternal_guard ok sequence memory s { a }
    """
    model, rs = run(text, 4)
    assert isinstance(model.root, m.EternalGuard) and model.root.guard == "ok"
    assert statuses(rs, "eternal_guard1") == ["running", "running", "failure", "failure"]
    assert statuses(rs, "a") == ["running", "running", None, None]
    assert rs[-1].next_state["n"] == 2


def test_with_partial_memory_is_memory():
    text = COUNTER.format(ret="running") + "tree sequence with_partial_memory { a }\n"
    model, _ = run(text, 1)
    assert model.root.memory


@pytest.mark.parametrize("tree,where,message", [
    ("parallel success_on_selected(a, zz) { a; b }", (6, 38), "'zz' is not a child of parallel"),
    ("parallel success_on_selected(a, a) { a; b }", (6, 38), "'a' is selected twice"),
    ("sequence success_on_selected(a) { a; b }", (6, 15), "is a parallel policy; sequence has none"),
    ("sequence with_true_memory { a; b }", (6, 15), "`with_true_memory` (BehaVerify's true memory) is not supported"),
    ("retry 0 a", (6, 12), "retry count 0 must be at least 1"),
    ("timeout 0 a", (6, 14), "timeout (ticks) 0 must be at least 1"),
    ("parallel success_on_one success_on_selected(a) { a; b }", (6, 30), "a second parallel policy"),
    ("eternal_guard a b", (6, 20), "'a' is an action, not a check"),
    ("eternal_guard zz b", (6, 20), "undefined check 'zz'"),
])
def test_located_errors(tree, where, message):
    text = "\n".join(["blackboard { n: 0..9 = 0 }", "action a { return success }",
                      "action b { return success }", "", "", f"tree {tree}"])
    with pytest.raises(BtmError) as exc:
        loads(text, "k.bt")
    assert (exc.value.loc.line, exc.value.loc.col) == where
    assert message in exc.value.message
    assert exc.value.one_line().startswith(f"k.bt:{where[0]}:{where[1]}: ")
