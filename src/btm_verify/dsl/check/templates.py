"""Leaf templates and their instances: `action move(dx, dy) { … }` used in the
tree as `go_right = move(1, 0)` (also `check near(d) = …`, `env_check`).

An instance is an ordinary node named by the user (`go_right`: its own id,
statuses, statement ids `go_right#k` and choices `go_right.x#k`). Its body is
the template's, checked once per instance with each parameter standing for
its argument: the argument expression is substituted where the parameter is
read (as a `define` is), so it is typed there, reads the latest stages there
and its errors point at the argument. Arguments are expressions over
constants and variables; they cannot name parameters.
"""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..grammar import reserved_words
from .common import RESERVED, Ctx, _err
from .statements import _rename_stmts


class Templates:
    """Part of `Checker` (used by `Tree._expand` and `Expressions._e_Name`)."""

    _params: dict | None = None  # parameter -> argument AST while checking an instance's body

    def _template_decl(self, name: str, loc):
        d = self.decls.get(name)
        if d is None:
            raise self._undefined(name, loc, "template",
                                  pool=[k for k, v in self.decls.items() if getattr(v[1], "params", None)])
        if d[0] not in ("check", "env_check", "action") or not d[1].params:
            raise _err(f"'{name}' is {'a ' + d[0] if d[0][0] not in 'aeiou' else 'an ' + d[0]} without parameters, "
                       "not a template", loc,
                       f"declare it with parameters (`action {name}(a, b) {{ … }}`) or use `{name}` as a leaf")
        return d

    def _bind(self, d, t: P.TInstance) -> dict:
        params = d[1].params
        if len(t.args) != len(params):
            raise _err(f"'{t.template}' takes {len(params)} argument{'s' if len(params) != 1 else ''} "
                       f"({', '.join(p for p, _ in params)}), given {len(t.args)}", t.template_loc)
        seen = set()
        for p, loc in params:
            if p in reserved_words() or p in RESERVED:
                raise _err(f"parameter '{p}' is a reserved or built-in name", loc, "rename the parameter")
            if p in self.decls:
                raise _err(f"parameter '{p}' has the name of {self.decls[p][0]} '{p}'", loc,
                           "rename the parameter (parameters do not shadow declarations)")
            if p in seen:
                raise _err(f"parameter '{p}' is given twice", loc)
            seen.add(p)
        return {p: a for (p, _), a in zip(params, t.args)}

    def _param_value(self, name: str, ctx) -> m.Expr:
        """A parameter read inside an instance's body: its argument, typed here."""
        params, self._params = self._params, None
        try:
            return self._expr(params[name], ctx)
        finally:
            self._params = params

    def _expand_instance(self, t: P.TInstance) -> m.Node:
        kind, decl, _ = self._template_decl(t.template, t.template_loc)
        nid = self._new_id(t.name)
        key = ("instance", t.name)
        if key not in self.leaf_cache:
            saved, self._params = self._params, self._bind((kind, decl), t)
            try:
                if kind in ("check", "env_check"):
                    what = f"{kind} '{t.name}' ({t.template})"
                    self.leaf_cache[key] = self._bool(decl.expr, Ctx(what, env=decl.env))
                else:
                    self.leaf_cache[key] = self._body(decl.body, t.name, Ctx(f"action '{t.name}' ({t.template})"))
            finally:
                self._params = saved
        if kind in ("check", "env_check"):
            return m.Check(nid, t.name, self.leaf_cache[key], kind == "env_check", t.loc)
        body = self.leaf_cache[key]
        if nid != t.name:
            body = _rename_stmts(body, t.name, nid)
        return m.Action(nid, t.name, body, t.loc)
