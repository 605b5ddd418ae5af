"""Terminal rendering of tick traces (rich).

Layout per tick: a header with the tick number (and the loop marker), the
choices made in the tick, then the nodes that ran, indented as in the tree and
coloured by status; under each action its blackboard writes (old → new) and
monitor steps. The first tick also lists the full initial state.
"""
from __future__ import annotations

from rich.console import Group
from rich.text import Text

from ..semantics import Status, Verdict
from .ticktrace import Tick, TickTrace, Write

STATUS_STYLE = {Status.SUCCESS: ("✓", "green"), Status.FAILURE: ("✗", "red"), Status.RUNNING: ("…", "yellow"),
                Status.SKIPPED: ("↷", "cyan")}
VERDICT_STYLE = {Verdict.SAFE: "green", Verdict.UNSAFE: "bold red", Verdict.UNKNOWN: "cyan"}


def fmt(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):  # a subset monitor's state set, from JSON
        return "{" + ", ".join(map(str, value)) + "}"
    if isinstance(value, (set, frozenset, tuple)):
        return "{" + ", ".join(sorted(map(str, value))) + "}"
    return str(value)


def assignments(values: dict) -> str:
    return "  ".join(f"{k}={fmt(v)}" for k, v in values.items())


def header(trace: TickTrace) -> Text:
    text = Text()
    text.append(f"spec {trace.spec}", style="bold")
    text.append(f" ({trace.kind}) ")
    text.append(trace.verdict.upper(), style="bold red" if trace.verdict == "violated" else "bold green")
    n = len(trace.ticks)
    shape = f"lasso: ticks {trace.loop_start}..{n - 1} repeat forever" if trace.loop_start is not None else "finite path"
    text.append(f"  counterexample of {n} tick{'s' if n != 1 else ''}, {shape}")
    if trace.without_monitors:
        text.append(f"  [without monitor {', '.join(trace.without_monitors)}]", style="magenta")
    if trace.confirmed:
        text.append("\n  confirmed: the interpreter replayed every tick to the same states", style="dim")
    if trace.note:
        text.append(f"\n  {trace.note}", style="dim")
    return text


def step_text(step) -> Text:
    """One blackboard write (`var: old → new`) or monitor step (`commit M → verdict`)."""
    if isinstance(step, Write):
        return Text(f"{step.var}: {fmt(step.old)} → {fmt(step.new)}")
    text = Text(f"{step.mode} {step.monitor} → ")
    text.append(step.verdict, style=VERDICT_STYLE.get(step.verdict, "white"))
    if step.mode == "commit":
        text.append(f"   state {fmt(step.before)} → {fmt(step.after)}", style="dim")
    else:
        text.append("   (not advanced)", style="dim")
    return text


def render_tick(tick: Tick, loop_start: int | None) -> Text:
    text = Text()
    text.append(f"tick {tick.index}", style="bold")
    if loop_start == tick.index:
        text.append("   ↺ loop starts here", style="magenta")
    if tick.choices:
        text.append("   choices: ", style="dim")
        text.append(assignments(tick.choices))
    text.append("\n")
    if tick.index == 0:
        text.append("  state: ", style="dim")
        text.append(assignments(tick.state) + "\n")
    if not tick.ticked:
        text.append("  (prerequisite false: the tree is not ticked)\n", style="dim")
    writes_by_node: dict = {}
    for w in tick.writes:
        writes_by_node.setdefault((w.node, w.run), []).append(w)
    monitors_by_node: dict[str, list] = {}
    for m in tick.monitors:
        monitors_by_node.setdefault(m.node, []).append(m)
    for run in tick.nodes:
        symbol, style = STATUS_STYLE.get(run.status, ("?", "white"))
        pad = "  " * (run.depth + 1)
        text.append(f"{pad}{symbol} ", style=style)
        text.append(run.name, style=style)
        text.append(f"  {run.kind}", style="dim")
        if run.name != run.id:
            text.append(f" [{run.id}]", style="dim")
        if run.run:
            text.append(f"  again in this tick ({run.run[1:].replace('@', ', ')})", style="dim")
        text.append("\n")
        steps = (monitors_by_node.pop(run.id, []) if not run.run else []) + writes_by_node.pop((run.id, run.run), [])
        for step in sorted(steps, key=lambda e: e.order):
            text.append(f"{pad}    ")
            text.append_text(step_text(step))
            text.append("\n")
    for (node, _), writes in writes_by_node.items():  # environment update and other writers
        for w in writes:
            text.append(f"  {node}: {w.var}: {fmt(w.old)} → {fmt(w.new)}\n", style="blue")
    return text


def render(trace: TickTrace) -> Group:
    parts = [header(trace)]
    for tick in trace.ticks:
        parts.append(render_tick(tick, trace.loop_start))
    final = Text()
    if trace.loop_start is not None:
        final.append(f"↺ back to tick {trace.loop_start}", style="magenta")
    else:
        final.append("final state: ", style="bold")
        final.append(assignments(trace.final_state))
    parts.append(final)
    return Group(*parts)
