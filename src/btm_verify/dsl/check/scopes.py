"""Names, constants, types and variables: the checker's symbol table.

One namespace holds constants, enums and their members, variables, defines,
tables, monitors, checks, actions and subtrees (specs and views have their
own). `Scopes` owns the state every other part of the checker reads.
"""
from __future__ import annotations

import difflib
from pathlib import Path

from .. import ast_nodes as P
from .. import model as m
from ..grammar import reserved_words
from ..limits import check_int, check_size
from ..valueset import ValueSet, box_minus
from .common import CONST_CTX, RESERVED, _a, _err, _fmt, _in_domain, _tname, domain_values, type_column


class Scopes:
    """Declared names and their meaning; constants evaluated on first use."""

    def __init__(self, ast: P.ModelAst, file: str, base_dir: Path):
        self.ast = ast
        self.file = file
        self.base_dir = base_dir
        self.decls: dict = {}  # name -> (kind, decl AST)
        self.consts: dict = {}  # name -> value (int|bool|str|('set', frozenset, arity, kinds))
        self.const_busy: set = set()
        self.enums: dict = {"Status": m.STATUS, "Verdict": m.VERDICT}
        self.members: dict = {}  # member -> EnumType (the first enum that has it)
        self.member_of: dict = {}  # member -> every enum that has it (enums.py)
        self.member_decl: dict = {}  # member of a user enum -> (enum name, loc)
        self.const_types: dict = {}  # enum-valued constant -> its EnumType
        for t in (m.STATUS, m.VERDICT):
            for mem in t.members:
                self.members[mem] = t
                self.member_of[mem] = (t,)
        self.variables: dict = {}
        self.define_busy: list = []
        self.tables: dict = {}
        self.monitors: dict = {}
        self.monitor_used: set = set()
        self.leaf_cache: dict = {}
        self.node_ids: dict = {}  # name -> list of ids (expansion order)
        self.all_ids: set = set()
        self.narrow: dict = {}  # variable -> interval proven here (narrowing.py)

    def _declare(self, name, kind, decl, loc):
        if name in reserved_words():
            raise _err(f"'{name}' is a reserved word and cannot be used as a name", loc,
                       "choose another name")
        if name in RESERVED:
            raise _err(f"'{name}' is a built-in name and cannot be declared", loc,
                       "choose another name")
        if name in self.members and name not in self.decls and name not in self.member_decl:
            raise _err(f"'{name}' is already a member of the built-in enum "
                       f"{self.members[name].name}", loc, "choose another name")
        if name in self.member_decl:
            enum, at = self.member_decl[name]
            raise _err(f"'{name}' is already a member of enum {enum} at {at}", loc, "rename one of them")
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
            if isinstance(e.type, m.EnumType):
                self.const_types[name] = e.type
        self.const_busy.discard(name)
        self.consts[name] = value
        return value

    def _const_int(self, ast, what) -> int:
        if isinstance(ast, P.Num):  # fast path for the bounds of written ranges
            return check_int(ast.value, ast.loc, what)
        e = self._expr(ast, CONST_CTX)
        if not isinstance(e, m.Lit) or not isinstance(e.type, m.IntType):
            raise _err(f"{what} must be a constant integer", ast.loc)
        return check_int(e.value, ast.loc, what)

    def _type(self, ast) -> m.Type:
        if isinstance(ast, P.BoolT):
            return m.BOOL
        if isinstance(ast, P.SetT):
            return self._set_type(ast)  # initial.py
        if isinstance(ast, P.NamedT):
            if ast.name in self.enums:
                return self.enums[ast.name]
            if ast.name == "int":
                raise _err("an integer type needs a range", ast.loc, "write lo..hi, e.g. 0..9")
            d = self.decls.get(ast.name)
            if d and d[0] == "constant":
                v = self._const(ast.name, ast.loc)
                if isinstance(v, tuple) and v[0] == "set" and v[2] == 1 and v[3] == ("int",):
                    span = v[1].as_span()
                    if span is not None:
                        check_size(span[1] - span[0] + 1, ast.loc, f"the type {ast.name}")
                        return m.IntType(*span)
                    return self._set_type(P.SetT(P.Name(ast.name, ast.loc), ast.loc))  # a set domain (initial.py)
            raise self._undefined(ast.name, ast.loc, "type", pool=list(self.enums) + ["bool"])
        if isinstance(ast, P.RangeT):
            lo = self._const_int(ast.lo, "a range bound")
            hi = self._const_int(ast.hi, "a range bound")
            if lo > hi:
                raise _err(f"empty range {lo}..{hi}", ast.loc, "write the lower bound first")
            check_size(hi - lo + 1, ast.loc, f"the domain {lo}..{hi}")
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
                choices = domain_values(t)
            return m.Variable(d.name, t, d.env, None, choices, d.loc)
        value = self._const_value(d.init[1], t, f"the initial value of '{d.name}'")
        return m.Variable(d.name, t, d.env, value, (), d.loc)

    def _choices(self, ast, t, what):
        """The values of a set for `any`, in the domain's order: a `range` when
        they are one interval of integers, else a tuple. Every value must be
        in the domain `t`; nothing is enumerated beyond the domain."""
        with self._hinting(t):
            members, arity, kinds = self._set(ast)
        if arity not in (None, 1):
            raise _err(f"{what}: a set of {arity}-tuples", ast.loc, "give a set of single values")
        if not len(members):
            raise _err(f"{what}: the set is empty", ast.loc, "give at least one value")
        inside = members.meet_box((type_column(t),))
        if len(inside) != len(members):
            bad = next(iter(ValueSet.build(1, [p for b in members.boxes for p in box_minus(b, (type_column(t),))],
                                           [x for x in members.points if x not in inside])))[0]
            raise _err(f"{what}: {_fmt(bad)} is outside the domain {t}", ast.loc,
                       f"use values in {t}")
        sparse = getattr(t, "sparse", None)
        if sparse is not None:  # a set domain (initial.py): every value must be one of it
            bad = next((x[0] for x in inside if x[0] not in sparse), None) if len(inside) <= len(sparse) else \
                next(x[0] for x in inside if x[0] not in sparse)
            if bad is not None:
                raise _err(f"{what}: {bad} is outside the domain {t}", ast.loc, f"use values in {t}")
        span = inside.as_span()
        if span is not None:
            return range(span[0], span[1] + 1)
        order = {v: i for i, v in enumerate(t.values())} if not isinstance(t, m.IntType) else None
        return tuple(sorted((x[0] for x in inside), key=(lambda v: v) if order is None else order.__getitem__))
