"""One expression visitor base, for the model's and the IR's expression trees.

``visitor.visit(e)`` calls ``visit_<ClassName>(e)`` for the most derived class
of `e` that has such a method; when none has, `generic_visit` raises
`InternalError` (a new expression kind must be handled on purpose, never
silently skipped). Dispatch is by class name so this module imports neither
dsl/ nor ir/; lookups are cached per class.
"""
from __future__ import annotations

from ..errors import InternalError


class ExprVisitor:
    """Subclass and define ``visit_Lit``, ``visit_Binary``, ... (see module doc)."""

    _dispatch: dict

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        cls._dispatch = {}

    def visit(self, e, *args, **kw):
        cls = type(e)
        name = self._dispatch.get(cls)
        if name is None:
            name = "generic_visit"
            for k in cls.__mro__:
                if hasattr(self, f"visit_{k.__name__}"):
                    name = f"visit_{k.__name__}"
                    break
            type(self)._dispatch[cls] = name
        return getattr(self, name)(e, *args, **kw)

    def generic_visit(self, e, *args, **kw):
        raise InternalError(f"{type(self).__name__} cannot handle a {type(e).__name__} expression: {e!r}")


ExprVisitor._dispatch = {}
