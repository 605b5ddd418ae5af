"""dsl.valueset.ValueSet against the frozenset of the same tuples."""
from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from btm_verify.dsl import valueset
from btm_verify.dsl.valueset import SMALL, Span, ValueSet, box_values

# 2-component boxes: an int span (up to 1500 wide, so some boxes exceed SMALL) and an enum column
spans = st.tuples(st.integers(-40, 40), st.integers(0, 1500)).map(lambda t: Span(t[0], t[0] + t[1]))
colours = st.sets(st.sampled_from(["red", "green", "blue"]), min_size=1).map(frozenset)
boxes = st.lists(st.tuples(spans, colours), max_size=5)
points = st.lists(st.tuples(st.integers(-50, 1600), st.sampled_from(["red", "green", "blue"])), max_size=6)


def explicit(bs, ps) -> frozenset:
    return frozenset(t for b in bs for t in box_values(b)) | frozenset(ps)


@settings(max_examples=40, deadline=None)
@given(boxes, points, st.tuples(spans, colours), st.sampled_from([0, valueset.ENUMERATE]))
def test_valueset_is_the_set_of_its_tuples(bs, ps, clip, enumerate_up_to):
    valueset.ENUMERATE = enumerate_up_to  # 0: exercise the box subtraction on these small sets
    try:
        _same_as_frozenset(bs, ps, clip)
    finally:
        valueset.ENUMERATE = 2**20


def _same_as_frozenset(bs, ps, clip):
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


def test_clipping_keeps_the_written_boxes_without_enumerating():
    written = [(Span(i, i + 40), Span(0, 30)) for i in range(0, 900, 3)]  # 300 overlapping boxes
    vs = ValueSet.build(2, written)
    assert vs.meet_box((Span(0, 5000), Span(0, 99))) is vs  # the hull fits: nothing to do
    clipped = vs.meet_box((Span(0, 100), Span(0, 99)))
    assert len(clipped.cover) == 34 and vs._norm is None and clipped._norm is None
    assert vs.size_bound() >= len(vs) == 938 * 31
