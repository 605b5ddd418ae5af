"""Integer set domains (`x: {10, 100}`) and initial values that read other
variables (`x: 0..9 = y`, an initial constraint).

* A set domain is an `IntType` with `sparse` = its sorted values (an
  interval when the values are consecutive). A value written to such a
  variable must be provably one of them: a literal, an if/case of literals,
  a variable with a domain inside the set, a table whose values are in it.
* `x: T = e` where e reads variables: x's initial value is e evaluated on
  the initial values of those variables (`Variable.init_expr`). The
  variables are typed first, then these expressions, in any order of
  declaration; a cycle (`x = y`, `y = x`) is an error.
"""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..limits import check_size
from .common import Ctx, _err, _fmt, domain_values


class Initial:
    """Part of `Checker` (used by `Scopes._type`, `_declarations`, `_assignable`)."""

    # ----------------------------------------------------------------- set domains
    def _set_type(self, ast: P.SetT) -> m.IntType:
        """`{10, 100}`, or a named set constant (`const SPEEDS = {1, 2, 4}`, `x: SPEEDS`)."""
        members, arity, kinds = self._set(ast.items)
        if arity != 1 or kinds != ("int",):
            raise _err("a set domain is a set of integers, e.g. {10, 100}", ast.loc,
                       "use an enum for symbolic values, lo..hi for a range")
        check_size(len(members), ast.loc, "the set domain")
        values = tuple(sorted(v[0] for v in members))
        if values[-1] - values[0] + 1 == len(values):
            return m.IntType(values[0], values[-1])
        return m.IntType(values[0], values[-1], values)

    def _possible_ints(self, e: m.Expr):
        """The values an integer expression can take when that is easy to see
        exactly (a frozenset), else None."""
        if isinstance(e, m.Lit):
            return frozenset([e.value])
        if isinstance(e, m.Ite):
            a, b = self._possible_ints(e.then), self._possible_ints(e.other)
            return None if a is None or b is None else a | b
        if isinstance(e, (m.Var, m.Stage)) and e.type.sparse is not None:
            return frozenset(e.type.sparse)
        if isinstance(e, m.TableCall):
            t = self.tables[e.table]
            vals = set(t.rows.values()) | ({t.default} if t.default is not None else set())
            return frozenset(vals)
        lo, hi = self._interval(e)
        return frozenset(range(lo, hi + 1)) if hi - lo < 64 else None

    def _check_sparse(self, e: m.Expr, var: m.Variable, loc) -> None:
        """`e` assigned to a variable with a set domain: every value must be in it."""
        sparse = var.type.sparse
        vals = self._possible_ints(e)
        bad = None if vals is None else next((v for v in sorted(vals) if v not in sparse), None)
        if vals is None or bad is not None:
            what = f"can be {bad}" if bad is not None else "can take values"
            raise _err(f"the value {what}, outside the set domain {var.type} of '{var.name}'", loc,
                       f"assign one of {_fmt(sparse)} (e.g. `if c then {sparse[0]} else {sparse[-1]}`)")

    # ----------------------------------------------------------------- initial constraints
    def _reads_variable(self, ast) -> bool:
        """Does this AST read a variable (directly or through a define)?"""
        if isinstance(ast, P.Name):
            d = self.decls.get(ast.name)
            if d is None:
                return False
            if d[0].endswith("variable"):
                return True
            return d[0] == "define" and self._reads_variable(d[1].expr)
        for v in vars(ast).values():
            items = v if isinstance(v, list) else [v]
            for x in items:
                xs = x if isinstance(x, tuple) else (x,)
                for y in xs:
                    if isinstance(y, P.A) and self._reads_variable(y):
                        return True
                    if isinstance(y, list) and any(isinstance(z, P.A) and self._reads_variable(z) for z in y):
                        return True
        return False

    def _declare_variables(self, decls) -> None:
        """Every variable of `decls`; those whose initial value reads variables
        get their `init_expr` once all variables are typed."""
        pending = []
        for d in decls:
            if not isinstance(d, P.VarDecl):
                continue
            if d.init is not None and d.init[0] == "any" and isinstance(d.init[1], P.SetE) and \
                    self._reads_variable(d.init[1]):
                raise _err(f"the initial `any {{…}}` of '{d.name}' chooses among constants, but it reads a variable",
                           d.init[1].loc, f"write `{d.name}: … = y` to start with the value of y, "
                           "or choose among variables in an action: `x := any {y, z}`")
            if d.init is not None and d.init[0] == "value" and self._reads_variable(d.init[1]):
                t = self._type(d.type)
                self.variables[d.name] = m.Variable(d.name, t, d.env, None, domain_values(t), d.loc)
                pending.append(d)
            else:
                self.variables[d.name] = self._variable(d)
        deps = {}
        for d in pending:
            var = self.variables[d.name]
            ctx = Ctx(f"the initial value of '{d.name}'")
            e = self._expr_for(d.init[1], ctx, var.type)
            self._assignable(e, var, d.init[1].loc)
            deps[d.name] = [v for v in m.variables_read(e) if v in {p.name for p in pending}]
            self.variables[d.name] = m.Variable(d.name, var.type, d.env, None, var.init_choices, d.loc, e)
        self._no_init_cycle(deps, {d.name: d for d in pending})

    def _no_init_cycle(self, deps: dict, decls: dict) -> None:
        state: dict = {}

        def visit(n, path):
            if state.get(n) == "done":
                return
            if state.get(n) == "busy":
                cycle = path[path.index(n):] + [n]
                raise _err("the initial values of " + " -> ".join(cycle) + " depend on each other",
                           decls[n].init[1].loc, "give one of them a constant or `any` initial value")
            state[n] = "busy"
            for x in deps[n]:
                visit(x, path + [n])
            state[n] = "done"

        for n in deps:
            visit(n, [])
