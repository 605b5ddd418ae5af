"""Compact terminal rendering and JSON of interpreter ticks (used by `simulate`).

The counterexample renderer of `traces/` is separate on purpose: this one
shows what the interpreter did, that one what the engine's trace says.
"""
from __future__ import annotations

from rich.console import Console
from rich.text import Text

from ..dsl import model as m
from ..semantics import Status, Verdict
from .events import Choice, MonitorStep, NodeEnter, NodeExit, Returned, Skipped, TickResult, Write

STATUS_STYLE = {Status.SUCCESS: "green", Status.FAILURE: "red", Status.RUNNING: "yellow", Status.SKIPPED: "cyan"}
STATUS_MARK = {Status.SUCCESS: "✓", Status.FAILURE: "✗", Status.RUNNING: "…", Status.SKIPPED: "↷"}
VERDICT_STYLE = {Verdict.SAFE: "green", Verdict.UNSAFE: "bold red", Verdict.UNKNOWN: "dim"}


def fmt_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, frozenset):
        return "{" + ", ".join(sorted(map(str, v))) + "}"
    if isinstance(v, tuple):
        return "(" + ", ".join(fmt_value(x) for x in v) + ")"
    return str(v)


def tick_lines(model: m.Model, result: TickResult, indent: int = 2) -> list[Text]:
    """One Text per line: the ticked nodes as a tree, writes and monitor steps under them."""
    lines: list[Text] = []
    open_at: dict[str, int] = {}
    depth_of: dict[str, int] = {}
    pending_choice: dict[str, object] = {}
    env_header = False

    def stmt_depth(node):
        return depth_of.get(node, -1) + 1 if node is not None else 1

    for e in result.events:
        if isinstance(e, Skipped):
            lines.append(Text(" " * indent + "prerequisite false: tree not ticked", style="dim"))
        elif isinstance(e, NodeEnter):
            node = model.node(e.node)
            t = Text(" " * (indent + 2 * e.depth))
            t.append(node.name, style="bold")
            if node.name != node.kind and not node.name.startswith(node.kind):
                t.append(f" {node.kind}", style="dim")
            depth_of[e.node] = e.depth
            open_at[e.node] = len(lines)
            lines.append(t)
        elif isinstance(e, NodeExit):
            t = lines[open_at.pop(e.node)]
            t.append(f"  {STATUS_MARK[e.status]} {e.status}", style=STATUS_STYLE[e.status])
        elif isinstance(e, (Write, MonitorStep, Choice)) and e.node is None and not env_header:
            env_header = True
            lines.append(Text(" " * indent + "environment", style="bold magenta"))
        if isinstance(e, Choice):
            pending_choice[e.stmt] = e.value
        elif isinstance(e, Write):
            t = Text(" " * (indent + 2 * stmt_depth(e.node)))
            t.append(f"{e.var}: ", style="cyan")
            if e.old == e.new:
                t.append(fmt_value(e.new), style="dim")
                t.append(" (unchanged)", style="dim")
            else:
                t.append(f"{fmt_value(e.old)} → ")
                t.append(fmt_value(e.new), style="bold")
            if e.stmt in pending_choice:
                pending_choice.pop(e.stmt)
                t.append("  (any)", style="magenta")
            lines.append(t)
        elif isinstance(e, MonitorStep):
            t = Text(" " * (indent + 2 * stmt_depth(e.node)))
            t.append(f"{e.mode} {e.monitor}", style="blue")
            atoms = " ".join(f"{p}={'1' if v else '0'}" for p, v in e.valuation)
            t.append(f" [{atoms}] {fmt_value(e.before)} → {fmt_value(e.after)} ", style="dim")
            t.append(e.verdict, style=VERDICT_STYLE.get(e.verdict, ""))
            if e.mode == "commit" and e.kept != e.after:
                t.append(f" (reset to {fmt_value(e.kept)})", style="dim")
            lines.append(t)
        elif isinstance(e, Returned):
            pass  # the action's line shows its status
    return lines


def print_tick(console: Console, model: m.Model, index: int, result: TickResult,
               violations=(), unsafe=0):
    head = Text(f"tick {index}", style="bold underline")
    if result.choices:
        head.append("  " + ", ".join(f"{k}={fmt_value(v)}" for k, v in sorted(result.choices.items())),
                    style="magenta")
    if unsafe:
        head.append(f"  monitor unsafe ×{unsafe}", style="bold red")
    for name in violations:
        head.append(f"  violates {name}", style="bold red reverse")
    console.print(head)
    for line in tick_lines(model, result):
        console.print(line)


def json_value(v):
    if isinstance(v, frozenset):
        return sorted(json_value(x) for x in v)
    if isinstance(v, tuple):
        return [json_value(x) for x in v]
    return v


def event_json(e) -> dict:
    d = {"event": type(e).__name__}
    for k, v in getattr(e, "__dict__", {}).items():
        d[k] = json_value(v)
    return d


def state_json(state) -> dict:
    return {
        "vars": {k: json_value(v) for k, v in state.vars},
        "memory": {k: json_value(v) for k, v in state.memory},
        "monitors": {k: json_value(v) for k, v in state.monitors},
    }


def tick_json(index: int, state, result: TickResult) -> dict:
    return {
        "tick": index,
        "state": state_json(state),
        "choices": {k: json_value(v) for k, v in result.choices.items()},
        "ticked": result.ticked,
        "statuses": {k: v for k, v in result.statuses.items() if v is not None},
        "events": [event_json(e) for e in result.events],
    }
