"""Conditional expressions: `if c then a else b` and `case`, both as nested `Ite`."""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..valueset import ValueSet
from .common import CONST_CTX, _err, _tname, _value_type, type_column, value_column


class Conditionals:
    """Part of `Checker`: if-then-else and case → `model.Ite` (folded on a
    constant condition); branch types are joined (intervals widen)."""

    def _join(self, a, b, loc, what):
        if not self._compatible(a, b):
            raise _err(f"the branches of {what} have different types: {_tname(a)} and {_tname(b)}",
                       loc, "give every branch the same type")
        if isinstance(a, m.IntType):
            return m.IntType(min(a.lo, b.lo), max(a.hi, b.hi))
        if isinstance(a, m.EnumType) and a != b:
            raise _err(f"the branches of {what} mix {a.name} and {b.name} values", loc)
        return a

    def _ite(self, c, t, e, loc, what):
        typ = self._join(t.type, e.type, loc, what)
        if isinstance(c, m.Lit):
            return t if c.value else e
        return m.Ite(c, t, e, typ, loc)

    def _e_IteE(self, ast, ctx):
        c = self._bool(ast.cond, ctx)
        with self._assuming([(c, True)]):
            t = self._expr(ast.then, ctx)
        with self._assuming([(c, False)]):
            e = self._expr(ast.other, ctx)
        return self._ite(c, t, e, ast.loc, "if-then-else")

    def _e_CaseE(self, ast, ctx):
        arms = []  # (cond Expr | None, value Expr, loc)
        subject = None
        if ast.subject is not None:
            subject = self._expr(ast.subject, ctx)
            if isinstance(subject.type, m.TupleType):
                raise _err("case on a tuple is not supported", ast.subject.loc)
        covered = ValueSet(None)
        for items, value_ast, loc in ast.arms:
            if subject is None:
                if len(items) != 1 or isinstance(items[0], P.RangeE):
                    raise _err("a guard case arm has one condition", loc,
                               "write `case { cond: value, …, else: value }`")
                cond = self._bool(items[0], ctx)
            else:
                arm = self._case_values(items, subject)
                covered = covered.union(arm)
                cond = self._case_cond(subject, arm, loc)
            with self._assuming([(a[0], False) for a in arms] + [(cond, True)]):
                arms.append((cond, self._expr(value_ast, ctx), loc))
        if ast.other is not None:
            with self._assuming([(a[0], False) for a in arms]):
                acc = self._expr(ast.other, ctx)
        else:
            exhaustive = subject is not None and _covers(covered, subject.type)
            if not exhaustive and not (arms and isinstance(arms[-1][0], m.Lit) and arms[-1][0].value):
                raise _err("case without `else` does not cover every value", ast.loc,
                           "add `else: value` as the last arm")
            cond, acc, _ = arms.pop()
        for cond, value, loc in reversed(arms):
            acc = self._ite(cond, value, acc, loc, "case")
        return acc

    def _case_values(self, items, subject) -> ValueSet:
        """The values one arm of `case subject { … }` matches, clipped to the
        subject's type (never enumerated)."""
        boxes = []
        for it in items:
            if isinstance(it, P.RangeE):
                col, _ = self._set_column(it)
                if not isinstance(subject.type, m.IntType):
                    raise _err(f"a range cannot match {_tname(subject.type)}", it.loc)
                boxes.append((col,))
                continue
            e = self._expr_for(it, CONST_CTX, subject.type)
            if not self._compatible(e.type, subject.type):
                raise _err(f"case value is {_tname(e.type)} but the subject is "
                           f"{_tname(subject.type)}", it.loc)
            if isinstance(subject.type, m.EnumType) and e.type != subject.type:
                raise _err(f"'{e.value}' is not a {subject.type.name} value", it.loc)
            boxes.append((value_column(e.value),))
        return self._clipped(ValueSet.build(1, boxes), [subject.type], items[0].loc,
                             "the values of the case arm")

    def _case_cond(self, subject, arm: ValueSet, loc):
        """`subject == v` for one value, `subject in {…}` for more, false for none."""
        if isinstance(subject, m.Lit) or not len(arm):
            return m.Lit((subject.value,) in arm if isinstance(subject, m.Lit) else False, m.BOOL, loc)
        if len(arm) == 1:
            v = next(iter(arm))[0]
            return self._binary("==", subject, m.Lit(v, _value_type(v) if not isinstance(v, str)
                                                     else subject.type, loc), loc)
        return m.InSet((subject,), arm, loc=loc)


def _covers(covered: ValueSet, t) -> bool:
    """Every value of type t is in `covered` (a set domain value by value, an
    interval by counting)."""
    if isinstance(t, m.TupleType):
        return False
    if isinstance(t, m.IntType) and t.sparse is not None:
        return all((v,) in covered for v in t.sparse)
    return len(covered.meet_box((type_column(t),))) == len(type_column(t))
