"""The rich consoles every command prints through (wide enough for traces when piped)."""
from __future__ import annotations

from rich.console import Console

PIPE_WIDTH = 120


def console(stderr: bool = False) -> Console:
    out = Console(highlight=False, stderr=stderr)
    if not out.is_terminal:
        out.width = PIPE_WIDTH
    return out
