#!/usr/bin/env python3
"""Generate the drone models of the FMAS 2024 experiment as .bt files.

    python scripts/gen_drone.py                      # the paper's 18 grids -> models/
    python scripts/gen_drone.py --only 10            # only the 10x10 grids
    python scripts/gen_drone.py --generate dense 12  # a new dense 12x12 grid
    python scripts/gen_drone.py --generate sparse 30 --seed 7 --squares 8 --max-size 4

The scenario (docs/drone-benchmarks.md, "The drone scenario"): a drone on an N x N grid flies
to a destination; on arrival (or when the destination is an obstacle) a new
destination is chosen nondeterministically, any cell of the grid. A controller
picks the move; the drone flies 2 cells unless the collision monitor says that
2 cells would hit an obstacle or the loop monitor sees a 180-degree turn, then
it flies 1 cell.

The controller stands in for the paper's neural network: one step along a
shortest path (breadth-first search over the free cells with networkx), and
among equally short moves the first of `left, right, down, up` (TIE_ORDER).
Encoding (see `policy_sets`): the straight move toward the goal, horizontal
first (`toward`), is what that rule gives almost everywhere in open space, so
the model lists only the *detours*: the (x, y, goal_x, goal_y) boxes where the
shortest-path move differs from `toward`, merged into ranges.

This module is also the independent Python reference of the scenario (no
btm_verify import): `tick` executes one tick of the tree, `explore` searches
the whole state space and decides safety and liveness by itself, and
`reference_smv` writes a hand-written .smv of the same system (the baseline
the generated .smv is benchmarked against).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import networkx as nx
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GRID_DIR = Path(__file__).resolve().parent.parent / "models" / "grids"  # the paper's 18 grids
MODEL_DIR = ROOT / "models"

ACTIONS = ("stay", "left", "right", "down", "up")  # policy codes 0..4
MOVES = {"left": (-1, 0), "right": (1, 0), "down": (0, -1), "up": (0, 1)}
TIE_ORDER = ("left", "right", "down", "up")
REVERSE = {"left": "right", "right": "left", "down": "up", "up": "down"}

#: the paper's dense 5x5 tile (obstacle cells, x and y counted from the tile's
#: lower-left corner), repeated over the grid
DENSE_TILE = frozenset({(0, 1), (0, 3), (1, 1), (2, 4), (3, 0), (3, 3), (4, 1), (4, 3)})


# --------------------------------------------------------------------------- grids


@dataclass(frozen=True)
class Grid:
    """An N x N grid: cells (x, y) with 0 <= x, y < n; y grows upwards."""

    name: str  # e.g. drone_10x10_dense
    family: str  # 'dense' | 'sparse'
    n: int
    start: tuple
    obstacles: frozenset
    source: str  # where it came from (file or generator call)

    @property
    def hi(self) -> int:
        return self.n - 1

    def free_cells(self) -> list:
        return [(x, y) for x in range(self.n) for y in range(self.n) if (x, y) not in self.obstacles]

    def picture(self, marks: dict | None = None) -> str:
        marks = marks or {}
        rows = []
        for y in range(self.hi, -1, -1):
            rows.append("".join(marks.get((x, y), "#" if (x, y) in self.obstacles else ".")
                                for x in range(self.n)))
        return "\n".join(rows)


def squares_to_cells(n: int, squares) -> set:
    """The paper's encoding: square (x, y, size) covers [x-size, x] x [y-size, y]."""
    cells = set()
    for sx, sy, size in squares:
        for x in range(sx - size, sx + 1):
            for y in range(sy - size, sy + 1):
                if 0 <= x < n and 0 <= y < n:
                    cells.add((x, y))
    return cells


def fill_unreachable(n: int, obstacles, start) -> frozenset:
    """Obstacles plus every free cell the start cannot reach."""
    g = nx.grid_2d_graph(n, n)
    g.remove_nodes_from(obstacles)
    reach = nx.node_connected_component(g, tuple(start))
    return frozenset((x, y) for x in range(n) for y in range(n) if (x, y) not in reach)


