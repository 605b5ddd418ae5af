"""Pictures of a trace, for models that declare a `view` block.

A model's ``views`` maps a view's name to its settings, as the checker
resolved them from ``view NAME { key = value … }`` (ints, variables, constant
sets). The name picks the renderer: module ``btm_verify.views.<name>`` with a
function ``render(config, states, **options)``. The core (check, replay,
simulate) calls only :func:`render` below and knows nothing about grids; a
view without a renderer is skipped, so a model may carry views for other tools.

    from btm_verify import views
    picture = views.render(model, trace.states())      # rich renderable or None
"""
from __future__ import annotations

import importlib
import re

__all__ = ["render", "renderer"]


def renderer(name: str):
    """The module drawing views called `name`, or None if there is none."""
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        return None
    try:
        module = importlib.import_module(f"{__name__}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name == f"{__name__}.{name}":
            return None
        raise
    return module if callable(getattr(module, "render", None)) else None


def render(model, states: list[dict], **options):
    """Draw every view of `model` (a `Model`, or its ``views`` dict) for the
    trace `states` (list of dicts variable → value, in tick order).

    Returns a rich renderable (a `Group` when there are several views), or
    None when the model has no view this package can draw. `options` (e.g.
    ``loop_start=3``, ``each_tick=True``) are passed to every renderer."""
    from rich.console import Group

    views = model if isinstance(model, dict) else getattr(model, "views", None) or {}
    parts = []
    for name, config in views.items():
        module = renderer(name)
        if module is not None:
            picture = module.render(config, states, **options)
            if picture is not None:
                parts.append(picture)
    if not parts:
        return None
    return parts[0] if len(parts) == 1 else Group(*parts)
