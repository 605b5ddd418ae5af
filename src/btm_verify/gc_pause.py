"""`paused_gc()`: no cyclic garbage collection while building a big model.

Loading and lowering a model allocate millions of small objects (AST nodes,
Locations, set boxes, IR expressions) and free almost none of them until the
end, so CPython's generational collector keeps re-scanning a growing heap for
cycles that are not there: on the dense 50x50 drone model that was about two
thirds of the load time. Reference counting still frees everything as usual;
only the cycle collector waits until the block ends (it is then re-enabled and
catches up on its normal schedule). Nested use is fine.
"""
from __future__ import annotations

import gc
from contextlib import contextmanager


@contextmanager
def paused_gc():
    """Disable the cycle collector for the block; restore its previous state."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
