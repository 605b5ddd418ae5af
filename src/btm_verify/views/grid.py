"""The grid view: a drone's trace drawn on its grid.

Declared in a model as

    view grid { width = 10 height = 10 x = x y = y goal_x = goal_x goal_y = goal_y
                obstacles = OBSTACLES }

`x`, `y` (and optionally `goal_x`, `goal_y`) name the variables holding the
position and the destination; `obstacles` is a set of (x, y) cells. y grows
upwards (row 0 is printed last). Each cell is two characters wide:

    ██  obstacle          ·   free cell          S   the start (first state)
    •   a cell the drone was in (its tick's last digit with each_tick=False)
    D   where the drone is at the end       ✗   the drone on an obstacle (crash)
    G   the destination at the end          g   an earlier destination
    ↺   a cell of the loop of a lasso (with loop_start)

`render(config, states)` returns one picture of the whole path; with
``each_tick=True`` (the default for short traces on small grids) one picture
per state, "the path up to tick k", side by side.
"""
from __future__ import annotations

from rich.columns import Columns
from rich.console import Group
from rich.panel import Panel
from rich.text import Text

OBSTACLE = ("██", "grey50")
FREE = ("· ", "grey35")
START = ("S ", "bold blue")
PATH = ("• ", "cyan")
LOOP = ("↺ ", "magenta")
DRONE = ("D ", "bold yellow")
CRASH = ("✗ ", "bold white on red")
GOAL = ("G ", "bold green")
OLD_GOAL = ("g ", "green")

AUTO_FRAMES_MAX_STATES = 8
AUTO_FRAMES_MAX_WIDTH = 16


def _name(v):
    """A config value that names a variable: a model `Var`, or a plain string."""
    return getattr(v, "name", v)


def _int(v, key):
    v = getattr(v, "value", v)
    if not isinstance(v, int) or isinstance(v, bool) or v <= 0:
        raise ValueError(f"grid view: '{key}' must be a positive integer, got {v!r}")
    return v


def _cells(v) -> frozenset:
    v = getattr(v, "value", v)
    if v is None:
        return frozenset()
    return frozenset(tuple(c) for c in v)


class GridView:
    """The settings of one `view grid` block, resolved."""

    def __init__(self, config: dict):
        missing = [k for k in ("width", "height", "x", "y") if k not in config]
        if missing:
            raise ValueError(f"grid view: missing {', '.join(missing)}")
        self.width = _int(config["width"], "width")
        self.height = _int(config["height"], "height")
        self.x, self.y = _name(config["x"]), _name(config["y"])
        self.goal_x = _name(config.get("goal_x")) if config.get("goal_x") is not None else None
        self.goal_y = _name(config.get("goal_y")) if config.get("goal_y") is not None else None
        self.obstacles = _cells(config.get("obstacles"))

    def position(self, state: dict):
        x, y = state.get(self.x), state.get(self.y)
        return (x, y) if isinstance(x, int) and isinstance(y, int) else None

    def goal(self, state: dict):
        if self.goal_x is None or self.goal_y is None:
            return None
        x, y = state.get(self.goal_x), state.get(self.goal_y)
        return (x, y) if isinstance(x, int) and isinstance(y, int) else None

    def marks(self, states: list[dict], loop_start: int | None = None) -> dict:
        """cell -> (symbol, style) for the states given (the path so far)."""
        marks: dict = {}
        path = [self.position(s) for s in states]
        goals = [self.goal(s) for s in states]
        for i, p in enumerate(path):
            if p is not None:
                looping = loop_start is not None and i >= loop_start
                marks[p] = LOOP if looping else PATH
        for g in goals[:-1]:
            if g is not None:
                marks[g] = OLD_GOAL
        if path and path[0] is not None:
            marks[path[0]] = START
        if goals and goals[-1] is not None:
            marks[goals[-1]] = GOAL
        if path and path[-1] is not None:
            marks[path[-1]] = CRASH if path[-1] in self.obstacles else DRONE
        return marks

    def picture(self, states: list[dict], loop_start: int | None = None, axes: bool = True) -> Text:
        marks = self.marks(states, loop_start)
        label = len(str(self.height - 1))
        text = Text()
        for y in range(self.height - 1, -1, -1):
            if axes:
                text.append(f"{y:>{label}} ", style="dim")
            for x in range(self.width):
                if (x, y) in marks:
                    sym, style = marks[(x, y)]
                elif (x, y) in self.obstacles:
                    sym, style = OBSTACLE
                else:
                    sym, style = FREE
                text.append(sym, style=style)
            if y > 0 or axes:
                text.append("\n")
        if axes:
            text.append(" " * (label + 1) + "".join(f"{x % 10} " for x in range(self.width)), style="dim")
        return text

    def caption(self, states: list[dict]) -> str:
        if not states:
            return "no states"
        pos, goal = self.position(states[-1]), self.goal(states[-1])
        words = []
        if pos is not None:
            words.append(f"drone at {pos}")
            if pos in self.obstacles:
                words.append("ON AN OBSTACLE")
        if goal is not None:
            words.append(f"destination {goal}" + (" (an obstacle)" if goal in self.obstacles else ""))
        return ", ".join(words)


LEGEND = Text.assemble(
    ("legend: ", "dim"), OBSTACLE, (" obstacle  ", "dim"), START, ("start  ", "dim"), PATH,
    ("path  ", "dim"), LOOP, ("loop  ", "dim"), DRONE, ("drone  ", "dim"), CRASH, ("crash  ", "dim"),
    GOAL, ("destination  ", "dim"), OLD_GOAL, ("earlier destination", "dim"))


def render(config: dict, states: list[dict], *, loop_start: int | None = None,
           each_tick: bool | None = None, **_ignored):
    """A rich renderable: the grid with the path of `states` (see module doc)."""
    view = GridView(config)
    if not states:
        return None
    if each_tick is None:
        each_tick = len(states) <= AUTO_FRAMES_MAX_STATES and view.width <= AUTO_FRAMES_MAX_WIDTH
    if each_tick and len(states) > 1:
        frames = []
        for k in range(1, len(states) + 1):
            title = f"tick {k - 1}" if k < len(states) else "end"
            frames.append(Panel(view.picture(states[:k], loop_start, axes=False), title=title,
                                expand=False, padding=(0, 0), width=max(2 * view.width + 2, len(title) + 6)))
        body = Columns(frames, padding=(0, 1))
    else:
        body = view.picture(states, loop_start)
    return Group(Text(f"grid {view.width}x{view.height}: {view.caption(states)}", style="bold"),
                 body, LEGEND)


def to_text(renderable, width: int = 200) -> str:
    """Plain text of a renderable (for tests and logs)."""
    from rich.console import Console

    console = Console(width=width, record=True, color_system=None, file=_Null())
    console.print(renderable)
    return console.export_text()


class _Null:
    def write(self, _):
        return 0

    def flush(self):
        pass
