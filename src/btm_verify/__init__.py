"""btm-verify: design-time verification of Behavior Trees with contingency monitors.

The public API (`load`, `lower`, `check`, `simulate`) lives in `btm_verify.api`
and is re-exported here; see docs/python-api.md.
"""

from typing import TYPE_CHECKING

__version__ = "0.1.0"

if TYPE_CHECKING:  # for type checkers and IDEs; at run time the names load lazily (below)
    from .api import check, load, lower, simulate

__all__ = ["__version__", "load", "lower", "check", "simulate"]


def __getattr__(name):  # the API is imported on first use, so `import btm_verify` stays cheap
    if name in ("load", "lower", "check", "simulate"):
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'btm_verify' has no attribute {name!r}")
