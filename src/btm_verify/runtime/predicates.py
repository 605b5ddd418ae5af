"""Compile checked DSL expressions (dsl.model.Expr) to Python or C99 source text.

Two small compilers share one interval analysis:

* `PyExpr` turns an Expr into a Python expression. Values are model values
  (ints, bools, enum members as str). Constant sets and tables become
  module-level constants collected in `PyExpr.decls`.
* `CExpr` turns an Expr into a C99 expression over `int`. Booleans are 0/1,
  enum members their index in `EnumType.members` (macros
  `BTM_<ENUM>_<MEMBER>` in the header). Set membership and table lookups
  become static helper functions over constant arrays:

  - `(e1, …, ek) in S`: when the product of the elements' value ranges
    (found by interval analysis) has at most `BITSET_LIMIT` points, a flat
    bitset indexed by the mixed-radix offset of the tuple (one bounds check
    per element, one load, one shift: constant time). The 50×50 dense
    collision set is 2 500 bits = 40 words. Otherwise a sorted array and a
    binary search.
  - `table(a1, …, ak)`: a flat array over the parameter domains (at most
    `TABLE_LIMIT` entries), keys outside the domain give the default.

Semantics follow semantics/operators.py: `div` truncates toward zero and `mod` has
the dividend's sign (C's `/` and `%`; Python needs helpers).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..dsl.model import (
    Binary,
    BoolType,
    EnumType,
    Expr,
    Ite,
    InSet,
    IntType,
    Lit,
    NodeStatus,
    TableCall,
    Unary,
    Var,
    VariablesRead,
    subexpressions,
)
from ..errors import BtmError
from ..semantics import BOOL_RESULT, ExprVisitor, intervals
from ..semantics import PY_HELPERS as SEMANTICS_PY_HELPERS
from .c_names import c_ident, enum_macros

BITSET_LIMIT = 1 << 20  # bits (128 KB of table at most)
TABLE_LIMIT = 1 << 20  # entries


# --------------------------------------------------------------------------- analysis


class _RuntimeReads(VariablesRead):
    """Variables read; a node-status atom is an error (a runtime monitor sees no tick)."""

    def visit_NodeStatus(self, e):
        raise BtmError("node-status atoms cannot be used in a runtime monitor", getattr(e, "loc", None))


def variables_read(exprs) -> list[Var]:
    """The distinct variables the expressions read, in order of first appearance."""
    v = _RuntimeReads()
    for e in exprs:
        v.visit(e)
    return list(v.vars.values())


def encode(value, typ) -> int:
    """A model value as the C int that represents it."""
    if isinstance(typ, EnumType):
        return typ.members.index(value)
    if isinstance(typ, BoolType):
        return int(bool(value))
    return int(value)


def type_range(typ) -> tuple[int, int]:
    if isinstance(typ, IntType):
        return typ.lo, typ.hi
    if isinstance(typ, BoolType):
        return 0, 1
    if isinstance(typ, EnumType):
        return 0, len(typ.members) - 1
    raise BtmError(f"no finite range for type {typ}")


def value_range(e: Expr) -> tuple[int, int]:
    """A sound interval [lo, hi] of the C encoding of e's value."""
    return _RANGE.visit(e)


class _Range(ExprVisitor):
    """value_range, one method per expression kind (semantics.intervals does the arithmetic)."""

    def generic_visit(self, e, *args, **kw):
        raise BtmError(f"cannot compile expression {type(e).__name__}")

    def visit_Lit(self, e: Lit):
        v = encode(e.value, e.type)
        return v, v

    def visit_Var(self, e: Var):
        return type_range(e.type)

    def visit_Unary(self, e: Unary):
        if e.op == "not":
            return intervals.BOOL
        if e.op in intervals.UNARY:
            return intervals.UNARY[e.op](self.visit(e.arg))
        raise BtmError(f"unknown unary operator {e.op}")

    def visit_Binary(self, e: Binary):
        if e.op in BOOL_RESULT:
            return intervals.BOOL
        if e.op in intervals.ARITH:
            return intervals.ARITH[e.op](self.visit(e.left), self.visit(e.right))
        raise BtmError(f"unknown binary operator {e.op}")

    def visit_Ite(self, e: Ite):
        a, b = self.visit(e.then), self.visit(e.other)
        return min(a[0], b[0]), max(a[1], b[1])

    def visit_InSet(self, e: InSet):
        return 0, 1

    def visit_TableCall(self, e: TableCall):
        if isinstance(e.type, IntType):
            return e.type.lo, e.type.hi
        return type_range(e.type)


