"""Integer set literals take a fast path (one token, a regular-expression reader);
they must mean exactly what the grammar's general set syntax means."""
from __future__ import annotations

import random

import pytest

from btm_verify.dsl import loads
from btm_verify.errors import BtmError

TEMPLATE = """model m
const ZERO = 0
const S = {set}
blackboard {{ x: -5..9 = 0  y: -5..9 = 0 }}
action a {{ x := min(x + 1, 9); return success }}
tree a
spec s = invariant not ((x, y) in S)
"""


def members(text: str) -> frozenset:
    return loads(TEMPLATE.format(set=text)).specs["s"].expr.arg.members


def random_set(rng: random.Random) -> list[str]:
    def item():
        lo = rng.randint(-5, 9)
        return str(lo) if rng.random() < 0.5 else f"{lo}..{rng.randint(lo, 9)}"
    return [f"({item()}, {item()})" for _ in range(rng.randint(1, 12))]


@pytest.mark.parametrize("seed", range(30))
def test_fast_path_means_what_the_grammar_means(seed):
    items = random_set(random.Random(seed))
    fast = "{" + ",\n  ".join(items) + "}"
    slow = "{(ZERO + 0, ZERO), " + ", ".join(items) + "}"  # a name forces the general grammar
    assert members(fast) | {(0, 0)} == members(slow)


@pytest.mark.parametrize("bad, col, what", [
    ("{(1, 2}", 12, "unclosed"), ("{(1, 2),, (3, 4)}", 19, "unexpected ','"),
    ("{(1)}", 14, "two or more"), ("{(1, 2) (3, 4)}", 19, "unexpected '('"),
])
def test_fast_path_errors_have_locations(bad, col, what):
    with pytest.raises(BtmError) as err:
        members(bad)
    assert err.value.loc.line == 3 and err.value.loc.col == col and what in err.value.message


@pytest.mark.parametrize("bad, what", [
    ("{(1, 5..2), (0, 0)}", "empty range 5..2"),
    ("{(1, 2), (1, 2, 3)}", "set mixes 2-tuples and 3-tuples"),
    ("{(1, 2147483648)}", "outside the integers"),
    ("{(1, 2), 3}", "set mixes 2-tuples and 1-tuples"),
])
def test_sets_the_fast_reader_leaves_to_the_checker_give_its_errors(bad, what):
    """Well-formed sets the checker rejects go through the general reader, so the
    error (and its location) is the checker's, as without the fast path."""
    with pytest.raises(BtmError) as err:
        members(bad)
    assert what in err.value.message and err.value.loc.line == 3


def test_fast_reader_keeps_boxes_and_builds_items_on_demand():
    from btm_verify.dsl import ast_nodes as P
    from btm_verify.dsl.parser import parse
    from btm_verify.dsl.valueset import Span

    decl = next(d for d in parse(TEMPLATE.format(set="{(0..2, -1), (0..2, -1),\n (3, 4)}")).decls
                if getattr(d, "name", None) == "S")
    s = decl.value
    assert isinstance(s, P.NumSetE) and s.arity == 2
    assert s.boxes == [(Span(0, 2), Span(-1, -1))] * 2 + [(Span(3, 3), Span(4, 4))]
    assert s.boxes[0] is s.boxes[1]  # equal element texts share one box
    third = s.items[2]  # the general reader's AST, with its location
    assert isinstance(third, P.TupleE) and (third.loc.line, third.loc.col) == (4, 2)
    assert [it.value for it in third.items] == [3, 4]
