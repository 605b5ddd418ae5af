"""dsl.valueset.ValueSet against the frozenset of the same tuples."""
from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from btm_verify.dsl.valueset import SMALL, Span, ValueSet, box_values

# 2-component boxes: an int span (up to 3000 wide, so some boxes exceed SMALL) and an enum column
spans = st.tuples(st.integers(-40, 40), st.integers(0, 3000)).map(lambda t: Span(t[0], t[0] + t[1]))
colours = st.sets(st.sampled_from(["red", "green", "blue"]), min_size=1).map(frozenset)
boxes = st.lists(st.tuples(spans, colours), max_size=5)
points = st.lists(st.tuples(st.integers(-50, 3100), st.sampled_from(["red", "green", "blue"])), max_size=6)


def explicit(bs, ps) -> frozenset:
    return frozenset(t for b in bs for t in box_values(b)) | frozenset(ps)


@settings(max_examples=60, deadline=None)
@given(boxes, points, st.tuples(spans, colours))
def test_valueset_is_the_set_of_its_tuples(bs, ps, clip):
    vs = ValueSet.build(2, bs, ps)
    ref = explicit(bs, ps)
    assert len(vs) == len(ref)
    assert vs == ref and ref == vs and frozenset(vs) == ref
    assert hash(vs) == hash(ref)
    assert all(t in vs for t in list(ref)[:50])
    assert (-99, "red") not in vs and (0, "pink") not in vs
    # the stored boxes are big and pairwise disjoint, and no point lies in a box
    seen = set()
    for b in vs.boxes:
        assert len(b[0]) * len(b[1]) > SMALL
        tuples = set(box_values(b))
        assert not tuples & seen and not tuples & vs.points
        seen |= tuples
    clipped = vs.meet_box(clip)
    assert clipped == frozenset(t for t in ref if t[0] in clip[0] and t[1] in clip[1])


def test_a_billion_values_cost_nothing():
    vs = ValueSet.build(1, [(Span(0, 10**9),), (Span(5, 2 * 10**9),)], [(7,), (-1,)])
    assert len(vs) == 2 * 10**9 + 2
    assert (10**9 + 3,) in vs and (-2,) not in vs
    assert vs.as_span() == (-1, 2 * 10**9)
    assert vs.meet_box((Span(-5, 3),)) == frozenset({(-1,), (0,), (1,), (2,), (3,)})