_RANGE = _Range()


# --------------------------------------------------------------------------- Python


_PY_BIN = {"+": "+", "-": "-", "*": "*", "==": "==", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}

PY_HELPERS = SEMANTICS_PY_HELPERS  # C div/mod for generated Python, defined in semantics/


@dataclass
class PyExpr(ExprVisitor):
    """Expr → Python expression text. `var(name)` renders a variable read."""

    var: object = lambda name: f"v[{name!r}]"
    prefix: str = "_"
    decls: list = field(default_factory=list)  # module-level constant definitions
    helpers: set = field(default_factory=set)
    _consts: dict = field(default_factory=dict)

    def _const(self, key, make) -> str:
        if key not in self._consts:
            name = f"{self.prefix}C{len(self._consts)}"
            self._consts[key] = name
            self.decls.append(f"{name} = {make()}")
        return self._consts[key]

    def helper_source(self) -> str:
        out = []
        if "_mod" in self.helpers:
            self.helpers.add("_div")
        for h in ("_div", "_mod"):
            if h in self.helpers:
                out.append(PY_HELPERS[h])
        return "\n".join(out)

    def __call__(self, e: Expr) -> str:
        return self.compile(e)

    def compile(self, e: Expr) -> str:
        return self.visit(e)

    def generic_visit(self, e, *args, **kw):
        raise BtmError(f"cannot compile {type(e).__name__} to Python")

    def visit_Lit(self, e: Lit) -> str:
        return repr(e.value)

    def visit_Var(self, e: Var) -> str:
        return self.var(e.name)

    def visit_Unary(self, e: Unary) -> str:
        c = self.visit
        if e.op == "not":
            return f"(not {c(e.arg)})"
        if e.op == "neg":
            return f"(-{c(e.arg)})"
        if e.op == "abs":
            return f"abs({c(e.arg)})"
        return self.generic_visit(e)

    def visit_Binary(self, e: Binary) -> str:
        a, b = self.visit(e.left), self.visit(e.right)
        op = e.op
        if op in _PY_BIN:
            return f"({a} {_PY_BIN[op]} {b})"
        if op == "and":
            return f"({a} and {b})"
        if op == "or":
            return f"({a} or {b})"
        if op == "implies":
            return f"((not {a}) or {b})"
        if op == "iff":
            return f"(bool({a}) == bool({b}))"
        if op in ("min", "max"):
            return f"{op}({a}, {b})"
        if op == "div":
            self.helpers.add("_div")
            return f"_div({a}, {b})"
        if op == "mod":
            self.helpers.add("_mod")
            return f"_mod({a}, {b})"
        return self.generic_visit(e)

    def visit_Ite(self, e: Ite) -> str:
        c = self.visit
        return f"({c(e.then)} if {c(e.cond)} else {c(e.other)})"

    def visit_InSet(self, e: InSet) -> str:
        c = self.visit
        k = len(e.elems)
        if k == 1:
            members = sorted({m[0] for m in e.members}, key=repr)
            name = self._const(("set", e.members), lambda: f"frozenset({members!r})")
            return f"({c(e.elems[0])} in {name})"
        members = sorted(e.members, key=repr)
        name = self._const(("set", e.members), lambda: f"frozenset({members!r})")
        return f"(({', '.join(c(x) for x in e.elems)}) in {name})"

    def visit_TableCall(self, e: TableCall) -> str:
        raise BtmError("tables are compiled by PyStatements (need the Model)")

    def visit_NodeStatus(self, e: NodeStatus) -> str:
        raise BtmError("node-status atoms are only allowed in specs", getattr(e, "loc", None))


