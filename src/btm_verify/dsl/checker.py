"""Semantic checker: AST (parser.py) → checked `Model` (model.py).

What it does, in order:
1. collects every declared name (one namespace for constants, enums and their
   members, variables, defines, tables, monitors, checks, actions, subtrees;
   specs and views have their own) and reports duplicates;
2. evaluates constants (ints, booleans, enum members, sets of values or tuples);
3. types the variables and their initial values;
4. types every expression, folding constants, substituting defines at their
   use sites, turning `case` into nested `Ite` and `clamp` into min/max.
   Integer expressions carry their static value interval as their type
   (`IntType(lo, hi)`, interval arithmetic), which is how an assignment that
   can leave its variable's domain, or a division by a range containing 0,
   is found;
5. checks actions, the environment update, the tree (expanding subtrees,
   giving every node a unique id) and the monitors;
6. turns temporal formulas into `Formula`s whose maximal temporal-free
   subformulas are single `Atom(expr)`s (monitors are then abstracted to
   p0, p1, … by `ltl.abstraction.abstract`);
7. checks specs and views.

Every problem is a `BtmError` with a Location and a hint; nothing else escapes.
"""
from __future__ import annotations

import difflib
import itertools
from dataclasses import replace
from pathlib import Path

from ..errors import BtmError, Location
from ..ltl import formula as F
from ..ltl.abstraction import abstract
from . import model as m
from . import parser as P

BUILTIN_FUNCS = {"min", "max", "abs", "clamp"}
STATUS_FUNCS = {"success", "failure", "running", "active"}
RESERVED = BUILTIN_FUNCS | STATUS_FUNCS | {"Status", "Verdict"}


def _err(msg, loc, hint=None):
    return BtmError(msg, loc, hint)


def _tname(t) -> str:
    if isinstance(t, m.IntType):
        return "an integer" if t.lo != t.hi else f"the integer {t.lo}"
    if isinstance(t, m.BoolType):
        return "a boolean"
    if isinstance(t, m.EnumType):
        return f"a {t.name} value"
    if isinstance(t, m.TupleType):
        return f"a {len(t.elems)}-tuple"
    return str(t)


def _kind(t) -> str:
    return "int" if isinstance(t, m.IntType) else "bool" if isinstance(t, m.BoolType) else (
        t.name if isinstance(t, m.EnumType) else "tuple")


def _a(word: str) -> str:
    return ("an " if word[0] in "aeiou" else "a ") + word


def _value_type(v):
    if isinstance(v, bool):
        return m.BOOL
    if isinstance(v, int):
        return m.IntType(v, v)
    raise TypeError(v)


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, tuple):
        if len(v) == 1:
            return _fmt(v[0])
        return "(" + ", ".join(_fmt(x) for x in v) + ")"
    return str(v)


def _in_domain(value, t) -> bool:
    if isinstance(t, m.IntType):
        return isinstance(value, int) and not isinstance(value, bool) and t.lo <= value <= t.hi
    if isinstance(t, m.BoolType):
        return isinstance(value, bool)
    if isinstance(t, m.EnumType):
        return isinstance(value, str) and value in t.members
    return False


def _trunc_div(a: int, b: int) -> int:
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


def _c_mod(a: int, b: int) -> int:
    return a - b * _trunc_div(a, b)


class Ctx:
    """Where an expression is: what it may read."""

    def __init__(self, where: str, vars=True, env=True, status=False, const=False):
        self.where = where
        self.vars = vars
        self.env = env
        self.status = status
        self.const = const


CONST_CTX = Ctx("a constant", vars=False, env=False)


def _literal(e: m.Expr) -> F.Formula:
    """An atom with its negations pulled out (`a != b` is `not (a == b)`), so
    that a condition and its negation share one predicate p_i, as in the paper."""
    if isinstance(e, m.Unary) and e.op == "not":
        return F.Not(_literal(e.arg))
    if isinstance(e, m.Binary) and e.op == "!=":
        return F.Not(F.Atom(m.Binary("==", e.left, e.right, e.type, e.loc)))
    return F.Atom(e)


