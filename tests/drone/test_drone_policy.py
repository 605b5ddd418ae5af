"""The drone generator (scripts/gen_drone.py) and its Python reference of the
scenario: grids, the shortest-path policy, its compact encoding, the explicit
state search. No model checker involved."""
from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
GRID_DIR = Path(__file__).resolve().parents[2] / "models" / "grids"


def _load_gen():
    spec = importlib.util.spec_from_file_location("gen_drone", ROOT / "scripts" / "gen_drone.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["gen_drone"] = mod
    spec.loader.exec_module(mod)
    return mod


gen = _load_gen()


def grid(n: int, family: str):
    return next(g for g in gen.paper_grids([n], GRID_DIR) if g.family == family)


@pytest.fixture(scope="module")
def small_grids():
    return [gen.dense_grid(10), gen.sparse_grid(12, squares=4, max_size=2, seed=3), grid(10, "sparse")]


def bfs_dist(g, goal):
    import networkx as nx

    graph = nx.grid_2d_graph(g.n, g.n)
    graph.remove_nodes_from(g.obstacles)
    return nx.single_source_shortest_path_length(graph, goal)


# --------------------------------------------------------------------------- grids


def test_paper_grids_load_all_18():
    grids = gen.paper_grids(None, GRID_DIR)
    assert len(grids) == 18
    assert {(g.n, g.family) for g in grids} == {(n, f) for n in range(10, 55, 5) for f in ("dense", "sparse")}
    for g in grids:
        assert g.start == ((g.n - 1) // 2, (g.n - 1) // 2)
        assert g.start not in g.obstacles
        raw = json.loads((GRID_DIR / f"{'dense_fixed' if g.family == 'dense' else 'sparse_random'}_{g.n}x{g.n}.json").read_text())
        assert g.obstacles == {tuple(c) for c in raw["obstacle_cells"]}  # all connected: nothing filled


@pytest.mark.parametrize("n", range(10, 55, 5))
def test_generated_dense_grid_is_the_papers(n):
    assert gen.dense_grid(n).obstacles == grid(n, "dense").obstacles


def test_fill_unreachable_closes_pockets():
    walls = {(1, 0), (0, 1), (1, 2), (2, 1)}  # (1, 1) is walled in
    filled = gen.fill_unreachable(5, walls, (3, 3))
    assert (1, 1) in filled and (0, 0) in filled  # (0, 0) is cut off by (1, 0) and (0, 1)
    assert (3, 3) not in filled and (4, 4) not in filled


@pytest.mark.parametrize("seed", [0, 1, 2, 7])
def test_sparse_generation(seed):
    a = gen.sparse_grid(20, squares=6, max_size=4, seed=seed)
    b = gen.sparse_grid(20, squares=6, max_size=4, seed=seed)
    assert a == b  # reproducible from the seed
    assert a.start not in a.obstacles and a.obstacles
    free = set(a.free_cells())
    assert set(bfs_dist(a, a.start)) == free  # every free cell reachable from the start


# --------------------------------------------------------------------------- the policy


def test_policy_reaches_every_goal_along_shortest_paths(small_grids):
    for g in small_grids:
        policy = gen.shortest_path_policy(g)
        free = g.free_cells()
        for goal in free:
            dist = bfs_dist(g, goal)
            for cell in free:
                move = gen.ACTIONS[policy[cell[0], cell[1], goal[0], goal[1]]]
                if cell == goal:
                    assert move == "stay"
                    continue
                dx, dy = gen.MOVES[move]
                nxt = (cell[0] + dx, cell[1] + dy)
                assert 0 <= nxt[0] < g.n and 0 <= nxt[1] < g.n, (g.name, cell, goal, move)
                assert nxt not in g.obstacles
                assert dist[nxt] == dist[cell] - 1  # one step closer: the path has length dist[cell]
                # tie-break: no earlier move of TIE_ORDER is also one step closer
                for earlier in gen.TIE_ORDER[:gen.TIE_ORDER.index(move)]:
                    ex, ey = gen.MOVES[earlier]
                    assert dist.get((cell[0] + ex, cell[1] + ey)) != dist[cell] - 1


def test_following_the_policy_arrives(small_grids):
    for g in small_grids:
        policy = gen.shortest_path_policy(g)
        free = g.free_cells()
        for goal in free[:: max(1, len(free) // 12)]:
            dist = bfs_dist(g, goal)
            for cell in free:
                path = gen.follow(g, policy, cell, goal)
                assert path[-1] == goal and len(path) == dist[cell] + 1


def test_policy_stays_for_obstacles_and_at_the_goal():
    g = gen.dense_grid(10)
    policy = gen.shortest_path_policy(g)
    for (ox, oy) in g.obstacles:
        assert not policy[ox, oy].any()  # the drone on an obstacle: stay
        assert not policy[:, :, ox, oy].any()  # an obstacle as goal: stay
    for (x, y) in g.free_cells():
        assert policy[x, y, x, y] == 0


def test_detour_encoding_is_exact_and_compact(small_grids):
    more = [grid(15, "dense"), grid(15, "sparse")]
    for g in small_grids + more:
        policy = gen.shortest_path_policy(g)
        sets = gen.policy_sets(g, policy)
        assert (gen.decode(g, sets) == policy).all(), g.name
        full = gen.full_policy_sets(g, policy)
        assert (gen.decode(g, full, default="stay") == policy).all(), g.name
        assert sum(map(len, sets.values())) < sum(map(len, full.values()))


def test_cover_boxes_stay_inside_and_cover_all():
    rng = np.random.default_rng(5)
    mask = rng.random((6, 7, 5)) < 0.4
    boxes = gen.cover(mask, (2, 0, 1))
    hit = np.zeros_like(mask)
    for lo, hi in boxes:
        sl = tuple(slice(a, b + 1) for a, b in zip(lo, hi))
        assert mask[sl].all()
        hit[sl] = True
    assert (hit == mask).all()


# --------------------------------------------------------------------------- the reference semantics


def test_tick_speed_rules():
    g = gen.Grid("t", "sparse", 6, (0, 0), frozenset({(3, 0)}), "test")
    policy = gen.shortest_path_policy(g)
    s = gen.DroneState(0, 1, 0, 1)  # at the goal: a new goal (5, 1) is chosen
    s, info = gen.tick(g, policy, s, (5, 1))
    assert info.new_goal and info.move == "right" and info.speed == 2 and (s.x, s.y) == (2, 1)
    # (2, 1) -> right at speed 2 lands on (4, 1): free, so speed 2
    s, info = gen.tick(g, policy, s)
    assert (s.x, s.y) == (4, 1) and info.speed == 2
    # from (4, 1) right: 2 cells would clamp to (5, 1) = the goal, free
    s, info = gen.tick(g, policy, s)
    assert (s.x, s.y) == (5, 1)
    # collision: from (1, 0) going right 2 cells hits (3, 0)
    t, info = gen.tick(g, policy, gen.DroneState(1, 0, 2, 0, None))
    assert info.collision_unsafe and info.speed == 1 and (t.x, t.y) == (2, 0)
    t, info = gen.tick(g, policy, gen.DroneState(1, 0, 2, 0, None), collision=False)
    assert not info.collision_unsafe and (t.x, t.y) == (3, 0)  # crash
    # loop: a reversal drops the speed and resets the monitor
    t, info = gen.tick(g, policy, gen.DroneState(4, 4, 2, 4, "right"))
    assert info.move == "left" and info.loop_unsafe and info.speed == 1 and t.last is None


@pytest.mark.parametrize("g", [gen.dense_grid(7), gen.sparse_grid(8, squares=3, max_size=1, seed=4)],
                         ids=["dense7", "sparse8"])
def test_reference_verdicts(g):
    policy = gen.shortest_path_policy(g)
    both = gen.explore(g, policy)
    assert both.safety and both.liveness
    no_collision = gen.explore(g, policy, collision=False)
    assert not no_collision.safety
    assert (no_collision.crash[-1].x, no_collision.crash[-1].y) in g.obstacles
    no_loop = gen.explore(g, policy, loop=False)
    assert no_loop.safety and not no_loop.liveness
    cells = {(s.x, s.y) for s in no_loop.cycle}
    assert len(cells) == 2  # back and forth between two cells


# --------------------------------------------------------------------------- the .bt text


def test_generated_models_load(tmp_path):
    from btm_verify.dsl import load

    for g in [gen.dense_grid(7), gen.sparse_grid(8, squares=2, max_size=1, seed=1)]:
        path = gen.write_model(g, tmp_path)
        model = load(path)
        assert model.name == g.name
        assert set(model.specs) == {"safety", "liveness", "liveness_ctl", "drone_free"}
        assert [s.name for s in model.specs.values() if s.lemma] == ["drone_free"]
        assert set(model.monitors) == {"collision", "loop"}
        assert model.views["grid"]["obstacles"] == g.obstacles


@pytest.mark.parametrize("name", ["drone_10x10", "drone_10x10_dense", "drone_10x10_sparse"])
def test_checked_in_models_are_up_to_date(name):
    path = ROOT / "models" / f"{name}.bt"
    family = "sparse" if name.endswith("sparse") else "dense"
    assert path.read_text() == gen.render_model(grid(10, family), name)


def test_interpreter_agrees_with_the_reference():
    """The DSL model, run by btm_verify's interpreter, moves like gen_drone.tick."""
    import random

    from btm_verify.dsl import loads
    from btm_verify.interp import Interpreter
    from btm_verify.monitors.build import build_monitor

    g = gen.sparse_grid(8, squares=3, max_size=1, seed=4)
    policy = gen.shortest_path_policy(g)
    model = loads(gen.render_model(g), base_dir=ROOT / "models")  # it imports ../specs/drone.spec
    monitors = {n: build_monitor(d) for n, d in model.monitors.items()}
    it = Interpreter(model, monitors)
    domains = it.choice_domains()
    gx_choice = next(c for c in domains if "goal_x" in c)
    gy_choice = next(c for c in domains if "goal_y" in c)
    rng = random.Random(0)
    state = next(iter(it.initial_states()))
    ref = gen.initial_state(g)
    for _ in range(300):
        choice = (rng.randrange(g.n), rng.randrange(g.n))
        r = it.tick(state, {gx_choice: choice[0], gy_choice: choice[1]})
        ref, info = gen.tick(g, policy, ref, choice)
        state = r.next_state
        got = tuple(state[v] for v in ("x", "y", "goal_x", "goal_y"))
        assert got == (ref.x, ref.y, ref.goal_x, ref.goal_y)
        assert r.statuses["at_goal"] == ("success" if info.at_goal else "failure")