class PyModelExpr(PyExpr):
    """PyExpr that also knows the model's tables (for the py_trees build)."""

    def __init__(self, tables: dict, **kw):
        super().__init__(**kw)
        self.tables = tables

    def visit_TableCall(self, e: TableCall) -> str:
        t = self.tables[e.table]
        name = self._const(("table", e.table), lambda: repr(dict(sorted(t.rows.items(), key=repr))))
        key = "(" + ", ".join(self.visit(a) for a in e.args) + ",)"
        if t.default is None:
            return f"{name}[{key}]"
        return f"{name}.get({key}, {t.default!r})"


# --------------------------------------------------------------------------- C


def enum_macro(enum: EnumType, member: str) -> str:
    """The index macro of one member, collisions inside its own enum resolved
    (`CExpr.plan` also resolves those between the enums of one header)."""
    return enum_macros([enum])[(enum.name, member)]


def enum_types(exprs) -> list[EnumType]:
    """Every enum type the expressions use (variables, literals, set elements), in order."""
    found: dict[str, EnumType] = {}
    for e in exprs:
        for x in subexpressions(e):
            t = getattr(x, "type", None)
            if isinstance(t, EnumType):
                found.setdefault(t.name, t)
    return list(found.values())


_C_BIN = {"+": "+", "-": "-", "*": "*", "div": "/", "mod": "%", "<": "<", "<=": "<=", ">": ">", ">=": ">=",
          "==": "==", "!=": "!="}


def _mixed_radix(sizes) -> tuple[int, list[int]]:
    """(number of points, stride of each digit) of the row-major flat index over `sizes`."""
    strides = []
    acc = 1
    for s in reversed(sizes):
        strides.append(acc)
        acc *= s
    strides.reverse()
    return acc, strides