def load_grid(path: Path) -> Grid:
    data = json.loads(Path(path).read_text())
    n = data["width"]
    if data.get("min", 0) != 0 or data.get("max", n - 1) != n - 1:
        raise SystemExit(f"{path}: expected cells 0..{n - 1}")
    start = tuple(data["start"])
    cells = {tuple(c) for c in data["obstacle_cells"]}
    squares = [(s["x"], s["y"], s["size"]) for s in data["obstacle_squares"]]
    if squares_to_cells(n, squares) != cells:
        raise SystemExit(f"{path}: obstacle_squares and obstacle_cells disagree")
    if start in cells:
        raise SystemExit(f"{path}: the start cell {start} is an obstacle")
    family = "dense" if data["family"].startswith("dense") else "sparse"
    return Grid(f"drone_{n}x{n}_{family}", family, n, start, fill_unreachable(n, cells, start),
                f"{Path(path).name} ({data['name']})")


def dense_grid(n: int) -> Grid:
    """The 5x5 tile repeated, plus the paper's band along the right edge
    (x = n-2 at y = 4 mod 5, x = n-1 at y = 0, 4 mod 5). For n a multiple of 5
    this is exactly the paper's dense grid of that size."""
    if n < 5:
        raise SystemExit("dense grids need n >= 5")
    cells = {(x, y) for x in range(n) for y in range(n) if (x % 5, y % 5) in DENSE_TILE}
    cells |= {(n - 2, y) for y in range(n) if y % 5 == 4}
    cells |= {(n - 1, y) for y in range(n) if y % 5 in (0, 4)}
    start = ((n - 1) // 2, (n - 1) // 2)
    cells.discard(start)
    return Grid(f"drone_{n}x{n}_dense", "dense", n, start, fill_unreachable(n, cells, start),
                f"gen_drone.py --generate dense {n}")


def sparse_grid(n: int, squares: int | None = None, max_size: int | None = None, seed: int = 0) -> Grid:
    """Random obstacle squares (the paper's encoding) from `seed`; a square that
    would cover the start cell is drawn again."""
    squares = max(1, n // 4) if squares is None else squares
    max_size = max(1, n // 7) if max_size is None else max_size
    rng = random.Random(seed)
    start = ((n - 1) // 2, (n - 1) // 2)
    chosen = []
    while len(chosen) < squares:
        sq = (rng.randrange(n), rng.randrange(n), rng.randint(0, max_size))
        if start not in squares_to_cells(n, [sq]):
            chosen.append(sq)
    cells = squares_to_cells(n, chosen)
    return Grid(f"drone_{n}x{n}_sparse", "sparse", n, start, fill_unreachable(n, cells, start),
                f"gen_drone.py --generate sparse {n} --squares {squares} --max-size {max_size} --seed {seed}")


# --------------------------------------------------------------------------- controller


def step(n: int, cell, move: str, speed: int = 1):
    """The cell after flying `speed` cells in direction `move`, clamped to the grid."""
    if move == "stay":
        return cell
    dx, dy = MOVES[move]
    return (min(max(cell[0] + speed * dx, 0), n - 1), min(max(cell[1] + speed * dy, 0), n - 1))


def toward(x: int, y: int, gx: int, gy: int) -> str:
    """The straight move toward the goal, horizontal first."""
    if gx < x:
        return "left"
    if gx > x:
        return "right"
    if gy < y:
        return "down"
    if gy > y:
        return "up"
    return "stay"


def shortest_path_policy(grid: Grid) -> np.ndarray:
    """policy[x, y, gx, gy] = index into ACTIONS.

    From a free cell to a free, reachable goal: the first move of TIE_ORDER
    that lowers the BFS distance to the goal by one. At the goal, from an
    obstacle cell, to an obstacle or an unreachable goal: stay (the paper's
    `no_action`)."""
    n = grid.n
    g = nx.grid_2d_graph(n, n)
    g.remove_nodes_from(grid.obstacles)
    policy = np.zeros((n, n, n, n), dtype=np.int8)
    codes = {m: ACTIONS.index(m) for m in TIE_ORDER}
    for goal in g.nodes:
        dist = nx.single_source_shortest_path_length(g, goal)
        gx, gy = goal
        for (x, y), d in dist.items():
            if d == 0:
                continue
            for m in TIE_ORDER:
                nxt = (x + MOVES[m][0], y + MOVES[m][1])
                if dist.get(nxt) == d - 1:
                    policy[x, y, gx, gy] = codes[m]
                    break
    return policy


def toward_table(n: int) -> np.ndarray:
    r = np.arange(n)
    x, y, gx, gy = np.meshgrid(r, r, r, r, indexing="ij")
    a = ACTIONS.index
    return np.where(gx < x, a("left"), np.where(gx > x, a("right"), np.where(
        gy < y, a("down"), np.where(gy > y, a("up"), a("stay"))))).astype(np.int8)


def cover(mask: np.ndarray, order=None) -> list:
    """Greedy cover of the True cells of a k-dimensional boolean array by boxes.

    Takes the uncovered cells in lexicographic order (dimensions in `order`),
    grows a box from each along every dimension in turn while the box stays
    inside the mask. Returns [(lo, hi)] with inclusive bounds, one tuple each."""
    k = mask.ndim
    order = list(range(k)) if order is None else list(order)
    todo = mask.copy()
    pts = np.argwhere(mask)
    if len(pts) == 0:
        return []
    pts = pts[np.lexsort([pts[:, d] for d in reversed(order)])]
    boxes = []
    for p in pts:
        if not todo[tuple(p)]:
            continue
        lo, hi = list(p), list(p)
        for d in order:
            while hi[d] + 1 < mask.shape[d]:
                sl = [slice(lo[i], hi[i] + 1) for i in range(k)]
                sl[d] = slice(hi[d] + 1, hi[d] + 2)
                if mask[tuple(sl)].all():
                    hi[d] += 1
                else:
                    break
        todo[tuple(slice(lo[i], hi[i] + 1) for i in range(k))] = False
        boxes.append((tuple(int(v) for v in lo), tuple(int(v) for v in hi)))
    return boxes


#: dimension order for growing the boxes: goal first, then the drone
BOX_ORDER = (2, 3, 0, 1)


def policy_sets(grid: Grid, policy: np.ndarray) -> dict:
    """move -> boxes over (x, y, goal_x, goal_y) where the policy takes `move`
    although `toward` says otherwise (drone and goal on free cells)."""
    free = np.ones((grid.n, grid.n), dtype=bool)
    for c in grid.obstacles:
        free[c] = False
    valid = free[:, :, None, None] & free[None, None, :, :]
    detour = valid & (policy != toward_table(grid.n))
    return {m: cover(detour & (policy == ACTIONS.index(m)), BOX_ORDER) for m in TIE_ORDER}


def full_policy_sets(grid: Grid, policy: np.ndarray) -> dict:
    """move -> boxes covering every (x, y, goal_x, goal_y) where the policy takes it."""
    return {m: cover(policy == ACTIONS.index(m), BOX_ORDER) for m in TIE_ORDER}


def decode(grid: Grid, sets: dict, default: str = "toward") -> np.ndarray:
    """Evaluate the encoded policy, exactly as the model's `policy` define reads
    (obstacle cell or goal: stay; a detour set: its move; else `toward`)."""
    n = grid.n
    out = toward_table(n) if default == "toward" else np.zeros((n,) * 4, dtype=np.int8)
    claimed = np.zeros((n,) * 4, dtype=bool)
    for m in TIE_ORDER:  # the model's case order
        hit = np.zeros((n,) * 4, dtype=bool)
        for lo, hi in sets[m]:
            hit[tuple(slice(a, b + 1) for a, b in zip(lo, hi))] = True
        out[hit & ~claimed] = ACTIONS.index(m)
        claimed |= hit
    for (x, y) in grid.obstacles:
        out[x, y, :, :] = 0
        out[:, :, x, y] = 0
    return out


# --------------------------------------------------------------------------- reference semantics


@dataclass(frozen=True)
class DroneState:
    """The persistent state between ticks. `last` is the loop monitor's memory:
    the move it last committed (None right after a reset or a `stay`)."""

    x: int
    y: int
    goal_x: int
    goal_y: int
    last: str | None = None


@dataclass(frozen=True)
class TickInfo:
    at_goal: bool  # success(at_goal) in this tick
    new_goal: bool  # new_goal ran
    move: str
    speed: int
    collision_unsafe: bool
    loop_unsafe: bool


def initial_state(grid: Grid) -> DroneState:
    return DroneState(grid.start[0], grid.start[1], grid.start[0], grid.start[1])


def tick(grid: Grid, policy: np.ndarray, s: DroneState, new_goal=(0, 0),
         collision: bool = True, loop: bool = True):
    """One tick of the tree, written out by hand:

        sequence { selector { sequence { not at_goal; not goal_blocked }; new_goal }
                   choose; guard; fly }

    `new_goal` is the environment's choice (used only if new_goal runs).
    Returns (next state, TickInfo)."""
    n, obs = grid.n, grid.obstacles
    at_goal = (s.x, s.y) == (s.goal_x, s.goal_y)
    blocked = (s.goal_x, s.goal_y) in obs
    gx, gy, renewed = s.goal_x, s.goal_y, False
    if at_goal or blocked:
        gx, gy, renewed = new_goal[0], new_goal[1], True
    move = ACTIONS[policy[s.x, s.y, gx, gy]]
    speed, last = 2, s.last
    col_unsafe = loop_unsafe = False
    if collision and step(n, (s.x, s.y), move, 2) in obs:  # test: the monitor stays put
        col_unsafe, speed = True, 1
    if loop:  # commit, reset on failure
        if last is not None and move == REVERSE[last]:
            loop_unsafe, speed, last = True, 1, None
        else:
            last = move if move != "stay" else None
    x, y = step(n, (s.x, s.y), move, speed)
    return DroneState(x, y, gx, gy, last), TickInfo(at_goal, renewed, move, speed, col_unsafe, loop_unsafe)


def follow(grid: Grid, policy: np.ndarray, cell, goal, limit: int | None = None) -> list:
    """The cells visited following the policy one cell per step until `goal` (or stay)."""
    limit = limit or grid.n * grid.n
    path = [tuple(cell)]
    while path[-1] != tuple(goal) and len(path) <= limit:
        move = ACTIONS[policy[path[-1][0], path[-1][1], goal[0], goal[1]]]
        if move == "stay":
            break
        path.append(step(grid.n, path[-1], move, 1))
    return path


@dataclass
class Exploration:
    states: int
    safety: bool
    crash: list | None  # a tick path to an obstacle (list of (state, goal choice))
    liveness: bool
    cycle: list | None  # states on a reachable cycle that never passes the liveness atom


def explore(grid: Grid, policy: np.ndarray, collision: bool = True, loop: bool = True,
            max_states: int = 3_000_000) -> Exploration:
    """Explicit-state search of the whole system, independent of the model checker.

    safety: no reachable state has the drone on an obstacle.
    liveness (G F (success(at_goal) or goal is an obstacle)): no reachable cycle
    of states all without the atom (the atom depends only on the state)."""
    n, obs = grid.n, grid.obstacles
    cells = [(x, y) for x in range(n) for y in range(n)]
    init = initial_state(grid)
    parent = {init: None}
    succ: dict = {}
    queue = deque([init])
    crash_state = None
    while queue:
        s = queue.popleft()
        if (s.x, s.y) in obs and crash_state is None:
            crash_state = s
        renew = (s.x, s.y) == (s.goal_x, s.goal_y) or (s.goal_x, s.goal_y) in obs
        nexts = set()
        for choice in (cells if renew else [(0, 0)]):
            t, _ = tick(grid, policy, s, choice, collision, loop)
            nexts.add(t)
            if t not in parent:
                parent[t] = (s, choice)
                queue.append(t)
                if len(parent) > max_states:
                    raise RuntimeError(f"more than {max_states} states")
        succ[s] = nexts
    crash = None
    if crash_state is not None:
        crash, s = [], crash_state
        while parent[s] is not None:
            crash.append(s)
            s = parent[s][0]
        crash.append(s)
        crash.reverse()

    def atom(s):
        return (s.x, s.y) == (s.goal_x, s.goal_y) or (s.goal_x, s.goal_y) in obs

    sub = nx.DiGraph()
    for s, ts in succ.items():
        if not atom(s):
            sub.add_node(s)
            sub.add_edges_from((s, t) for t in ts if not atom(t))
    cycle = None
    for comp in nx.strongly_connected_components(sub):
        if len(comp) > 1 or any(sub.has_edge(v, v) for v in comp):
            cycle = nx.find_cycle(sub.subgraph(comp))
            cycle = [u for u, _ in cycle]
            break
    return Exploration(len(succ), crash is None, crash, cycle is None, cycle)


# --------------------------------------------------------------------------- the .bt text


def fmt_range(lo: int, hi: int) -> str:
    return str(lo) if lo == hi else f"{lo}..{hi}"


def fmt_box(lo, hi) -> str:
    return "(" + ", ".join(fmt_range(a, b) for a, b in zip(lo, hi)) + ")"


def fmt_set(boxes, per_line: int = 6, indent: str = "  ") -> str:
    if not boxes:
        return "{}"
    items = [fmt_box(lo, hi) for lo, hi in boxes]
    if len(items) <= per_line:
        return "{" + ", ".join(items) + "}"
    lines = [indent + ", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
    return "{\n" + ",\n".join(lines) + "\n}"


def obstacle_boxes(grid: Grid) -> list:
    mask = np.zeros((grid.n, grid.n), dtype=bool)
    for c in grid.obstacles:
        mask[c] = True
    return cover(mask, (0, 1))


SPEC_FILE = ROOT / "specs" / "drone.spec"
SPECS_FROM_MODELS = "../specs/drone.spec"  # SPEC_FILE as seen from models/


def specs_import(out_dir: Path) -> str:
    """How a model written to `out_dir` names SPEC_FILE: relative inside the
    repository, absolute elsewhere (e.g. a temporary folder)."""
    out = Path(out_dir).resolve()
    return os.path.relpath(SPEC_FILE, out) if out.is_relative_to(ROOT) else str(SPEC_FILE)


def render_model(grid: Grid, name: str | None = None, policy: np.ndarray | None = None,
                 encoding: str = "detour", specs: str | None = SPECS_FROM_MODELS) -> str:
    """The .bt text for `grid`. encoding: 'detour' (toward + detour sets) or
    'full' (a set per move, no default but stay). `specs`: the path the model
    imports specs/drone.spec by (relative to the model's folder); None writes
    the three specs into the model itself."""
    name = name or grid.name
    policy = shortest_path_policy(grid) if policy is None else policy
    sets = policy_sets(grid, policy) if encoding == "detour" else full_policy_sets(grid, policy)
    n, hi = grid.n, grid.hi
    sx, sy = grid.start
    words = {"left": "LEFT", "right": "RIGHT", "down": "DOWN", "up": "UP"}
    out = []
    w = out.append
    w(f"# A drone on the {grid.family} {n}x{n} grid: {grid.source}.")
    w("# Generated by scripts/gen_drone.py; edit the generator, not this file.")
    w("#")
    w(f"# {len(grid.obstacles)} obstacle cells (#), start S; y grows upwards:")
    for line in grid.picture({grid.start: "S"}).splitlines():
        w(f"#   {line}")
    w("")
    w(f"model {name}")
    w("")
    w("const LO = 0")
    w(f"const HI = {hi}")
    w(f"const OBSTACLES = {fmt_set(obstacle_boxes(grid), per_line=8)}")
    w("enum Move { left, right, up, down, stay }")
    w("")
    w("blackboard {")
    w(f"  x: LO..HI = {sx}          y: LO..HI = {sy}")
    w(f"  goal_x: LO..HI = {sx}     goal_y: LO..HI = {sy}")
    w("  move: Move = stay      speed: 1..2 = 1")
    w("  collision_verdict: Verdict = unknown")
    w("  loop_verdict: Verdict = unknown")
    w("}")
    w("define dx = case move { left: -1, right: 1, else: 0 }")
    w("define dy = case move { down: -1, up: 1, else: 0 }")
    w("")
    w("# The controller, standing in for the paper's neural network: one step along a")
    w("# shortest path to the goal (breadth-first search over the free cells; among")
    w("# equally short moves the first of left, right, down, up).")
    if encoding == "detour":
        w("# In open space that is the straight move toward the goal, horizontal first;")
        w("# the sets list the (x, y, goal_x, goal_y) where a shortest path needs another move.")
        w("define toward = case { goal_x < x: left, goal_x > x: right, goal_y < y: down, goal_y > y: up, else: stay }")
        prefix = "DETOUR"
    else:
        w("# The sets list every (x, y, goal_x, goal_y) where the controller takes each move.")
        prefix = "FLY"
    for m in TIE_ORDER:
        w(f"const {prefix}_{words[m]} = {fmt_set(sets[m], per_line=5)}")
    w("define policy = case {")
    w("  (x, y) in OBSTACLES or (goal_x, goal_y) in OBSTACLES: stay,")
    for m in TIE_ORDER:
        w(f"  (x, y, goal_x, goal_y) in {prefix}_{words[m]}: {m},")
    w("  else: toward" if encoding == "detour" else "  else: stay")
    w("}")
    w("")
    w("monitor collision = ltl G not ((clamp(x + 2*dx, LO, HI), clamp(y + 2*dy, LO, HI)) in OBSTACLES)")
    w("monitor loop = ltl G ((move == left -> X move != right) and (move == right -> X move != left)")
    w("                      and (move == up -> X move != down) and (move == down -> X move != up))")
    w("")
    w("check at_goal = x == goal_x and y == goal_y")
    w("check goal_blocked = (goal_x, goal_y) in OBSTACLES")
    w("action new_goal { goal_x := any LO..HI; goal_y := any LO..HI; return success }")
    w("action choose   { move := policy; return success }")
    w("action guard {")
    w("  speed := 2")
    w("  collision_verdict := test collision")
    w("  if collision_verdict == unsafe { speed := 1 }")
    w("  loop_verdict := commit loop reset_on_failure")
    w("  if loop_verdict == unsafe { speed := 1 }")
    w("  return success")
    w("}")
    w("action fly { x := clamp(x + speed*dx, LO, HI); y := clamp(y + speed*dy, LO, HI); return success }")
    w("")
    w("# keep the goal while not there and not blocked, else pick a new one; then steer, guard, fly")
    w("tree sequence {")
    w("  selector { sequence { not at_goal; not goal_blocked }; new_goal }")
    w("  choose; guard; fly")
    w("}")
    w("")
    if specs is not None:
        w("# the drone specs safety, liveness (LTL) and liveness_ctl, shared by every drone model")
        w(f'import specs "{specs}"')
    else:
        w("spec safety   = invariant not ((x, y) in OBSTACLES)")
        w("spec liveness = ltl G F (success(at_goal) or (goal_x, goal_y) in OBSTACLES)")
        w("# the same property in CTL (A G F p = AG AF p for a condition p); NuSMV checks it about 10x faster")
        w("spec liveness_ctl = ctl AG AF (success(at_goal) or (goal_x, goal_y) in OBSTACLES)")
    w("")
    for line in LEMMAS:
        w(line)
    w("")
    w(f"view grid {{ width = {n} height = {n} x = x y = y goal_x = goal_x goal_y = goal_y obstacles = OBSTACLES }}")
    return "\n".join(out) + "\n"


#: The facts a proof of safety needs, as lemmas (docs/language.md "Lemmas"): proved
#: first (by k-induction on ABC, `--method kind`/auto: 1-inductive), then assumed by
#: every spec. The goal needs no lemma of its own: the selector replaces a goal that
#: is an obstacle (or reached) before `choose` reads it, and the policy stays put
#: for an obstacle goal, so every move the policy makes ends on a free cell.
LEMMAS = (
    "# Lemma: the drone is on a free cell (every cell not in OBSTACLES is reachable from",
    "# the start). 1-inductive: from a free cell the policy steps to a free cell (a",
    "# shortest path over the free cells, or stay), and a 2-cell flight happens only when",
    "# the collision monitor found its landing cell free.",
    "lemma drone_free = not ((x, y) in OBSTACLES)",
)


# --------------------------------------------------------------------------- hand-written .smv (baseline)


def _smv_box(lo, hi, names) -> str:
    parts = []
    for v, a, b in zip(names, lo, hi):
        parts.append(f"{v} = {a}" if a == b else f"{v} in {a}..{b}")
    return " & ".join(parts)


def _smv_set(boxes, names) -> str:
    if not boxes:
        return "FALSE"
    return " | ".join(f"({_smv_box(lo, hi, names)})" for lo, hi in boxes)


def reference_smv(grid: Grid, policy: np.ndarray | None = None, collision: bool = True,
                  loop: bool = True, policy_as: str = "define", encoding: str = "detour",
                  choice_as: str = "ivar", liveness_as: str = "ltl", renew_at: str = "start") -> str:
    """A hand-written NuSMV model of the same system: state = position, goal and
    the loop monitor's last move; the new goal is an input variable
    (choice_as='ivar') or a free state variable ('var'); the policy is a DEFINE
    (policy_as='define') or one variable constrained by INVAR ('invar', only
    with choice_as='var': NuSMV forbids inputs in INVAR); liveness is checked
    as LTL `G F p` or as the equivalent CTL `AG AF p` (liveness_as='ctl').
    renew_at='end' models the tree with the new-goal selector last in the
    tick (decide, guard, fly, then renew the goal): the same sequence of moves,
    with the policy reading only state variables.
    One step = one tick; the specs mean the same as the .bt model's."""
    policy = shortest_path_policy(grid) if policy is None else policy
    sets = policy_sets(grid, policy) if encoding == "detour" else full_policy_sets(grid, policy)
    hi = grid.hi
    sx, sy = grid.start
    obs_xy = _smv_set(obstacle_boxes(grid), ("x", "y"))
    obs_goal = _smv_set(obstacle_boxes(grid), ("goal_x", "goal_y"))
    obs_g1 = _smv_set(obstacle_boxes(grid), ("g1x", "g1y"))
    names = ("x", "y", "g1x", "g1y")
    cases = [f"    ({_smv_set(obstacle_boxes(grid), ('x', 'y'))}) | ({obs_g1}) : stay;"]
    for m in TIE_ORDER:
        if sets[m]:
            cases.append(f"    {_smv_set(sets[m], names)} : {m};")
    if encoding == "detour":
        cases += ["    g1x < x : left;", "    g1x > x : right;", "    g1y < y : down;", "    g1y > y : up;"]
    cases.append("    TRUE : stay;")
    policy_expr = "case\n" + "\n".join(cases) + "\n  esac"
    L = []
    w = L.append
    w("MODULE main")
    if policy_as == "invar" and choice_as == "ivar":
        raise ValueError("NuSMV forbids input variables in INVAR")
    w("VAR")
    w(f"  x : 0..{hi};  y : 0..{hi};  goal_x : 0..{hi};  goal_y : 0..{hi};")
    w("  last : {none, stay, left, right, down, up};")
    w("IVAR" if choice_as == "ivar" else "VAR")
    w(f"  ng_x : 0..{hi};  ng_y : 0..{hi};")
    if policy_as == "invar":
        w("  act : {stay, left, right, down, up};")
    w("DEFINE")
    w("  at_goal := x = goal_x & y = goal_y;")
    w(f"  blocked := {obs_goal};")
    w("  renew := at_goal | blocked;")
    if renew_at == "start":
        w("  g1x := renew ? ng_x : goal_x;")
        w("  g1y := renew ? ng_y : goal_y;")
    else:  # the policy reads the goal of the previous tick
        w("  g1x := goal_x;")
        w("  g1y := goal_y;")
    if policy_as == "define":
        w(f"  act := {policy_expr};")
    w("  dx := case act = left : -1; act = right : 1; TRUE : 0; esac;")
    w("  dy := case act = down : -1; act = up : 1; TRUE : 0; esac;")
    w(f"  x2 := x + 2 * dx < 0 ? 0 : (x + 2 * dx > {hi} ? {hi} : x + 2 * dx);")
    w(f"  y2 := y + 2 * dy < 0 ? 0 : (y + 2 * dy > {hi} ? {hi} : y + 2 * dy);")
    col = _smv_set(obstacle_boxes(grid), ("x2", "y2"))
    w(f"  col_unsafe := {'(' + col + ')' if collision else 'FALSE'};")
    rev = "(last = left & act = right) | (last = right & act = left) | (last = up & act = down) | (last = down & act = up)"
    w(f"  loop_unsafe := {'(' + rev + ')' if loop else 'FALSE'};")
    w("  speed := col_unsafe | loop_unsafe ? 1 : 2;")
    w(f"  nx := x + speed * dx < 0 ? 0 : (x + speed * dx > {hi} ? {hi} : x + speed * dx);")
    w(f"  ny := y + speed * dy < 0 ? 0 : (y + speed * dy > {hi} ? {hi} : y + speed * dy);")
    w("  arrived := nx = goal_x & ny = goal_y;")
    live = "at_goal" if renew_at == "start" else "arrived"
    if policy_as == "invar":
        w(f"INVAR act = {policy_expr}")
    w("ASSIGN")
    w(f"  init(x) := {sx};  init(y) := {sy};  init(goal_x) := {sx};  init(goal_y) := {sy};")
    w("  init(last) := none;")
    if renew_at == "start":
        w("  next(x) := nx;  next(y) := ny;  next(goal_x) := g1x;  next(goal_y) := g1y;")
    else:
        w("  next(x) := nx;  next(y) := ny;")
        w("  next(goal_x) := arrived | blocked ? ng_x : goal_x;")
        w("  next(goal_y) := arrived | blocked ? ng_y : goal_y;")
    if loop:
        w("  next(last) := loop_unsafe ? none : (act = stay ? none : act);")
    else:
        w("  next(last) := none;")
    w(f"INVARSPEC NAME safety := !({obs_xy})")
    if liveness_as == "ltl":
        w(f"LTLSPEC NAME liveness := G F ({live} | ({obs_goal}))")
    else:
        w(f"CTLSPEC NAME liveness := AG AF ({live} | ({obs_goal}))")
    return "\n".join(L) + "\n"


# --------------------------------------------------------------------------- command line


def paper_grids(only: list[int] | None = None, folder: Path = GRID_DIR) -> list[Grid]:
    grids = [load_grid(p) for p in sorted(Path(folder).glob("*.json"))]
    grids.sort(key=lambda g: (g.n, g.family))
    return [g for g in grids if not only or g.n in only]


def write_model(grid: Grid, out_dir: Path, name: str | None = None, encoding: str = "detour") -> Path:
    name = name or grid.name
    path = out_dir / f"{name}.bt"
    path.write_text(render_model(grid, name, encoding=encoding, specs=specs_import(out_dir)))
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", type=Path, default=GRID_DIR, help="folder of the paper's grid JSON files")
    ap.add_argument("--out", type=Path, default=MODEL_DIR, help="where the .bt files go (default models/)")
    ap.add_argument("--only", type=int, action="append", metavar="N", help="only the N x N grids (repeatable)")
    ap.add_argument("--generate", nargs=2, metavar=("FAMILY", "N"), help="a new grid: dense|sparse and its size")
    ap.add_argument("--seed", type=int, default=0, help="random seed for --generate sparse")
    ap.add_argument("--squares", type=int, help="number of obstacle squares for --generate sparse (default N//4)")
    ap.add_argument("--max-size", type=int, help="largest square size for --generate sparse (default N//7)")
    ap.add_argument("--name", help="model name for --generate (default drone_NxN_FAMILY)")
    ap.add_argument("--encoding", choices=["detour", "full"], default="detour", help="policy encoding")
    ap.add_argument("--smv", action="store_true", help="also write the hand-written baseline .smv next to each model")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.generate:
        family, n = args.generate[0], int(args.generate[1])
        if family == "dense":
            grids = [dense_grid(n)]
        elif family == "sparse":
            grids = [sparse_grid(n, args.squares, args.max_size, args.seed)]
        else:
            ap.error("FAMILY must be dense or sparse")
    else:
        grids = paper_grids(args.only, args.grids)
    for grid in grids:
        name = args.name if args.generate and args.name else grid.name
        path = write_model(grid, args.out, name, args.encoding)
        print(f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}: {grid.n}x{grid.n} "
              f"{grid.family}, {len(grid.obstacles)} obstacles, {path.stat().st_size / 1024:.0f} KB")
        if grid.n == 10 and grid.family == "dense" and not args.generate:
            alias = write_model(grid, args.out, "drone_10x10", args.encoding)
            print(f"{alias.relative_to(ROOT) if alias.is_relative_to(ROOT) else alias}: the same dense 10x10 model")
        if args.smv:
            (args.out / f"{name}.ref.smv").write_text(reference_smv(grid))
    return 0


if __name__ == "__main__":
    sys.exit(main())
