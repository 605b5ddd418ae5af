"""Expressions: typing, constant folding, interval types, define substitution.

Integer expressions carry their static value interval as their type
(`IntType(lo, hi)`, interval arithmetic), which is how an assignment that can
leave its variable's domain, or a division by a range containing 0, is found.
`case` becomes nested `Ite`, `clamp` becomes min/max, defines are substituted.
"""
from __future__ import annotations

import difflib

from .. import ast_nodes as P
from .. import model as m
from ...semantics import BOOL_RESULT, apply_binary, apply_unary, intervals
from ..limits import check_int
from .common import BUILTIN_FUNCS, STATUS_FUNCS, Ctx, _a, _err, _kind, _tname, _value_type


class Expressions:
    """Part of `Checker`: AST expression → typed `model.Expr`."""

    def _expr_for(self, ast, ctx, t) -> m.Expr:
        """Like _expr, with a better message for an unknown member of an expected enum."""
        if isinstance(ast, P.Name) and isinstance(t, m.EnumType) and ast.name not in self.decls \
                and ast.name not in self.member_of and not (self._params and ast.name in self._params):
            close = difflib.get_close_matches(ast.name, t.members, n=2, cutoff=0.5)
            raise _err(f"'{ast.name}' is not a member of {t.name}", ast.loc,
                       ("did you mean " + " or ".join(f"'{c}'" for c in close) + "?") if close
                       else f"{t.name} has: {', '.join(t.members)}")
        with self._hinting(t):
            return self._expr(ast, ctx)

    def _compatible(self, a, b) -> bool:
        return _kind(a) == _kind(b)

    def _bool(self, ast, ctx) -> m.Expr:
        e = self._expr(ast, ctx)
        if not isinstance(e.type, m.BoolType):
            raise _err(f"expected a condition (a boolean) in {ctx.where}, found {_tname(e.type)}",
                       ast.loc, "compare it, e.g. x == 1")
        return e

    def _int(self, ast, ctx, what) -> m.Expr:
        e = self._expr(ast, ctx)
        if not isinstance(e.type, m.IntType):
            raise _err(f"{what} needs an integer, found {_tname(e.type)}", ast.loc)
        return e

    def _expr(self, ast, ctx: Ctx) -> m.Expr:
        meth = getattr(self, "_e_" + type(ast).__name__, None)
        if meth is None:
            raise _err("a set or range cannot be used as a value here", ast.loc,
                       "sets and ranges go after `in`, `any` or in a constant")
        return meth(ast, ctx)

    def _e_Num(self, ast, ctx):
        check_int(ast.value, ast.loc, "the number")
        return m.Lit(ast.value, m.IntType(ast.value, ast.value), ast.loc)

    def _e_BoolLit(self, ast, ctx):
        return m.Lit(ast.value, m.BOOL, ast.loc)

    def _e_Name(self, ast, ctx):
        name = ast.name
        if self._params and name in self._params:  # a template's parameter (check/templates.py)
            return self._param_value(name, ctx)
        d = self.decls.get(name)
        if d is None:
            if name in self.member_of:  # enums.py
                return m.Lit(name, self._member_type(name, ast.loc), ast.loc)
            raise self._undefined(name, ast.loc)
        kind = d[0]
        if kind == "enum member":
            return m.Lit(name, self.members[name], ast.loc)
        if kind == "constant":
            v = self._const(name, ast.loc)
            if isinstance(v, tuple):
                raise _err(f"'{name}' is a set; it can only be used after `in` or `any`", ast.loc,
                           f"write e.g. `(x, y) in {name}`")
            t = (self.const_types.get(name) or self.members[v]) if isinstance(v, str) else _value_type(v)
            return m.Lit(v, t, ast.loc)
        if kind.endswith("variable"):
            if not ctx.vars:
                raise _err(f"variable '{name}' cannot be used in {ctx.where}", ast.loc,
                           "only constants are allowed here")
            var = self.variables.get(name)
            if var is None:  # a variable referenced while typing variables
                raise _err(f"variable '{name}' cannot be used in {ctx.where}", ast.loc)
            if var.env and not ctx.env:
                raise _err(f"environment variable '{name}' cannot be read in {ctx.where}", ast.loc,
                           "use an `env_check` to read environment variables")
            if self._stage_at is not None:
                return self._stage_var(var, ast.loc)
            return m.Var(name, var.type, ast.loc)
        if kind == "define":
            if name in self.define_busy:
                raise _err(f"define '{name}' refers to itself", ast.loc,
                           "break the cycle: " + " -> ".join(self.define_busy + [name]))
            self.define_busy.append(name)
            try:
                return self._expr(d[1].expr, ctx)
            finally:
                self.define_busy.pop()
        if kind in ("check", "env_check", "action", "subtree"):
            raise _err(f"'{name}' is {_a(kind)}, not a value", ast.loc,
                       f"in a spec, use success({name}), failure({name}), running({name}) or active({name})")
        if kind == "table":
            raise _err(f"table '{name}' needs arguments", ast.loc, f"write {name}(…)")
        raise _err(f"'{name}' is {_a(kind)}, not a value", ast.loc)

    def _e_Call(self, ast, ctx):
        f = ast.func
        args = ast.args
        if f in ("after", "count") and self.decls.get(f, ("",))[0] != "table":  # check/stages.py
            return self._e_after(ast, ctx) if f == "after" else self._e_count(ast, ctx)
        if f in ("min", "max"):
            if len(args) < 2:
                raise _err(f"{f} needs at least two arguments", ast.loc)
            es = [self._int(a, ctx, f) for a in args]
            acc = es[0]
            for e in es[1:]:
                acc = self._binary(f, acc, e, ast.loc)
            return acc
        if f == "abs":
            if len(args) != 1:
                raise _err("abs takes one argument", ast.loc)
            e = self._int(args[0], ctx, "abs")
            return self._unary("abs", e, ast.loc)
        if f == "clamp":
            if len(args) != 3:
                raise _err("clamp takes three arguments: clamp(value, lo, hi)", ast.loc)
            e, lo, hi = (self._int(a, ctx, "clamp") for a in args)
            return self._binary("min", self._binary("max", e, lo, ast.loc), hi, ast.loc)
        if f in STATUS_FUNCS:
            if len(args) != 1 or not isinstance(args[0], P.Name):
                raise _err(f"{f}(…) takes the name of one node", ast.loc)
            return self._status(f, args[0].name, args[0].loc, ctx, ast.loc)
        d = self.decls.get(f)
        if d is None:
            raise self._undefined(f, ast.loc, "function",
                                  pool=list(BUILTIN_FUNCS | STATUS_FUNCS) + list(self.tables))
        if d[0] != "table":
            raise _err(f"'{f}' is a {d[0]}, not a table or function", ast.loc)
        table = self.tables.get(f) or self._table(d[1])
        if len(args) != len(table.params):
            raise _err(f"table '{f}' takes {len(table.params)} arguments, given {len(args)}", ast.loc)
        es = []
        for i, (a, pt) in enumerate(zip(args, table.params)):
            e = self._expr(a, ctx)
            if not self._compatible(e.type, pt):
                raise _err(f"argument {i + 1} of table '{f}' is {_tname(e.type)}, expected {pt}", a.loc)
            lo, hi = self._interval(e) if isinstance(e.type, m.IntType) else (None, None)
            if isinstance(pt, m.IntType) and table.default is None and not (pt.lo <= lo and hi <= pt.hi):
                raise _err(f"argument {i + 1} of table '{f}' ranges over {lo}..{hi}, "
                           f"outside the parameter's domain {pt}", a.loc,
                           "give the table an `else` value or clamp the argument")
            es.append(e)
        if all(isinstance(e, m.Lit) for e in es):
            v = table.lookup(tuple(e.value for e in es))
            if v is not None:
                return m.Lit(v, table.result if not isinstance(v, int) or isinstance(v, bool)
                             else m.IntType(v, v), ast.loc)
        rt = table.result
        if isinstance(rt, m.IntType):
            vals = list(table.rows.values()) + ([table.default] if table.default is not None else [])
            rt = m.IntType(min(vals), max(vals)) if vals else rt
        return m.TableCall(f, tuple(es), rt, ast.loc)

    def _e_NodeRef(self, ast, ctx):
        if ast.func not in STATUS_FUNCS:
            raise _err(f"'{ast.ref}' is a node id; only success/failure/running/active take one",
                       ast.loc)
        return self._status(ast.func, ast.ref, ast.loc, ctx, ast.loc)

    def _status(self, f, ref, ref_loc, ctx, loc):
        if not ctx.status:
            raise _err(f"{f}(…) can only be used in specs", loc,
                       "node statuses exist only in specs (invariant, ltl, ctl)")
        if ref in self.all_ids:
            return m.NodeStatus(f, ref, loc=loc)
        if ref in self.node_ids:
            return m.NodeStatus(f, self.node_ids[ref][0], loc=loc)
        d = self.decls.get(ref)
        if d is not None and d[0] in ("check", "env_check", "action", "subtree"):
            raise _err(f"{d[0]} '{ref}' is not part of the tree", ref_loc,
                       "use it in the `tree` or refer to a node that is")
        raise self._undefined(ref, ref_loc, "node", pool=sorted(self.all_ids))

    def _e_Unop(self, ast, ctx):
        if ast.op in P.TEMPORAL_UNARY:
            raise _err(f"temporal operator {ast.op} outside an LTL/CTL formula", ast.loc,
                       "temporal operators are allowed in `ltl`/`ctl` specs and monitors only")
        if ast.op == "not":
            e = self._bool(ast.arg, ctx)
            if isinstance(e, m.Lit):
                return m.Lit(not e.value, m.BOOL, ast.loc)
            return m.Unary("not", e, m.BOOL, ast.loc)
        e = self._int(ast.arg, ctx, "unary minus")
        return self._unary("neg", e, ast.loc)

    def _unary(self, op, e, loc):
        """`neg`/`abs` of an integer expression, folded on a literal."""
        if isinstance(e, m.Lit):
            v = apply_unary(op, e.value)
            return m.Lit(v, m.IntType(v, v), loc)
        return m.Unary(op, e, m.IntType(*intervals.UNARY[op](self._interval(e))), loc)

    def _e_PathE(self, ast, ctx):
        raise _err("CTL path quantifier outside a `ctl` spec", ast.loc,
                   "AG/EF/A[…]/E[…] are allowed in `ctl` specs only")

    def _e_Binop(self, ast, ctx):
        op = ast.op
        if op in P.TEMPORAL_BINARY:
            raise _err(f"temporal operator {op} outside an LTL/CTL formula", ast.loc,
                       "temporal operators are allowed in `ltl`/`ctl` specs and monitors only")
        if op in ("and", "or", "implies", "iff"):
            a, b = self._bool(ast.left, ctx), self._bool(ast.right, ctx)
            return self._binary(op, a, b, ast.loc)
        if op in ("==", "!="):
            if self._ambiguous_member(ast.left):  # type the other side first (enums.py)
                b = self._expr(ast.right, ctx)
                with self._hinting(b.type):
                    a = self._expr(ast.left, ctx)
            else:
                a = self._expr(ast.left, ctx)
                with self._hinting(a.type):
                    b = self._expr(ast.right, ctx)
            if isinstance(a.type, m.TupleType) or isinstance(b.type, m.TupleType) or \
                    not self._compatible(a.type, b.type):
                raise _err(f"cannot compare {_tname(a.type)} with {_tname(b.type)}", ast.loc,
                           "both sides of == and != must have the same type")
            return self._binary(op, a, b, ast.loc)
        a = self._int(ast.left, ctx, f"'{op}'")
        b = self._int(ast.right, ctx, f"'{op}'")
        return self._binary(op, a, b, ast.loc)

    def _binary(self, op, a, b, loc):
        """`a op b`, folded when both are literals; an integer result's type is
        its interval. A divisor whose interval contains 0 is an error."""
        if op in BOOL_RESULT:
            if isinstance(a, m.Lit) and isinstance(b, m.Lit):
                return m.Lit(bool(apply_binary(op, a.value, b.value)), m.BOOL, loc)
            return m.Binary(op, a, b, m.BOOL, loc)
        s, t = self._interval(a), self._interval(b)
        if op in ("div", "mod") and intervals.contains_zero(t):
            what = "the divisor is 0" if t == (0, 0) else \
                f"the divisor ranges over {t[0]}..{t[1]}, which contains 0"
            raise _err(f"division by zero possible in '{op}': {what}", loc,
                       "make sure the divisor cannot be 0, e.g. max(d, 1)")
        if isinstance(a, m.Lit) and isinstance(b, m.Lit):
            v = apply_binary(op, a.value, b.value)
            return m.Lit(v, m.IntType(v, v), loc)
        return m.Binary(op, a, b, m.IntType(*intervals.binary(op, s, t)), loc)