class Checker:
    def __init__(self, ast: P.ModelAst, file: str, base_dir: Path):
        self.ast = ast
        self.file = file
        self.base_dir = base_dir
        self.decls: dict = {}  # name -> (kind, decl AST)
        self.consts: dict = {}  # name -> value (int|bool|str|('set', frozenset, arity, kinds))
        self.const_busy: set = set()
        self.enums: dict = {"Status": m.STATUS, "Verdict": m.VERDICT}
        self.members: dict = {}  # member -> EnumType
        for t in (m.STATUS, m.VERDICT):
            for mem in t.members:
                self.members[mem] = t
        self.variables: dict = {}
        self.define_busy: list = []
        self.tables: dict = {}
        self.monitors: dict = {}
        self.monitor_used: set = set()
        self.leaf_cache: dict = {}
        self.node_ids: dict = {}  # name -> list of ids (expansion order)
        self.all_ids: set = set()

    # ------------------------------------------------------------------ names

    def _declare(self, name, kind, decl, loc):
        if name in P.reserved_words():
            raise _err(f"'{name}' is a reserved word and cannot be used as a name", loc,
                       "choose another name")
        if name in RESERVED:
            raise _err(f"'{name}' is a built-in name and cannot be declared", loc,
                       "choose another name")
        if name in self.members and name not in self.decls:
            raise _err(f"'{name}' is already a member of the built-in enum "
                       f"{self.members[name].name}", loc, "choose another name")
        if name in self.decls:
            prev = self.decls[name]
            raise _err(f"'{name}' is already declared as {_a(prev[0])} at {prev[2]}", loc,
                       "rename one of them")
        self.decls[name] = (kind, decl, loc)

    def _undefined(self, name, loc, what="name", pool=None):
        pool = list(self.decls) + list(self.members) if pool is None else list(pool)
        close = difflib.get_close_matches(name, pool, n=3, cutoff=0.6)
        if close:
            hint = "did you mean " + " or ".join(f"'{c}'" for c in close) + "?"
        elif what == "monitor" and not pool:
            hint = f"declare it: monitor {name} = ltl …"
        elif what in ("node", "monitor", "variable", "type", "function") and pool:
            shown = sorted(pool)[:8]
            hint = f"known {what}s: " + ", ".join(shown) + (", …" if len(pool) > 8 else "")
        else:
            hint = ("declare it (const, enum, blackboard, environment, define, table, "
                    "check, action or subtree)")
        return _err(f"undefined {what} '{name}'", loc, hint)

    # ------------------------------------------------------------------ entry

    def run(self) -> m.Model:
        ast = self.ast
        specs_ast, views_ast, trees, subtrees = [], [], [], {}
        updates, prereqs = [], []
        for d in ast.decls:
            if isinstance(d, P.ConstDecl):
                self._declare(d.name, "constant", d, d.loc)
            elif isinstance(d, P.EnumDecl):
                self._declare(d.name, "enum", d, d.loc)
                for mem, loc in d.members:
                    self._declare(mem, "enum member", d, loc)
            elif isinstance(d, P.VarDecl):
                self._declare(d.name, "environment variable" if d.env else "blackboard variable", d, d.loc)
            elif isinstance(d, P.DefineDecl):
                self._declare(d.name, "define", d, d.loc)
            elif isinstance(d, P.TableDecl):
                self._declare(d.name, "table", d, d.loc)
            elif isinstance(d, (P.MonitorLtl, P.MonitorNever)):
                self._declare(d.name, "monitor", d, d.loc)
            elif isinstance(d, P.CheckDecl):
                self._declare(d.name, "env_check" if d.env else "check", d, d.loc)
            elif isinstance(d, P.ActionDecl):
                self._declare(d.name, "action", d, d.loc)
            elif isinstance(d, P.SubtreeDecl):
                self._declare(d.name, "subtree", d, d.loc)
                subtrees[d.name] = d
            elif isinstance(d, P.TreeDecl):
                trees.append(d)
            elif isinstance(d, P.SpecDecl):
                specs_ast.append(d)
            elif isinstance(d, P.ViewDecl):
                views_ast.append(d)
            elif isinstance(d, P.UpdateDecl):
                updates.append(d)
            elif isinstance(d, P.PrereqDecl):
                prereqs.append(d)
        # enums (members are global)
        for d in ast.decls:
            if isinstance(d, P.EnumDecl):
                t = m.EnumType(d.name, tuple(mem for mem, _ in d.members))
                self.enums[d.name] = t
                for mem, _ in d.members:
                    self.members[mem] = t
        for d in ast.decls:
            if isinstance(d, P.ConstDecl):
                self._const(d.name, d.loc)
        for d in ast.decls:
            if isinstance(d, P.VarDecl):
                self.variables[d.name] = self._variable(d)
        for d in ast.decls:
            if isinstance(d, P.TableDecl):
                self.tables[d.name] = self._table(d)
        for d in ast.decls:
            if isinstance(d, (P.MonitorLtl, P.MonitorNever)):
                self.monitors[d.name] = self._monitor(d)
        if len(updates) > 1:
            raise _err("a second `update` block", updates[1].loc, "merge it into the first one")
        if len(prereqs) > 1:
            raise _err("a second `prerequisite`", prereqs[1].loc, "combine the conditions with `and`")
        if not trees:
            raise _err("the model has no `tree`", Location(self.file, 1, 1),
                       "add `tree sequence { … }` naming the root of the behavior tree")
        if len(trees) > 1:
            raise _err("a second `tree`", trees[1].loc, "a model has one root; use `subtree` for parts")
        root = self._tree(trees[0], subtrees)
        environment = ()
        if updates:
            environment = self._stmts(updates[0].body, "environment", Ctx("the environment update"), [0])
        prerequisite = None
        if prereqs:
            prerequisite = self._bool(prereqs[0].expr, Ctx("the prerequisite"))
        # unused monitors
        for name, decl in self.monitors.items():
            if name not in self.monitor_used:
                raise _err(f"monitor '{name}' is never used", decl.loc,
                           f"add `v := test {name}` or `v := commit {name}` to an action, or remove it")
        # defines once (errors in unused defines), permissive context
        for d in ast.decls:
            if isinstance(d, P.DefineDecl):
                self._expr(P.Name(d.name, d.loc), Ctx("a define", status=True))
        specs = {}
        for s in specs_ast:
            if s.name in specs:
                raise _err(f"spec '{s.name}' is already declared at {specs[s.name].loc}", s.loc,
                           "rename one of them")
            specs[s.name] = self._spec(s)
        views = {}
        for v in views_ast:
            if v.name in views:
                raise _err(f"view '{v.name}' is declared twice", v.loc, "merge the two blocks")
            views[v.name] = self._view(v)
        name = ast.header.name if ast.header else Path(self.file).stem
        user_enums = {k: v for k, v in self.enums.items() if k not in ("Status", "Verdict")}
        return m.Model(name=name, file=self.file, enums=user_enums, variables=self.variables,
                       tables=self.tables, monitors=self.monitors, root=root,
                       environment=environment, prerequisite=prerequisite, specs=specs, views=views)

    # ------------------------------------------------------------------ constants and sets

    def _const(self, name, loc):
        if name in self.consts:
            return self.consts[name]
        d = self.decls[name][1]
        if name in self.const_busy:
            raise _err(f"constant '{name}' is defined in terms of itself", loc,
                       "break the cycle between the constants")
        self.const_busy.add(name)
        if isinstance(d.value, (P.SetE, P.RangeE)):
            value = ("set",) + self._set(d.value)
        else:
            e = self._expr(d.value, CONST_CTX)
            if not isinstance(e, m.Lit):
                raise _err(f"constant '{name}' is not a constant value", d.value.loc,
                           "a constant may only use numbers, enum members and other constants")
            value = e.value
        self.const_busy.discard(name)
        self.consts[name] = value
        return value

    def _const_int(self, ast, what) -> int:
        e = self._expr(ast, CONST_CTX)
        if not isinstance(e, m.Lit) or not isinstance(e.type, m.IntType):
            raise _err(f"{what} must be a constant integer", ast.loc)
        return e.value

    def _set_column(self, item):
        """Values of one tuple component (a constant or a range)."""
        if isinstance(item, P.RangeE):
            lo = self._const_int(item.lo, "a range bound")
            hi = self._const_int(item.hi, "a range bound")
            if lo > hi:
                raise _err(f"empty range {lo}..{hi}", item.loc, "write the lower bound first")
            return list(range(lo, hi + 1)), "int"
        e = self._expr(item, CONST_CTX)
        if not isinstance(e, m.Lit):
            raise _err("set elements must be constants", item.loc)
        return [e.value], _kind(e.type)

    def _set(self, ast):
        """A set AST → (frozenset of tuples, arity, column kinds). Arity None for {}."""
        if isinstance(ast, P.RangeE):
            vals, kind = self._set_column(ast)
            return frozenset((v,) for v in vals), 1, ("int",)
        if isinstance(ast, P.Name):
            d = self.decls.get(ast.name)
            if d is None:
                raise self._undefined(ast.name, ast.loc, "set")
            if d[0] != "constant":
                raise _err(f"'{ast.name}' is a {d[0]}, not a set", ast.loc,
                           "write a set {a, b, …}, a range lo..hi or the name of a set constant")
            v = self._const(ast.name, ast.loc)
            if not (isinstance(v, tuple) and v[0] == "set"):
                return frozenset({(v,)}), 1, (_kind(_value_type(v)) if not isinstance(v, str)
                                              else self.members[v].name,)
            return v[1], v[2], v[3]
        if not isinstance(ast, P.SetE):
            raise _err("expected a set: {a, b, …}, a range lo..hi or a set constant", ast.loc)
        members, arity, kinds = set(), None, None
        for item in ast.items:
            if isinstance(item, P.Name) and self.decls.get(item.name, ("",))[0] == "constant" and \
                    isinstance(self._const(item.name, item.loc), tuple):
                sub, a, k = self._set(item)
                rows = list(sub)
            elif isinstance(item, P.TupleE):
                cols = [self._set_column(c) for c in item.items]
                rows = list(itertools.product(*[c[0] for c in cols]))
                a, k = len(cols), tuple(c[1] for c in cols)
            else:
                vals, kind = self._set_column(item)
                rows = [(v,) for v in vals]
                a, k = 1, (kind,)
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
            members.update(rows)
        return frozenset(members), arity, tuple(kinds) if kinds else None

    # ------------------------------------------------------------------ types and variables

    def _type(self, ast) -> m.Type:
        if isinstance(ast, P.BoolT):
            return m.BOOL
        if isinstance(ast, P.NamedT):
            if ast.name in self.enums:
                return self.enums[ast.name]
            if ast.name == "int":
                raise _err("an integer type needs a range", ast.loc, "write lo..hi, e.g. 0..9")
            d = self.decls.get(ast.name)
            if d and d[0] == "constant":
                v = self._const(ast.name, ast.loc)
                if isinstance(v, tuple) and v[0] == "set" and v[2] == 1 and v[3] == ("int",):
                    vals = sorted(x[0] for x in v[1])
                    if vals and vals == list(range(vals[0], vals[-1] + 1)):
                        return m.IntType(vals[0], vals[-1])
            raise self._undefined(ast.name, ast.loc, "type", pool=list(self.enums) + ["bool"])
        if isinstance(ast, P.RangeT):
            lo = self._const_int(ast.lo, "a range bound")
            hi = self._const_int(ast.hi, "a range bound")
            if lo > hi:
                raise _err(f"empty range {lo}..{hi}", ast.loc, "write the lower bound first")
            return m.IntType(lo, hi)
        raise _err("expected a type", ast.loc)

    def _const_value(self, ast, t, what):
        """A constant expression of type t (checked against the domain)."""
        e = self._expr_for(ast, CONST_CTX, t)
        if not isinstance(e, m.Lit):
            raise _err(f"{what} must be a constant", ast.loc)
        if not self._compatible(e.type, t) or (isinstance(t, m.EnumType) and e.type != t):
            raise _err(f"{what} is {_tname(e.type)}, expected {_tname(t)} ({t})", ast.loc)
        if not _in_domain(e.value, t):
            raise _err(f"{what} is {_fmt(e.value)}, outside the domain {t}", ast.loc,
                       f"use a value in {t} or widen the domain")
        return e.value

    def _variable(self, d: P.VarDecl) -> m.Variable:
        t = self._type(d.type)
        if d.init is None or d.init[0] == "any":
            if d.init is not None and d.init[1] is not None:
                choices = self._choices(d.init[1], t, f"initial value of '{d.name}'")
            else:
                choices = tuple(t.values())
            return m.Variable(d.name, t, d.env, None, choices, d.loc)
        value = self._const_value(d.init[1], t, f"the initial value of '{d.name}'")
        return m.Variable(d.name, t, d.env, value, (), d.loc)

    def _choices(self, ast, t, what) -> tuple:
        members, arity, kinds = self._set(ast)
        if arity not in (None, 1):
            raise _err(f"{what}: a set of {arity}-tuples", ast.loc, "give a set of single values")
        vals = [x[0] for x in members]
        if not vals:
            raise _err(f"{what}: the set is empty", ast.loc, "give at least one value")
        for v in vals:
            if not _in_domain(v, t):
                raise _err(f"{what}: {_fmt(v)} is outside the domain {t}", ast.loc,
                           f"use values in {t}")
        order = {v: i for i, v in enumerate(t.values())}
        return tuple(sorted(set(vals), key=lambda v: order[v]))

    # ------------------------------------------------------------------ expressions

    def _expr_for(self, ast, ctx, t) -> m.Expr:
        """Like _expr, with a better message for an unknown member of an expected enum."""
        if isinstance(ast, P.Name) and isinstance(t, m.EnumType) and ast.name not in self.decls \
                and ast.name not in self.members:
            close = difflib.get_close_matches(ast.name, t.members, n=2, cutoff=0.5)
            raise _err(f"'{ast.name}' is not a member of {t.name}", ast.loc,
                       ("did you mean " + " or ".join(f"'{c}'" for c in close) + "?") if close
                       else f"{t.name} has: {', '.join(t.members)}")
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
        return m.Lit(ast.value, m.IntType(ast.value, ast.value), ast.loc)

    def _e_BoolLit(self, ast, ctx):
        return m.Lit(ast.value, m.BOOL, ast.loc)

    def _e_Name(self, ast, ctx):
        name = ast.name
        d = self.decls.get(name)
        if d is None:
            if name in self.members:
                return m.Lit(name, self.members[name], ast.loc)
            raise self._undefined(name, ast.loc)
        kind = d[0]
        if kind == "enum member":
            return m.Lit(name, self.members[name], ast.loc)
        if kind == "constant":
            v = self._const(name, ast.loc)
            if isinstance(v, tuple):
                raise _err(f"'{name}' is a set; it can only be used after `in` or `any`", ast.loc,
                           f"write e.g. `(x, y) in {name}`")
            t = self.members[v] if isinstance(v, str) else _value_type(v)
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
            if isinstance(pt, m.IntType) and table.default is None and not (
                    pt.lo <= e.type.lo and e.type.hi <= pt.hi):
                raise _err(f"argument {i + 1} of table '{f}' ranges over {e.type.lo}..{e.type.hi}, "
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
        t = e.type
        if op == "neg":
            nt = m.IntType(-t.hi, -t.lo)
            if isinstance(e, m.Lit):
                return m.Lit(-e.value, nt, loc)
        else:  # abs
            if t.lo >= 0:
                nt = t
            elif t.hi <= 0:
                nt = m.IntType(-t.hi, -t.lo)
            else:
                nt = m.IntType(0, max(-t.lo, t.hi))
            if isinstance(e, m.Lit):
                return m.Lit(abs(e.value), m.IntType(abs(e.value), abs(e.value)), loc)
        return m.Unary(op, e, nt, loc)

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
            a, b = self._expr(ast.left, ctx), self._expr(ast.right, ctx)
            if isinstance(a.type, m.TupleType) or isinstance(b.type, m.TupleType) or \
                    not self._compatible(a.type, b.type):
                raise _err(f"cannot compare {_tname(a.type)} with {_tname(b.type)}", ast.loc,
                           "both sides of == and != must have the same type")
            return self._binary(op, a, b, ast.loc)
        a = self._int(ast.left, ctx, f"'{op}'")
        b = self._int(ast.right, ctx, f"'{op}'")
        return self._binary(op, a, b, ast.loc)

    def _binary(self, op, a, b, loc):
        if op in ("and", "or", "implies", "iff", "==", "!=", "<", "<=", ">", ">="):
            if isinstance(a, m.Lit) and isinstance(b, m.Lit):
                x, y = a.value, b.value
                v = {"and": lambda: x and y, "or": lambda: x or y,
                     "implies": lambda: (not x) or y, "iff": lambda: x == y,
                     "==": lambda: x == y, "!=": lambda: x != y, "<": lambda: x < y,
                     "<=": lambda: x <= y, ">": lambda: x > y, ">=": lambda: x >= y}[op]()
                return m.Lit(bool(v), m.BOOL, loc)
            return m.Binary(op, a, b, m.BOOL, loc)
        s, t = a.type, b.type
        if op == "+":
            nt = (s.lo + t.lo, s.hi + t.hi)
        elif op == "-":
            nt = (s.lo - t.hi, s.hi - t.lo)
        elif op == "*":
            c = [s.lo * t.lo, s.lo * t.hi, s.hi * t.lo, s.hi * t.hi]
            nt = (min(c), max(c))
        elif op in ("div", "mod"):
            if t.lo <= 0 <= t.hi:
                what = "the divisor is 0" if t.lo == t.hi == 0 else f"the divisor ranges over {t}, which contains 0"
                raise _err(f"division by zero possible in '{op}': {what}", loc,
                           "make sure the divisor cannot be 0, e.g. max(d, 1)")
            if op == "div":
                c = [_trunc_div(x, y) for x in (s.lo, s.hi) for y in (t.lo, t.hi)]
                nt = (min(c), max(c))
            else:
                mm = max(abs(t.lo), abs(t.hi)) - 1
                if s.lo >= 0:
                    nt = (0, min(s.hi, mm))
                elif s.hi <= 0:
                    nt = (max(s.lo, -mm), 0)
                else:
                    nt = (max(s.lo, -mm), min(s.hi, mm))
        elif op == "min":
            nt = (min(s.lo, t.lo), min(s.hi, t.hi))
        elif op == "max":
            nt = (max(s.lo, t.lo), max(s.hi, t.hi))
        else:  # pragma: no cover
            raise AssertionError(op)
        if isinstance(a, m.Lit) and isinstance(b, m.Lit):
            x, y = a.value, b.value
            v = {"+": x + y, "-": x - y, "*": x * y, "min": min(x, y), "max": max(x, y),
                 "div": _trunc_div(x, y) if op == "div" else 0,
                 "mod": _c_mod(x, y) if op == "mod" else 0}[op]
            return m.Lit(v, m.IntType(v, v), loc)
        return m.Binary(op, a, b, m.IntType(*nt), loc)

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
        t = self._expr(ast.then, ctx)
        e = self._expr(ast.other, ctx)
        return self._ite(c, t, e, ast.loc, "if-then-else")

    def _e_CaseE(self, ast, ctx):
        arms = []  # (cond Expr | None, value Expr, loc)
        subject = None
        if ast.subject is not None:
            subject = self._expr(ast.subject, ctx)
            if isinstance(subject.type, m.TupleType):
                raise _err("case on a tuple is not supported", ast.subject.loc)
        covered = set()
        for items, value_ast, loc in ast.arms:
            if subject is None:
                if len(items) != 1 or isinstance(items[0], P.RangeE):
                    raise _err("a guard case arm has one condition", loc,
                               "write `case { cond: value, …, else: value }`")
                cond = self._bool(items[0], ctx)
            else:
                vals = []
                for it in items:
                    if isinstance(it, P.RangeE):
                        vals.extend(self._set_column(it)[0])
                        if not isinstance(subject.type, m.IntType):
                            raise _err(f"a range cannot match {_tname(subject.type)}", it.loc)
                    else:
                        e = self._expr(it, CONST_CTX)
                        if not self._compatible(e.type, subject.type):
                            raise _err(f"case value is {_tname(e.type)} but the subject is "
                                       f"{_tname(subject.type)}", it.loc)
                        if isinstance(subject.type, m.EnumType) and e.type != subject.type:
                            raise _err(f"'{e.value}' is not a {subject.type.name} value", it.loc)
                        vals.append(e.value)
                covered.update(vals)
                if len(vals) == 1:
                    cond = self._binary("==", subject, m.Lit(vals[0], _value_type(vals[0]) if not isinstance(vals[0], str) else subject.type, loc), loc)
                else:
                    cond = m.InSet((subject,), frozenset((v,) for v in vals), loc=loc)
                    if isinstance(subject, m.Lit):
                        cond = m.Lit(subject.value in vals, m.BOOL, loc)
            arms.append((cond, self._expr(value_ast, ctx), loc))
        if ast.other is not None:
            acc = self._expr(ast.other, ctx)
        else:
            exhaustive = subject is not None and not isinstance(subject.type, m.TupleType) and \
                set(subject.type.values()) <= covered
            if not exhaustive and not (arms and isinstance(arms[-1][0], m.Lit) and arms[-1][0].value):
                raise _err("case without `else` does not cover every value", ast.loc,
                           "add `else: value` as the last arm")
            cond, acc, _ = arms.pop()
        for cond, value, loc in reversed(arms):
            acc = self._ite(cond, value, acc, loc, "case")
        return acc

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
        return m.InSet(tuple(es), members, loc=ast.loc)

    # ------------------------------------------------------------------ tables

    def _table(self, d: P.TableDecl) -> m.Table:
        if d.name in self.tables:
            return self.tables[d.name]
        params = []
        for pname, ptype, ploc in d.params:
            if ptype is not None:
                params.append(self._type(ptype))
            elif pname in self.variables:
                params.append(self.variables[pname].type)
            else:
                raise _err(f"table parameter '{pname}' has no type and there is no variable '{pname}'",
                           ploc, f"write `{pname}: TYPE`, e.g. `{pname}: 0..9`")
        result = self._type(d.result)
        default = None
        if d.default is not None:
            default = self._const_value(d.default, result, f"the default of table '{d.name}'")
        rows: dict = {}
        if d.file is None:
            for key_ast, val_ast, loc in d.rows:
                if isinstance(key_ast, P.TupleE):
                    cols = [self._set_column(c) for c in key_ast.items]
                    if len(cols) != len(params):
                        raise _err(f"row key has {len(cols)} components, table '{d.name}' has "
                                   f"{len(params)} parameters", key_ast.loc)
                else:
                    if len(params) != 1:
                        raise _err(f"table '{d.name}' has {len(params)} parameters; write the key as a tuple",
                                   key_ast.loc)
                    cols = [self._set_column(key_ast)]
                for i, ((vals, kind), pt) in enumerate(zip(cols, params)):
                    for v in vals:
                        if not _in_domain(v, pt):
                            raise _err(f"key component {i + 1} = {_fmt(v)} is outside the parameter's domain {pt}",
                                       key_ast.loc, f"use keys in {pt}")
                value = self._const_value(val_ast, result, "the table value")
                for key in itertools.product(*[c[0] for c in cols]):
                    if key in rows:
                        raise _err(f"row {_fmt(key)} of table '{d.name}' is given twice", loc,
                                   "remove one of the rows")
                    rows[key] = value
        else:
            rows = self._csv(d, params, result)
        if default is None:
            total = 1
            for p in params:
                total *= len(p.values())
            if len(rows) != total:
                missing = next(k for k in itertools.product(*[p.values() for p in params]) if k not in rows)
                raise _err(f"table '{d.name}' has no row for {_fmt(missing)} "
                           f"({len(rows)} of {total} keys given)", d.loc,
                           "add the missing rows or an `else` value")
        t = m.Table(d.name, tuple(params), result, rows, default, d.loc)
        self.tables[d.name] = t
        return t

    def _parse_cell(self, text, t):
        s = text.strip()
        if isinstance(t, m.IntType):
            try:
                return int(s)
            except ValueError:
                return None
        if isinstance(t, m.BoolType):
            return {"true": True, "false": False, "TRUE": True, "FALSE": False,
                    "1": True, "0": False}.get(s)
        return s

    def _csv(self, d: P.TableDecl, params, result) -> dict:
        path = (self.base_dir / d.file)
        shown = str(path) if not Path(d.file).is_absolute() else d.file
        if not path.is_file():
            raise _err(f"table file \"{d.file}\" not found (looked for {shown})", d.file_loc,
                       "the path is relative to the model's folder")
        types = list(params) + [result]
        rows = {}
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise _err(f"cannot read table file \"{d.file}\": {exc}", d.file_loc) from None
        lines = text.splitlines()
        if not lines:
            raise _err(f"table file \"{d.file}\" is empty", d.file_loc,
                       "give a header row and one row per key")
        header = [c.strip() for c in lines[0].split(",")]
        if len(header) != len(types):
            raise _err(f"the header has {len(header)} columns, expected {len(types)} "
                       f"({len(params)} parameters and the result)", Location(shown, 1, 1))
        for lineno, line in enumerate(lines[1:], start=2):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            cells = line.split(",")
            if len(cells) != len(types):
                raise _err(f"row has {len(cells)} columns, expected {len(types)}",
                           Location(shown, lineno, 1))
            col = 1
            values = []
            for i, (cell, t) in enumerate(zip(cells, types)):
                v = self._parse_cell(cell, t)
                if v is None or not _in_domain(v, t):
                    what = header[i] or f"column {i + 1}"
                    raise _err(f"{what} = {cell.strip()!r} is outside the domain {t}",
                               Location(shown, lineno, col + len(cell) - len(cell.lstrip())),
                               f"table '{d.name}' declared {t} for this column")
                values.append(v)
                col += len(cell) + 1
            key = tuple(values[:-1])
            if key in rows:
                raise _err(f"key {_fmt(key)} is given twice", Location(shown, lineno, 1),
                           "remove one of the rows")
            rows[key] = values[-1]
        return rows

    # ------------------------------------------------------------------ formulas

    def _has_temporal(self, ast) -> bool:
        if isinstance(ast, P.PathE):
            return True
        if isinstance(ast, P.Unop) and ast.op in P.TEMPORAL_UNARY:
            return True
        if isinstance(ast, P.Binop) and ast.op in P.TEMPORAL_BINARY:
            return True
        for v in vars(ast).values():
            if isinstance(v, P.A) and self._has_temporal(v):
                return True
            if isinstance(v, list):
                for x in v:
                    if isinstance(x, P.A) and self._has_temporal(x):
                        return True
                    if isinstance(x, tuple) and any(isinstance(y, P.A) and self._has_temporal(y) for y in x):
                        return True
                    if isinstance(x, tuple):
                        for y in x:
                            if isinstance(y, list) and any(self._has_temporal(z) for z in y):
                                return True
        return False

    def _formula(self, ast, ctx, kind, under_q=False) -> F.Formula:
        """kind 'ltl' | 'ctl'. Maximal temporal-free subformulas become Atom(expr)."""
        if not self._has_temporal(ast):
            e = self._bool(ast, ctx)
            if isinstance(e, m.Lit):
                return F.TRUE if e.value else F.FALSE
            return _literal(e)
        if isinstance(ast, P.Unop) and ast.op == "not":
            return F.Not(self._formula(ast.arg, ctx, kind))
        if isinstance(ast, P.Binop) and ast.op in ("and", "or", "implies", "iff"):
            return F.BinOp(ast.op, self._formula(ast.left, ctx, kind), self._formula(ast.right, ctx, kind))
        if isinstance(ast, P.PathE):
            if kind != "ctl":
                raise _err("CTL path quantifier in an LTL formula", ast.loc,
                           "write the spec as `ctl …`, or drop A/E for LTL")
            inner = ast.inner
            ok = (isinstance(inner, P.Unop) and inner.op in P.TEMPORAL_UNARY) or (
                isinstance(inner, P.Binop) and inner.op == "U")
            if not ok:
                raise _err(f"{ast.quant}[…] needs an until inside: {ast.quant}[p U q]", ast.loc)
            return F.PathQ(ast.quant, self._formula(inner, ctx, kind, under_q=True))
        if isinstance(ast, P.Unop) and ast.op in P.TEMPORAL_UNARY:
            if kind == "ctl" and not under_q:
                raise _err(f"CTL needs a path quantifier before {ast.op}", ast.loc,
                           f"write A{ast.op} or E{ast.op}")
            return F.UnOp(ast.op, self._formula(ast.arg, ctx, kind))
        if isinstance(ast, P.Binop) and ast.op in P.TEMPORAL_BINARY:
            if kind == "ctl" and (not under_q or ast.op != "U"):
                raise _err(f"CTL needs a path quantifier around {ast.op}", ast.loc,
                           "write A[p U q] or E[p U q]")
            return F.BinOp(ast.op, self._formula(ast.left, ctx, kind), self._formula(ast.right, ctx, kind))
        raise _err("temporal operator inside a condition", ast.loc,
                   "temporal operators combine conditions with not/and/or/->; "
                   "they cannot appear inside arithmetic, comparisons, if or case")

    def _monitor(self, d) -> m.MonitorDecl:
        ctx = Ctx(f"monitor '{d.name}'")
        if isinstance(d, P.MonitorLtl):
            f = self._formula(d.formula, ctx, "ltl")
            abstracted, atoms = abstract(f)
            return m.MonitorDecl(d.name, abstracted, atoms, None, d.loc)
        path = self.base_dir / d.file
        if not path.is_file():
            raise _err(f"never claim file \"{d.file}\" not found (looked for {path})", d.file_loc,
                       "the path is relative to the model's folder")
        atoms = {}
        for pname, expr, loc in d.where:
            if pname in atoms:
                raise _err(f"predicate '{pname}' is given twice", loc)
            atoms[pname] = self._bool(expr, ctx)
        # read the claim now, so that a malformed claim or a predicate without a
        # `where` binding is reported when the model is loaded
        from ..ltl.never_claim import parse_never_claim

        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise _err(f"cannot read never claim \"{d.file}\": {exc}", d.file_loc) from None
        try:
            parse_never_claim(text, atoms=tuple(sorted(atoms)), file=str(path))
        except BtmError as exc:
            if "undeclared atom" in exc.message:
                raise _err(f"{exc.message} in never claim \"{d.file}\"", d.loc,
                           "bind every predicate of the claim: where p0 = cond, p1 = cond") from None
            raise
        return m.MonitorDecl(d.name, None, atoms, str(path), d.loc)

    # ------------------------------------------------------------------ statements

    def _stmts(self, body, owner, ctx, counter) -> tuple:
        out = []
        for s in body:
            counter[0] += 1
            sid = f"{owner}#{counter[0]}"
            if isinstance(s, P.SAssign):
                var = self._target(s.var, s.loc)
                e = self._expr_for(s.expr, ctx, var.type)
                self._assignable(e, var, s.expr.loc)
                out.append(m.Assign(sid, s.var, e, s.loc))
            elif isinstance(s, P.SChoose):
                var = self._target(s.var, s.loc)
                vals = tuple(var.type.values()) if s.values is None else self._choices(
                    s.values, var.type, f"`{s.var} := any`")
                out.append(m.Choose(sid, s.var, vals, f"{owner}.{s.var}#{counter[0]}", s.loc))
            elif isinstance(s, P.SMonitor):
                var = self._target(s.var, s.loc)
                d = self.decls.get(s.monitor)
                if d is None or d[0] != "monitor":
                    if d is None:
                        raise self._undefined(s.monitor, s.monitor_loc, "monitor", pool=list(self.monitors))
                    raise _err(f"'{s.monitor}' is a {d[0]}, not a monitor", s.monitor_loc)
                if var.type != m.VERDICT:
                    raise _err(f"monitor '{s.monitor}' writes a Verdict but '{s.var}' is {var.type}",
                               s.loc, f"declare `{s.var}: Verdict = unknown` for the verdict")
                if s.mode == "test" and s.policy is not None:
                    pass  # the policy is ignored by `test`; kept for symmetry
                self.monitor_used.add(s.monitor)
                out.append(m.MonitorStmt(sid, s.var, s.monitor, s.mode, s.policy or "no_reset", s.loc))
            elif isinstance(s, P.SIf):
                c = self._bool(s.cond, ctx)
                then = self._stmts(s.then, owner, ctx, counter)
                other = self._stmts(s.other, owner, ctx, counter)
                out.append(m.If(sid, c, then, other, s.loc))
            elif isinstance(s, P.SReturn):
                e = self._expr(s.expr, ctx)
                if e.type != m.STATUS:
                    raise _err(f"return needs a status (success, failure or running), found {_tname(e.type)}",
                               s.expr.loc, "e.g. `return if ok then success else failure`")
                out.append(m.Return(sid, e, s.loc))
        return tuple(out)

    def _target(self, name, loc) -> m.Variable:
        var = self.variables.get(name)
        if var is None:
            d = self.decls.get(name)
            if d is not None:
                raise _err(f"cannot assign to '{name}': it is a {d[0]}", loc,
                           "only blackboard and environment variables can be assigned")
            raise self._undefined(name, loc, "variable", pool=list(self.variables))
        return var

    def _assignable(self, e, var, loc):
        t = var.type
        if not self._compatible(e.type, t) or (isinstance(t, m.EnumType) and e.type != t):
            raise _err(f"'{var.name}' is {t} but the value is {_tname(e.type)}", loc,
                       f"assign {_tname(t)} to '{var.name}'")
        if isinstance(t, m.IntType):
            if isinstance(e, m.Lit):
                if not _in_domain(e.value, t):
                    raise _err(f"the constant {e.value} is outside the domain {t} of '{var.name}'", loc,
                               f"use a value in {t}")
            elif e.type.lo < t.lo or e.type.hi > t.hi:
                raise _err(f"the value can range over {e.type.lo}..{e.type.hi}, which leaves the "
                           f"domain {t} of '{var.name}'", loc,
                           f"use clamp(…, {t.lo}, {t.hi}) or widen the domain")

    # ------------------------------------------------------------------ tree

    def _tree(self, tree: P.TreeDecl, subtrees: dict) -> m.Node:
        # names for unnamed composites/decorators, in source order
        taken = set(self.decls)
        counters: dict = {}
        refs: dict = {}

        def fresh(base):
            while True:
                counters[base] = counters.get(base, 0) + 1
                n = f"{base}{counters[base]}"
                if n not in taken:
                    taken.add(n)
                    return n

        def name_nodes(t, given=None):
            if isinstance(t, P.TComposite):
                if given:
                    t.name = given
                elif t.name is None:
                    t.name = fresh(t.kind)
                else:
                    if t.name in taken:
                        raise _err(f"node name '{t.name}' is already used", t.loc, "rename the node")
                    taken.add(t.name)
                for c in t.children:
                    name_nodes(c)
            elif isinstance(t, P.TDecorator):
                if given:
                    t.name = given
                elif t.kind == "not" and isinstance(t.child, P.TRef):
                    base = f"not_{t.child.name}"
                    t.name = base if base not in taken else fresh(base + "_")
                    taken.add(t.name)
                else:
                    t.name = fresh(t.arg if t.kind == "force" else "inverter" if t.kind == "not" else t.kind)
                name_nodes(t.child)
            elif isinstance(t, P.TRef):
                d = self.decls.get(t.name)
                if d is None:
                    raise self._undefined(t.name, t.loc, "node",
                                          pool=[k for k, v in self.decls.items()
                                                if v[0] in ("check", "env_check", "action", "subtree")])
                if d[0] not in ("check", "env_check", "action", "subtree"):
                    raise _err(f"'{t.name}' is a {d[0]}, not a node", t.loc,
                               "tree leaves are checks, env_checks, actions or subtrees")
                if d[0] != "subtree":
                    if t.name in refs:
                        raise _err(f"node '{t.name}' is used twice (first at {refs[t.name]})", t.loc,
                                   f"declare `subtree NAME = …` to reuse a part of the tree")
                    refs[t.name] = t.loc

        for d in self.ast.decls:
            if isinstance(d, P.TreeDecl):
                name_nodes(d.root)
            elif isinstance(d, P.SubtreeDecl):
                name_nodes(d.root, given=d.name if not isinstance(d.root, P.TRef) else None)

        counts: dict = {}

        def new_id(name):
            counts[name] = counts.get(name, 0) + 1
            nid = name if counts[name] == 1 else f"{name}@{counts[name]}"
            self.node_ids.setdefault(name, []).append(nid)
            self.all_ids.add(nid)
            return nid

        stack = []

        def expand(t, alias=None) -> m.Node:
            if isinstance(t, P.TRef):
                kind, d, _ = self.decls[t.name]
                if kind == "subtree":
                    if t.name in stack:
                        raise _err(f"subtree '{t.name}' contains itself", t.loc,
                                   " -> ".join(stack + [t.name]))
                    stack.append(t.name)
                    node = expand(d.root, alias=t.name)
                    stack.pop()
                    if isinstance(d.root, P.TRef):  # a subtree that is just a leaf: alias its name
                        self.node_ids.setdefault(t.name, []).append(node.id)
                    return node
                nid = new_id(t.name)
                if kind in ("check", "env_check"):
                    cond = self._leaf_check(d)
                    return m.Check(nid, t.name, cond, kind == "env_check", d.loc)
                body = self._leaf_action(d)
                if nid != t.name:
                    body = _rename_stmts(body, t.name, nid)
                return m.Action(nid, t.name, body, d.loc)
            if isinstance(t, P.TComposite):
                memory, policy = False, None
                for word, loc in t.mods:
                    if word == "memory":
                        if memory:
                            raise _err("`memory` is given twice", loc)
                        memory = True
                    else:
                        if t.kind != "parallel":
                            raise _err(f"`{word}` is a parallel policy; {t.kind} has none", loc,
                                       "remove it or use `parallel`")
                        if policy:
                            raise _err("a second parallel policy", loc, "keep one of them")
                        policy = word
                nid = new_id(t.name)
                kids = tuple(expand(c) for c in t.children)
                if not kids:
                    raise _err(f"{t.kind} '{t.name}' has no children", t.loc, "add at least one child")
                if t.kind == "sequence":
                    return m.Sequence(nid, t.name, kids, memory, t.loc)
                if t.kind == "selector":
                    return m.Selector(nid, t.name, kids, memory, t.loc)
                return m.Parallel(nid, t.name, kids, policy or "success_on_all", memory, t.loc)
            if isinstance(t, P.TDecorator):
                nid = new_id(t.name)
                child = expand(t.child)
                if t.kind in ("inverter", "not"):
                    return m.Inverter(nid, t.name, child, t.loc)
                if t.kind == "force":
                    src, dst = t.arg.split("_is_")
                    return m.Force(nid, t.name, child, src, dst, t.loc)
                if t.kind == "repeat":
                    n = self._const_int(t.arg, "the repeat count")
                    if n < 1:
                        raise _err(f"repeat count {n} must be at least 1", t.arg.loc,
                                   "write `repeat N child` with N >= 1")
                    return m.Repeat(nid, t.name, child, n, t.loc)
                return m.OneShot(nid, t.name, child, t.loc)
            raise _err("expected a tree node", t.loc)

        return expand(tree.root)

    def _leaf_check(self, d: P.CheckDecl) -> m.Expr:
        if d.name not in self.leaf_cache:
            what = f"env_check '{d.name}'" if d.env else f"check '{d.name}'"
            self.leaf_cache[d.name] = self._bool(d.expr, Ctx(what, env=d.env))
        return self.leaf_cache[d.name]

    def _leaf_action(self, d: P.ActionDecl) -> tuple:
        if d.name not in self.leaf_cache:
            self.leaf_cache[d.name] = self._stmts(d.body, d.name, Ctx(f"action '{d.name}'"), [0])
        return self.leaf_cache[d.name]

    # ------------------------------------------------------------------ specs and views

    def _spec(self, s: P.SpecDecl) -> m.Spec:
        ctx = Ctx(f"spec '{s.name}'", status=True)
        if s.kind == "invariant":
            if self._has_temporal(s.formula):
                raise _err("an invariant is a condition without temporal operators", s.formula.loc,
                           f"write `spec {s.name} = ltl …` for a temporal property")
            return m.Spec(s.name, "invariant", expr=self._bool(s.formula, ctx), loc=s.loc)
        f = self._formula(s.formula, ctx, s.kind)  # CTL structure is enforced while building
        return m.Spec(s.name, s.kind, formula=f, loc=s.loc)

    def _view(self, v: P.ViewDecl) -> dict:
        out = {}
        ctx = Ctx(f"view '{v.name}'", status=True)
        for key, val, loc in v.items:
            if key in out:
                raise _err(f"view key '{key}' is given twice", loc)
            if isinstance(val, (P.SetE, P.RangeE)) or (
                    isinstance(val, P.Name) and self.decls.get(val.name, ("",))[0] == "constant"
                    and isinstance(self._const(val.name, val.loc), tuple)):
                out[key] = self._set(val)[0]
                continue
            e = self._expr(val, ctx)
            out[key] = e.value if isinstance(e, m.Lit) else e
        return out


def _rename_stmts(stmts, old, new) -> tuple:
    out = []
    for s in stmts:
        sid = new + s.id[len(old):] if s.id.startswith(old + "#") else s.id
        if isinstance(s, m.If):
            out.append(replace(s, id=sid, then=_rename_stmts(s.then, old, new),
                               other=_rename_stmts(s.other, old, new)))
        elif isinstance(s, m.Choose):
            choice = new + s.choice[len(old):] if s.choice.startswith(old + ".") else s.choice
            out.append(replace(s, id=sid, choice=choice))
        else:
            out.append(replace(s, id=sid))
    return tuple(out)


def check(ast: P.ModelAst, file: str, base_dir: Path) -> m.Model:
    """Check a parsed model and build the `Model`."""
    return Checker(ast, file, base_dir).run()
