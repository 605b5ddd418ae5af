"""BehaVerify code statements (prefix s-expressions) to .bt expressions.

`(add, a, b)` -> `(a + b)`, `(eq, x, 'left')` -> `(x == left)`, temporal
functions to G/F/X/U/R and CTL's AG/EX/A[..U..]. Compile-time parts are
evaluated here, as BehaVerify does: constants, `loop` / `case_loop` (expanded
over their constant domain), indexes into static DEFINE arrays and constant
indexes into arrays (one .bt variable per element). Anything without a .bt
counterpart (reals, past-time LTL, bounded operators, hypersafety traces)
is a located BtmError naming the construct.
"""
from __future__ import annotations

from ..errors import BtmError, Location
from ..semantics import EvalError, c_div, c_mod

INFIX = {"add": "+", "sub": "-", "mult": "*", "idiv": "div", "mod": "mod", "and": "and",
         "or": "or", "implies": "->", "equivalent": "<->", "xor": "!=", "xnor": "==",
         "eq": "==", "neq": "!=", "lte": "<=", "gte": ">=", "lt": "<", "gt": ">"}
PREFIX = {"not": "not", "next": "X", "globally": "G", "finally": "F",
          "exists_globally": "EG", "exists_next": "EX", "exists_finally": "EF",
          "always_globally": "AG", "always_next": "AX", "always_finally": "AF"}
BINARY_TEMPORAL = {"until": "U", "release": "R"}
CTL_UNTIL = {"exists_until": "E", "always_until": "A"}
CALLS = {"abs": "abs", "max": "max", "min": "min", "count": "count"}
NO_COUNTERPART = {
    "sin": "real arithmetic", "cos": "real arithmetic", "exp": "real arithmetic",
    "tan": "real arithmetic", "ln": "real arithmetic", "rdiv": "real division",
    "floor": "real arithmetic", "previous": "past-time LTL", "not_previous_not": "past-time LTL",
    "historically": "past-time LTL", "once": "past-time LTL", "since": "past-time LTL",
    "triggered": "past-time LTL",
}
_EVAL = {
    "add": lambda a: a[0] + a[1] if len(a) == 2 else sum(a), "sub": lambda a: a[0] - a[1],
    "mult": lambda a: a[0] * a[1], "neg": lambda a: -a[0], "abs": lambda a: abs(a[0]),
    "max": max, "min": min, "eq": lambda a: a[0] == a[1], "neq": lambda a: a[0] != a[1],
    "lte": lambda a: a[0] <= a[1], "gte": lambda a: a[0] >= a[1], "lt": lambda a: a[0] < a[1],
    "gt": lambda a: a[0] > a[1], "and": all, "or": any, "not": lambda a: not a[0],
    "if": lambda a: a[1] if a[0] else a[2],
    "idiv": lambda a: c_div(a[0], a[1]), "mod": lambda a: c_mod(a[0], a[1]),
}


class NotConstant(Exception):
    """Raised by Exprs.value when a code statement is not a compile-time constant."""


