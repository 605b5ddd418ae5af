"""The view hook (btm_verify.views) and the grid view (views/grid.py)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from btm_verify import views
from btm_verify.views import grid
from btm_verify.views.grid import GridView, to_text

OBST = frozenset({(1, 1), (2, 1)})
CONFIG = {"width": 4, "height": 3, "x": "x", "y": "y", "goal_x": "gx", "goal_y": "gy", "obstacles": OBST}


def st(x, y, gx=3, gy=2):
    return {"x": x, "y": y, "gx": gx, "gy": gy, "other": 0}


def rows(text: str) -> list[str]:
    """The grid rows of a one-picture rendering (label column stripped)."""
    lines = text.splitlines()
    return [line[2:] for line in lines if line[:1].isdigit() and line[1:2] == " "][: CONFIG["height"]]


def test_picture_marks_start_path_drone_goal_and_obstacles():
    text = to_text(grid.render(CONFIG, [st(0, 0), st(0, 2), st(2, 2)], each_tick=False))
    r = rows(text)
    assert r == [
        "• · D G ",  # y = 2: path (0,2), drone (2,2), goal (3,2)
        "· ████· ",  # y = 1: obstacles (1,1), (2,1)
        "S · · · ",  # y = 0: start
    ]
    assert "drone at (2, 2)" in text and "destination (3, 2)" in text
    assert "0 1 2 3" in text  # x axis


def test_crash_is_shown_on_the_obstacle():
    text = to_text(grid.render(CONFIG, [st(0, 1), st(2, 1)], each_tick=False))
    assert rows(text)[1] == "S ██✗ · "  # (1, 1) is an obstacle, the drone is on (2, 1)
    assert "ON AN OBSTACLE" in text


def test_earlier_destinations_and_loop_cells():
    states = [st(0, 0, 0, 2), st(0, 2, 3, 0), st(3, 0, 3, 2), st(3, 2, 3, 0)]
    r = rows(to_text(grid.render(CONFIG, states, each_tick=False, loop_start=2)))
    assert r[0][0:2] == "g "  # (0, 2): an earlier destination (drawn over the path)
    assert r[2] == "S · · G "  # (3, 0): the final destination, drawn over the loop mark
    assert r[0][6:8] == "D "


def test_each_tick_draws_the_path_up_to_each_tick():
    states = [st(0, 0), st(0, 2), st(2, 2)]
    text = to_text(grid.render(CONFIG, states, each_tick=True))
    assert "tick 0" in text and "tick 1" in text and "end" in text
    # the first frame shows the drone at the start and nothing else of the path
    first = [line.split("│")[1] for line in text.splitlines() if line.count("│") >= 2]
    assert first[0].startswith("· · · G ")  # y = 2 in frame 0: only the goal
    assert first[2].startswith("D · · · ")  # y = 0 in frame 0: the drone itself


def test_auto_frames_only_for_short_traces_on_small_grids():
    short = to_text(grid.render(CONFIG, [st(0, 0), st(0, 2)]))
    assert "tick 0" in short
    long = to_text(grid.render(CONFIG, [st(0, 0)] * (grid.AUTO_FRAMES_MAX_STATES + 1)))
    assert "tick 0" not in long


def test_config_values_from_the_checker_are_accepted():
    """The checker gives variables as `Var` objects (with .name) and ints as ints."""
    cfg = dict(CONFIG, x=SimpleNamespace(name="x"), y=SimpleNamespace(name="y"))
    view = GridView(cfg)
    assert view.position(st(1, 2)) == (1, 2)
    assert view.goal(st(1, 2)) == (3, 2)


def test_bad_config_is_reported():
    with pytest.raises(ValueError, match="missing"):
        GridView({"width": 3})
    with pytest.raises(ValueError, match="width"):
        GridView(dict(CONFIG, width=0))


def test_dispatch_on_view_names():
    model = SimpleNamespace(views={"grid": CONFIG, "sonar": {"a": 1}})  # no renderer for 'sonar'
    picture = views.render(model, [st(0, 0)])
    assert picture is not None and "grid 4x3" in to_text(picture)
    assert views.render(SimpleNamespace(views={}), [st(0, 0)]) is None
    assert views.render({"sonar": {}}, [st(0, 0)]) is None
    assert views.renderer("grid") is grid
    assert views.renderer("../etc") is None


def test_render_the_real_drone_model():
    from pathlib import Path

    from btm_verify.dsl import load

    model = load(Path(__file__).resolve().parents[2] / "models" / "drone_10x10_sparse.bt")
    text = to_text(views.render(model, [{"x": 4, "y": 4, "goal_x": 6, "goal_y": 1},
                                        {"x": 6, "y": 4, "goal_x": 6, "goal_y": 1}], each_tick=False))
    lines = text.splitlines()
    assert lines[0].startswith("grid 10x10: drone at (6, 4)")
    assert "· · · · S · D · · · " in text  # y = 4
    assert "· · · · · ██████· · " in text  # y = 2: obstacles (5..7, 2)
