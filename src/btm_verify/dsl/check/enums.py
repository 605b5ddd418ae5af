"""Enum members, scoped per enum.

Two enums may have a member of the same name (and a user enum may use the
built-in Verdict's `safe`, `unsafe`, `unknown`); `Enum.member` names one
explicitly. An unqualified member that belongs to several enums takes the
enum the context expects (the other side of `==`/`!=`, the variable of an
assignment or initial value, a `case` subject, the left side of `in`, the
variable of `any {…}`); with no such context it is a located error asking
for `Enum.member`. Member names still cannot be the name of any other
declaration, and Status's `success failure running` stay reserved.
"""
from __future__ import annotations

from contextlib import contextmanager

from .. import ast_nodes as P
from .. import model as m
from ..grammar import reserved_words
from .common import RESERVED, _a, _err


class Enums:
    """Part of `Checker`: `self.member_of` maps a member to every enum that has it."""

    _enum_hints: tuple = ()

    def _declare_members(self, d: P.EnumDecl) -> None:
        """Check one enum's member names (called while collecting declarations)."""
        seen: set = set()
        for mem, loc in d.members:
            if mem in reserved_words():
                raise _err(f"'{mem}' is a reserved word and cannot be used as a name", loc, "choose another name")
            if mem in RESERVED:
                raise _err(f"'{mem}' is a built-in name and cannot be an enum member", loc, "choose another name")
            if mem in seen:
                raise _err(f"'{mem}' is listed twice in enum {d.name}", loc, "list each member once")
            if mem in self.decls:
                prev = self.decls[mem]
                raise _err(f"'{mem}' is already declared as {_a(prev[0])} at {prev[2]}", loc, "rename one of them")
            seen.add(mem)
            self.member_decl.setdefault(mem, (d.name, loc))

    def _enum_members(self, t: m.EnumType) -> None:
        for mem in t.members:
            self.member_of[mem] = self.member_of.get(mem, ()) + (t,)
            self.members.setdefault(mem, t)

    def _member_type(self, name: str, loc) -> m.EnumType:
        enums = self.member_of[name]
        if len(enums) == 1:
            return enums[0]
        for h in reversed(self._enum_hints):
            if h in enums:
                return h
        raise _err(f"'{name}' is a member of {', '.join(e.name for e in enums[:-1])} and {enums[-1].name}", loc,
                   "say which: " + " or ".join(f"{e.name}.{name}" for e in enums))

    def _ambiguous_member(self, ast) -> bool:
        return isinstance(ast, P.Name) and ast.name not in self.decls and len(self.member_of.get(ast.name, ())) > 1

    @contextmanager
    def _hinting(self, t):
        """Type under the expectation `t` (an enum type: ambiguous members take it)."""
        if not isinstance(t, m.EnumType):
            yield
            return
        saved = self._enum_hints
        self._enum_hints = saved + (t,)
        try:
            yield
        finally:
            self._enum_hints = saved

    def _e_QualName(self, ast: P.QualName, ctx) -> m.Expr:
        t = self.enums.get(ast.enum)
        if t is None:
            raise self._undefined(ast.enum, ast.loc, "enum", pool=list(self.enums))
        if ast.member not in t.members:
            raise _err(f"'{ast.member}' is not a member of {t.name}", ast.loc, f"{t.name} has: {', '.join(t.members)}")
        return m.Lit(ast.member, t, ast.loc)