class Exprs:
    """Expression translation; subclasses provide `name_of`, `variable_text` and the tables below."""

    def __init__(self, file: str):
        self.file = file
        self.consts: dict = {}        # BehaVerify constant -> Python value
        self.loops: dict = {}         # loop variable -> int currently bound
        self.static: dict = {}        # static DEFINE array -> list of element texts
        self.static_values: dict = {}  # static DEFINE array -> list of Python values
        self.in_spec = False

    # -- errors and locations
    def loc(self, obj) -> Location:
        at = obj.get("_at") if isinstance(obj, dict) else None
        return Location(self.file, at[0], at[1]) if at else Location(self.file, 1, 1)

    def fail(self, obj, what: str, hint: str = "rewrite that part of the model by hand"):
        raise BtmError(f"{what} has no counterpart in .bt", self.loc(obj), hint)

    # -- constants
    def value(self, cs):
        """The compile-time value of code statement `cs` (int/bool/str), else NotConstant."""
        if isinstance(cs, _Closure):
            saved, self.loops = self.loops, dict(cs.loops)
            try:
                return self.value(cs.cs)
            finally:
                self.loops = saved
        if cs.get("code_statement"):
            return self.value(cs["code_statement"])
        if cs.get("atom"):
            return self._atom_value(cs)
        f = cs["function_call"]
        name = f["function_name"]
        if name == "index":
            arr = f["to_index"]["atom"]["reference"] if f["to_index"].get("atom") else None
            if arr not in self.static_values:
                raise NotConstant
            return self.static_values[arr][self.value(_one(f["values"]))]
        if name not in _EVAL:
            raise NotConstant
        args = [self.value(v) for v in self.values_of(f)]
        try:
            return _EVAL[name](args)
        except EvalError:  # a constant division by zero: left to the engine, as BehaVerify does
            raise NotConstant from None

    def _atom_value(self, cs):
        atom = cs["atom"]
        if atom.get("constant") is not None:
            c = atom["constant"]
            if isinstance(c, float):
                raise NotConstant
            return c
        ref = atom["reference"]
        if ref in self.loops:
            return self.loops[ref]
        if ref in self.consts:
            return self.consts[ref]
        if ref in ("True", "False"):
            return ref == "True"
        raise NotConstant

    def int_value(self, cs) -> int:
        try:
            v = self.value(cs)
        except NotConstant:
            self.fail(cs, "a non-constant value here (an array size, loop bound or index)",
                      "BehaVerify evaluates it at compile time too: use a constant")
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(cs, f"the value {v!r} where an integer is needed")
        return v

    # -- loops
    def loop_domain(self, f) -> list:
        """The values of a loop's variable that satisfy its such_that condition, in order."""
        if f.get("loop_variable_domain"):
            dom = [self.value_or_fail(c) for c in f["loop_variable_domain"]]
        else:
            dom = list(range(self.int_value(f["min_val"]), self.int_value(f["max_val"]) + 1))
        if f.get("reverse"):
            dom.reverse()
        out = []
        for v in dom:
            with self.bound(f["loop_variable"], v):
                if self.value_or_fail(f["loop_condition"]):
                    out.append(v)
        return out

    def value_or_fail(self, cs):
        try:
            return self.value(cs)
        except NotConstant:
            self.fail(cs, "a loop domain or condition that is not constant")

    def bound(self, name, value):
        exprs = self

        class _Bind:
            def __enter__(self):
                self.old = exprs.loops.get(name, _Bind)
                exprs.loops[name] = value

            def __exit__(self, *exc):
                if self.old is _Bind:
                    del exprs.loops[name]
                else:
                    exprs.loops[name] = self.old

        return _Bind()

    def loops_as(self, loops: dict):
        """Context: the loop variables bound exactly as in `loops`."""
        exprs = self

        class _As:
            def __enter__(self):
                self.old, exprs.loops = exprs.loops, dict(loops)

            def __exit__(self, *exc):
                exprs.loops = self.old

        return _As()

    def values_of(self, f) -> list:
        """A function's arguments with `loop` arguments expanded (BehaVerify's n-ary form)."""
        vals = f.get("values")
        vals = vals if isinstance(vals, list) else [vals]
        out = []
        for v in vals:
            out.extend(self.expand(v))
        return out

    def expand(self, cs) -> list:
        """[cs] or, for a `loop`, one code statement per value with the loop variable bound."""
        f = cs.get("function_call")
        if not f or f["function_name"] != "loop":
            return [_Closure(cs, dict(self.loops))]
        out = []
        for v in self.loop_domain(f):
            with self.bound(f["loop_variable"], v):
                for v in _list(f["values"]):
                    out.extend(self.expand(v))
        return out

    # -- translation
    def text(self, cs) -> str:
        """.bt text of one code statement."""
        if isinstance(cs, _Closure):
            saved, self.loops = self.loops, dict(cs.loops)
            try:
                return self.text(cs.cs)
            finally:
                self.loops = saved
        if cs.get("code_statement"):
            return self.text(cs["code_statement"])
        if cs.get("atom"):
            return self.atom_text(cs)
        return self.call_text(cs, cs["function_call"])

    def texts(self, cs) -> list:
        return [self.text(c) for c in self.expand(cs)]

    def atom_text(self, cs) -> str:
        atom = cs["atom"]
        if cs.get("trace_num"):
            self.fail(cs, "a hypersafety trace reference (`trace`)")
        if cs.get("node_name"):
            return self.local_of_node_text(cs)
        if atom.get("constant") is not None:
            c = atom["constant"]
            if isinstance(c, bool):
                return "true" if c else "false"
            if isinstance(c, float):
                self.fail(cs, "a real number")
            if isinstance(c, int):
                return str(c)
            return self.member_text(c)
        ref = atom["reference"]
        if ref in self.loops:
            return str(self.loops[ref])
        if ref in ("True", "False"):
            return ref.lower()
        if ref in self.consts:
            return self.name_of(ref)
        return self.variable_text(ref, cs)

    def local_of_node_text(self, cs) -> str:
        """`x node a`: action a's local variable x (the blackboard variable `a_x`)."""
        ref, node = cs["atom"].get("reference"), (cs["node_name"].get("atom") or {}).get("reference")
        owner = next((a for a in self.data["action_nodes"] if a["name"] == node), None)
        if owner is None or ref not in {v["_ref"] for v in owner["local_variables"]}:
            self.fail(cs, f"`{ref} node {node}`, which is not a local variable of an action named {node}")
        if cs.get("read_at") is not None:
            self.fail(cs, f"a stage (`at`) of the local variable `{ref} node {node}`",
                      "read its last stage (no `at`)")
        saved, self.node = self.node, node
        try:
            return self.variable_text(ref, cs)
        finally:
            self.node = saved

    def call_text(self, cs, f) -> str:
        name = f["function_name"]
        if name in NO_COUNTERPART:
            self.fail(cs, f"`{name}` ({NO_COUNTERPART[name]})")
        if name.endswith("_bounded"):
            self.fail(cs, f"the bounded temporal operator `{name}`")
        if name in ("active", "success", "running", "failure"):
            return f"{name}({self.node_ref(f['node_name'])})"
        if name == "index":
            return self.index_text(cs, f)
        if name == "case_loop":
            return self.case_loop_text(f)
        if name == "loop":
            parts = self.texts(cs)
            if len(parts) != 1:
                self.fail(cs, "a `loop` giving several values where one value is expected")
            return parts[0]
        args = [self.text(a) for a in self.values_of(f)]
        if name in INFIX:
            if name in ("and", "or") and not args:
                return "true" if name == "and" else "false"
            return "(" + f" {INFIX[name]} ".join(args) + ")" if len(args) > 1 else args[0]
        if name == "neg":
            return f"(-{args[0]})"
        if name in PREFIX:
            return f"({PREFIX[name]} {args[0]})"
        if name in BINARY_TEMPORAL:
            return f"({args[0]} {BINARY_TEMPORAL[name]} {args[1]})"
        if name in CTL_UNTIL:
            return f"{CTL_UNTIL[name]}[{args[0]} U {args[1]}]"
        if name == "if":
            return f"(if {args[0]} then {args[1]} else {args[2]})"
        if name in CALLS:
            return f"{CALLS[name]}({', '.join(args)})"
        self.fail(cs, f"the function `{name}`")

    def case_loop_text(self, f) -> str:
        arms = []
        for v in self.loop_domain(f):
            with self.bound(f["loop_variable"], v):
                arms.append(f"{self.text(f['cond_value'])}: {self.text(_one(f['values']))}")
        return "case { " + ", ".join(arms + [f"else: {self.text(f['default_value'])}"]) + " }"

    def index_text(self, cs, f) -> str:
        ref = f["to_index"].get("atom", {}).get("reference") if f["to_index"].get("atom") else None
        if ref is None:
            self.fail(cs, "an index into something that is not an array name")
        if ref in self.static:
            return self.static[ref][self.int_value(_one(f["values"]))]
        try:
            i = self.value(_one(f["values"]))
        except NotConstant:
            size = self.array_size(ref, cs)
            arms = ", ".join(f"{k}: {self.element_text(ref, k, cs)}" for k in range(size))
            return f"case {self.text(_one(f['values']))} {{ {arms} }}"
        return self.element_text(ref, i, cs)


class _Closure:
    """A code statement with the loop variables bound where a `loop` expanded it."""

    __slots__ = ("cs", "loops")

    def __init__(self, cs, loops):
        self.cs = cs
        self.loops = loops

    def get(self, key, default=None):
        return self.cs.get(key, default)

    def __getitem__(self, key):
        return self.cs[key]


def _list(x) -> list:
    return x if isinstance(x, list) else [x]


def _one(x):
    """textX gives `values` as a list when another rule alternative uses +=; here it is one."""
    return x[0] if isinstance(x, list) else x


def dicts_in(o):
    """Every dict in the parsed model's JSON `o` (nested dicts and lists), depth first."""
    if isinstance(o, dict):
        yield o
        for v in o.values():
            yield from dicts_in(v)
    elif isinstance(o, list):
        for v in o:
            yield from dicts_in(v)