@dataclass
class CExpr(ExprVisitor):
    """Expr → C99 expression text over ints. `var(name)` renders a variable read
    (already normalised: booleans 0/1, enums as member index)."""

    prefix: str
    var: object = lambda name: f"v->{c_ident(name)}"
    tables: dict = field(default_factory=dict)
    decls: list = field(default_factory=list)  # static helper definitions (C source)
    enums: dict = field(default_factory=dict)  # EnumType name -> EnumType (for the header macros)
    _helpers: dict = field(default_factory=dict)
    uses_minmax: bool = False
    macros: dict = field(default_factory=dict)  # (enum name, member) -> macro, see plan()

    def plan(self, exprs, types=()) -> None:
        """Name the enum macros of every enum the expressions (and `types`) use, so that
        no two members of one header share a macro (c_names.enum_macros)."""
        enums = {t.name: t for t in enum_types(exprs)}
        enums.update((t.name, t) for t in types if isinstance(t, EnumType))
        self.macros = enum_macros(enums.values())

    def macro(self, enum: EnumType, member: str) -> str:
        return self.macros.get((enum.name, member)) or enum_macro(enum, member)

    def _helper(self, key, make) -> str:
        if key not in self._helpers:
            name = f"{self.prefix}_h{len(self._helpers)}"
            self._helpers[key] = name
            self.decls.append(make(name))
        return self._helpers[key]

    def __call__(self, e: Expr) -> str:
        return self.compile(e)

    def compile(self, e: Expr) -> str:
        return self.visit(e)

    def generic_visit(self, e, *args, **kw):
        raise BtmError(f"cannot compile {type(e).__name__} to C")

    def visit_Lit(self, e: Lit) -> str:
        if isinstance(e.type, EnumType):
            self.enums[e.type.name] = e.type
            return self.macro(e.type, e.value)
        if isinstance(e.type, BoolType):
            return "1" if e.value else "0"
        return str(int(e.value)) if int(e.value) >= 0 else f"({int(e.value)})"

    def visit_Var(self, e: Var) -> str:
        if isinstance(e.type, EnumType):
            self.enums[e.type.name] = e.type
        return self.var(e.name)

    def visit_Unary(self, e: Unary) -> str:
        c = self.visit
        if e.op == "not":
            return f"(!{c(e.arg)})"
        if e.op == "neg":
            return f"(-{c(e.arg)})"
        if e.op == "abs":
            a = c(e.arg)
            self.uses_minmax = True
            return f"btm_abs({a})"
        return self.generic_visit(e)

    def visit_Binary(self, e: Binary) -> str:
        a, b = self.visit(e.left), self.visit(e.right)
        op = e.op
        if op in ("==", "!=") and isinstance(e.left.type, BoolType):
            return f"((!{a}) {op} (!{b}))"
        if op in _C_BIN:
            return f"({a} {_C_BIN[op]} {b})"
        if op == "and":
            return f"({a} && {b})"
        if op == "or":
            return f"({a} || {b})"
        if op == "implies":
            return f"((!{a}) || {b})"
        if op == "iff":
            return f"((!{a}) == (!{b}))"
        if op in ("min", "max"):
            self.uses_minmax = True
            return f"btm_{op}({a}, {b})"
        return self.generic_visit(e)

    def visit_Ite(self, e: Ite) -> str:
        c = self.visit
        return f"({c(e.cond)} ? {c(e.then)} : {c(e.other)})"

    def visit_InSet(self, e: InSet) -> str:
        name = self._helper(("set", tuple(x.type for x in e.elems), tuple(value_range(x) for x in e.elems),
                             e.members), lambda n: self._set_helper(n, e))
        return f"{name}({', '.join(self.visit(x) for x in e.elems)})"

    def visit_TableCall(self, e: TableCall) -> str:
        t = self.tables.get(e.table)
        if t is None:
            raise BtmError(f"table {e.table} unknown to the C compiler")
        name = self._helper(("table", e.table), lambda n: self._table_helper(n, t))
        return f"{name}({', '.join(self.visit(x) for x in e.args)})"

    def visit_NodeStatus(self, e: NodeStatus) -> str:
        raise BtmError("node-status atoms are only allowed in specs", getattr(e, "loc", None))

    # -- helpers

    def _set_helper(self, name: str, e: InSet) -> str:
        k = len(e.elems)
        types = [x.type for x in e.elems]
        for t in types:
            if isinstance(t, EnumType):
                self.enums[t.name] = t
        ranges = [value_range(x) for x in e.elems]
        sizes = [hi - lo + 1 for lo, hi in ranges]
        params = ", ".join(f"int a{i}" for i in range(k))
        points, strides = _mixed_radix(sizes)
        enc = [tuple(encode(v, t) for v, t in zip(m, types)) for m in e.members]
        if points <= BITSET_LIMIT:
            words = [0] * ((points + 63) // 64 or 1)
            n_in = 0
            for m in enc:
                if all(lo <= v <= hi for v, (lo, hi) in zip(m, ranges)):
                    idx = sum((v - lo) * st for v, (lo, _), st in zip(m, ranges, strides))
                    words[idx >> 6] |= 1 << (idx & 63)
                    n_in += 1
            body = []
            for i, ((lo, _), s) in enumerate(zip(ranges, sizes)):
                off = f"a{i}" if lo == 0 else f"a{i} - ({lo})"
                body.append(f"    unsigned i{i} = (unsigned)({off});")
            cond = " || ".join(f"i{i} >= {s}u" for i, s in enumerate(sizes))
            body.append(f"    if ({cond}) return 0;")
            idx = " + ".join(f"i{i}" if st == 1 else f"i{i} * {st}u" for i, st in enumerate(strides))
            body.append(f"    {{ unsigned ix = {idx};")
            body.append(f"      return (int)(({name}_bits[ix >> 6] >> (ix & 63u)) & 1u); }}")
            lines = []
            for i in range(0, len(words), 4):
                lines.append("    " + ", ".join(f"0x{w:016x}u" for w in words[i:i + 4]))
            dims = " x ".join(str(s) for s in sizes)
            return (f"/* {k}-tuple membership, {len(e.members)} members ({n_in} in range), bitset over {dims} */\n"
                    f"static const uint64_t {name}_bits[{len(words)}] = {{\n" + ",\n".join(lines) + "\n};\n"
                    f"static int {name}({params}) {{\n" + "\n".join(body) + "\n}\n")
        # large domains: sorted array + binary search
        rows = sorted(set(enc))
        data = ",\n".join("    {" + ", ".join(str(v) for v in r) + "}" for r in rows) or "    {0}"
        cmp_code = "\n".join(
            f"        {'else ' if i else ''}if (a{i} != {name}_rows[mid][{i}]) c = a{i} < {name}_rows[mid][{i}] ? -1 : 1;"
            for i in range(k))
        return (f"static const int {name}_rows[{max(len(rows), 1)}][{k}] = {{\n{data}\n}};\n"
                f"static int {name}({params}) {{\n"
                f"    int lo = 0, hi = {len(rows)} - 1;\n"
                f"    while (lo <= hi) {{\n        int mid = (lo + hi) / 2, c = 0;\n{cmp_code}\n"
                f"        if (c == 0) return 1;\n        if (c < 0) hi = mid - 1; else lo = mid + 1;\n    }}\n"
                f"    return 0;\n}}\n")

    def _table_helper(self, name: str, t) -> str:
        ranges = [type_range(p) for p in t.params]
        sizes = [hi - lo + 1 for lo, hi in ranges]
        n, strides = _mixed_radix(sizes)
        if n > TABLE_LIMIT:
            raise BtmError(f"table {t.name} has {n} keys; too large for a C lookup array")
        for p in t.params:
            if isinstance(p, EnumType):
                self.enums[p.name] = p
        if isinstance(t.result, EnumType):
            self.enums[t.result.name] = t.result
        default = 0 if t.default is None else encode(t.default, t.result)
        flat = [default] * n
        for key, val in t.rows.items():
            ks = [encode(v, p) for v, p in zip(key, t.params)]
            if all(lo <= v <= hi for v, (lo, hi) in zip(ks, ranges)):
                flat[sum((v - lo) * st for v, (lo, _), st in zip(ks, ranges, strides))] = encode(val, t.result)
        lo_v, hi_v = min(flat), max(flat)
        ctype = "int8_t" if -128 <= lo_v and hi_v <= 127 else "int16_t" if -32768 <= lo_v and hi_v <= 32767 else "int32_t"
        k = len(t.params)
        params = ", ".join(f"int a{i}" for i in range(k))
        body = [f"    unsigned i{i} = (unsigned)(a{i} - ({lo}));" for i, (lo, _) in enumerate(ranges)]
        cond = " || ".join(f"i{i} >= {s}u" for i, s in enumerate(sizes))
        body.append(f"    if ({cond}) return {default};")
        idx = " + ".join(f"i{i} * {st}u" for i, st in enumerate(strides))
        body.append(f"    return {name}_data[{idx}];")
        data = ",\n".join("    " + ", ".join(str(v) for v in flat[i:i + 24]) for i in range(0, n, 24))
        return (f"static const {ctype} {name}_data[{n}] = {{\n{data}\n}};\n"
                f"static int {name}({params}) {{\n" + "\n".join(body) + "\n}\n")

    def prelude(self) -> str:
        if not self.uses_minmax:
            return ""
        return ("static inline int btm_min(int a, int b) { return a < b ? a : b; }\n"
                "static inline int btm_max(int a, int b) { return a > b ? a : b; }\n"
                "static inline int btm_abs(int a) { return a < 0 ? -a : a; }\n")
