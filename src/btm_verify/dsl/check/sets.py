"""Constant sets (`{a, b..c, (x, 0..3)}`, ranges, named set constants) and `in`."""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..limits import MAX_DOMAIN, check_int, check_size
from ..valueset import Span, ValueSet
from .common import Ctx, _err, _kind, _tname, _value_type, type_column, value_column


# a set's elements are constants (`x := any {y, z}` is a choice among expressions: choose_exprs.py)
SET_CTX = Ctx("a set of constants (after `in`, in a `const`, a case arm or an initial `any`)", vars=False, env=False)


class Sets:
    """Part of `Checker`: set ASTs → (ValueSet, arity, column kinds), never enumerated."""

    def _set_column(self, item):
        """One tuple component (a constant or a range) → (column, kind): a `Span`
        for integers, a one-value frozenset otherwise."""
        if isinstance(item, P.Num):  # the common case, kept fast (sets of 100 000 numbers)
            return Span(check_int(item.value, item.loc, "the number"), item.value), "int"
        if isinstance(item, P.RangeE):
            lo = self._const_int(item.lo, "a range bound")
            hi = self._const_int(item.hi, "a range bound")
            if lo > hi:
                raise _err(f"empty range {lo}..{hi}", item.loc, "write the lower bound first")
            return Span(lo, hi), "int"
        e = self._expr(item, SET_CTX)
        if not isinstance(e, m.Lit):
            raise _err("set elements must be constants", item.loc)
        return value_column(e.value), _kind(e.type)

    def _set(self, ast):
        """A set AST → (ValueSet, arity, column kinds). Arity None for {}."""
        if isinstance(ast, P.RangeE):
            col, kind = self._set_column(ast)
            return ValueSet.build(1, [(col,)]), 1, ("int",)
        if isinstance(ast, P.Name):
            return self._named_set(ast)
        if not isinstance(ast, P.SetE):
            raise _err("expected a set: {a, b, …}, a range lo..hi or a set constant", ast.loc)
        if isinstance(ast, P.NumSetE):  # integers and ranges as boxes, already checked by the parser
            kinds = ("int",) * ast.arity if ast.arity else None
            return ValueSet.build(ast.arity, ast.boxes), ast.arity, kinds
        boxes, points, arity, kinds = [], [], None, None
        for item in ast.items:
            if isinstance(item, P.Name) and self.decls.get(item.name, ("",))[0] == "constant" and \
                    isinstance(self._const(item.name, item.loc), tuple):
                sub, a, k = self._set(item)
                boxes.extend(sub.cover)
                points.extend(sub.cover_points)
            else:
                cols = [self._set_column(c) for c in (item.items if isinstance(item, P.TupleE) else [item])]
                a, k = len(cols), tuple(c[1] for c in cols)
                boxes.append(tuple(c[0] for c in cols))
            if a is None:
                continue
            if arity is None:
                arity, kinds = a, list(k)
            elif a != arity:
                raise _err(f"set mixes {arity}-tuples and {a}-tuples", item.loc,
                           "every element of a set has the same number of components")
            else:
                for i, (k1, k2) in enumerate(zip(kinds, k)):
                    if k1 != k2:
                        raise _err(f"set mixes {k1} and {k2} values in component {i + 1}", item.loc)
        return ValueSet.build(arity, boxes, points), arity, tuple(kinds) if kinds else None

    def _named_set(self, ast: P.Name):
        d = self.decls.get(ast.name)
        if d is None:
            raise self._undefined(ast.name, ast.loc, "set")
        if d[0] != "constant":
            raise _err(f"'{ast.name}' is a {d[0]}, not a set", ast.loc,
                       "write a set {a, b, …}, a range lo..hi or the name of a set constant")
        v = self._const(ast.name, ast.loc)
        if not (isinstance(v, tuple) and v[0] == "set"):
            kind = _kind(_value_type(v)) if not isinstance(v, str) else \
                (self.const_types.get(ast.name) or self.members[v]).name
            return ValueSet.of({(v,)}, 1), 1, (kind,)
        return v[1], v[2], v[3]

    def _clipped(self, members: ValueSet, types, loc, what) -> ValueSet:
        """The members that values of `types` (one per component) can equal; at
        most MAX_DOMAIN of them (the engines enumerate them)."""
        clipped = members.meet_box(tuple(type_column(t) for t in types))
        if clipped.size_bound() > MAX_DOMAIN:  # else no need to count exactly
            check_size(len(clipped), loc, what)
        return clipped

    def _e_TupleE(self, ast, ctx):
        raise _err("a tuple can only stand on the left of `in` or as a table key", ast.loc,
                   "write `(a, b) in SET`")

    def _e_InE(self, ast, ctx):
        lhs = ast.lhs.items if isinstance(ast.lhs, P.TupleE) else [ast.lhs]
        es = []
        for it in lhs:
            if isinstance(it, P.RangeE):
                raise _err("a range on the left of `in`", it.loc, "ranges go on the right of `in`")
            es.append(self._expr(it, ctx))
        hints = [e.type for e in es if isinstance(e.type, m.EnumType)]
        with self._hinting(hints[0] if len(hints) == 1 else None):  # enums.py
            members, arity, kinds = self._set(ast.rhs)
        if arity is not None and arity != len(es):
            raise _err(f"`in` compares a {len(es)}-tuple with a set of {arity}-tuples", ast.loc,
                       "the tuple on the left needs as many components as the set's elements")
        if kinds:
            for i, (e, k) in enumerate(zip(es, kinds)):
                if _kind(e.type) != k:
                    raise _err(f"component {i + 1} of `in` is {_tname(e.type)} but the set holds {k} values",
                               lhs[i].loc)
        if all(isinstance(e, m.Lit) for e in es):
            return m.Lit(tuple(e.value for e in es) in members, m.BOOL, ast.loc)
        if arity is None:
            return m.Lit(False, m.BOOL, ast.loc)
        members = self._clipped(members, [e.type for e in es], ast.loc,
                                "the part of the set the left side of `in` can take")
        return m.InSet(tuple(es), members, loc=ast.loc)
