"""Lowering of checked model expressions to IR expressions.

`Expressions.expr(e, env)` is an `ExprVisitor` over dsl/model/'s
expression classes: `env` maps each model variable to the IR expression of
its latest stage. Operators take their IR names from semantics.TO_IR; `abs`,
`min` and `max` become `ite`s (folded with the inferred intervals). Set
membership and table lookups are compiled to compact formulas: integer runs
become range tests, a complement is used when smaller, tuple sets are split
on their first coordinate (trying a few coordinate orders), and a table is a
`case` over its result values with the commonest value as the default.
"""
from __future__ import annotations

from ...dsl import model as M
from ...errors import BtmError, InternalError
from ...semantics import TO_IR, ExprVisitor
from ..provenance import Provenance
from . import sets
from ..ts import (
    FALSE, Case, Const, EnumT, IntT, Ite, Op, Ref, and_, binop, eq, infer, ite, not_, or_, size,
)


class Expressions(ExprVisitor):
    """Mixin of the lowering (needs `Symbols`)."""

    def expr(self, e, env, spec=False):
        """The IR expression of model expression `e`; `spec`: node-status atoms allowed."""
        return self.visit(e, env, spec)

    def visit_Lit(self, e, env, spec):
        return self.val(e.value)

    def visit_Var(self, e, env, spec):
        if e.name not in env:
            raise InternalError(f"variable {e.name} unknown to the lowering")
        return env[e.name]

    def visit_Unary(self, e, env, spec):
        a = self.expr(e.arg, env, spec)
        if e.op == "not":
            return not_(a)
        if e.op == "neg":
            return Const(-a.value) if isinstance(a, Const) else Op("neg", (a,))
        if e.op == "abs":
            if isinstance(a, Const):
                return Const(abs(a.value))
            t = infer(a, self.types)
            if t.lo >= 0:
                return a
            if t.hi <= 0:
                return Op("neg", (a,))
            return Ite(Op("lt", (a, Const(0))), Op("neg", (a,)), a)
        raise InternalError(f"unary {e.op}")

    def visit_Binary(self, e, env, spec):
        a = self.expr(e.left, env, spec)
        b = self.expr(e.right, env, spec)
        op = TO_IR.get(e.op)
        if op is not None:
            return binop(op, a, b)
        if e.op in ("min", "max"):
            return self._min_max(e.op, self.share(a), self.share(b))
        raise InternalError(f"binary {e.op}")

    def _min_max(self, op, a, b):
        if isinstance(a, Const) and isinstance(b, Const):
            return Const(min(a.value, b.value) if op == "min" else max(a.value, b.value))
        ta, tb = infer(a, self.types), infer(b, self.types)
        if op == "min":
            if ta.hi <= tb.lo:
                return a
            if tb.hi <= ta.lo:
                return b
            return Ite(Op("le", (a, b)), a, b)
        if ta.lo >= tb.hi:
            return a
        if tb.lo >= ta.hi:
            return b
        return Ite(Op("ge", (a, b)), a, b)

    def visit_Ite(self, e, env, spec):
        return ite(self.expr(e.cond, env, spec), self.expr(e.then, env, spec), self.expr(e.other, env, spec))

    def visit_InSet(self, e, env, spec):
        elems = [self.expr(x, env, spec) for x in e.elems]
        if _several(e.members):
            elems = [self.share(x) for x in elems]
        return self.in_set(elems, *self._members(e.members))

    def visit_TableCall(self, e, env, spec):
        return self.table_call(e, env, spec)

    def visit_NodeStatus(self, e, env, spec):
        if not spec:
            raise InternalError("node status outside a spec")
        if e.node not in self.ts.nodes:
            raise BtmError(f"unknown node {e.node!r} in a spec", e.loc)
        runs = self.__dict__.get("node_runs", {}).get(e.node) or [self.ts.nodes[e.node]]
        if e.status == "active":  # some run of the node in this tick (BT.CPP re-runs: ir/lower/btcpp.py)
            return or_(*[self._sref(act) for _, act in runs])
        if e.status not in self.ts.symbol_names:  # skipped(n) in a model without BT.CPP kinds
            return FALSE
        v = Const(self.ts.symbol_names[e.status])
        return or_(*[and_(self._sref(act), eq(self._sref(st), v)) for st, act in runs])

    def generic_visit(self, e, *args, **kw):
        raise InternalError(f"cannot lower {type(e).__name__}")

    def share(self, x):
        """A non-trivial sub-expression used several times in what we build: one define."""
        if isinstance(x, (Const, Ref)) or size(x) < 4:
            return x
        hit = self.shared.get(x)
        if hit is None:
            self.n_shared += 1
            hit = self.shared[x] = Ref(self.define(f"e{self.n_shared}", x, prov=Provenance("aux", detail="shared sub-expression")))
        return hit

    # -- set membership (ir/lower/sets.py) -------------------------------------
    def _domain(self, e):
        """The `sets.Domain` of e's inferred type (None: not worth using)."""
        t = infer(e, self.types)
        if isinstance(t, IntT):
            if t.sparse is None and t.hi - t.lo > 100000:
                return None
            return sets.Domain(t.lo, t.hi, t.sparse)
        if isinstance(t, EnumT) and t.name == "?":
            return None
        return sets.Domain(values=tuple(t.values()))

    def in_set(self, elems, points: list, boxes: list = ()):
        """``tuple(elems) in points ∪ boxes`` (plain SMV-value tuples and boxes, see sets.py)."""
        doms = [self._domain(x) for x in elems]
        orders = [list(range(len(elems)))]
        if self.opts.permute_sets and len(elems) > 1:
            orders.append(orders[0][::-1])
            if len(elems) > 3:
                h = len(elems) // 2
                orders.append(orders[0][h:] + orders[0][:h])
        return sets.set_formula(elems, list(points), list(boxes), doms, orders)

    def _members(self, members) -> tuple[list, list]:
        """A model set (a dsl ValueSet: its `cover` as written, else `points` and
        `boxes`; or any set of tuples) as (tuples, boxes) of SMV values, without
        enumerating its boxes.
        Only the columns holding enum members are renamed (ints and bools are
        their own SMV values)."""
        if hasattr(members, "cover"):  # as written: boxes (overlaps allowed) and tuples
            pts, boxes = list(members.cover_points), members.cover
        elif hasattr(members, "points"):
            pts, boxes = list(members.points), members.boxes
        else:
            pts, boxes = list(members), ()
        names = self.ts.symbol_names
        if pts and any(isinstance(v, str) for v in pts[0]):
            strs = [i for i, v in enumerate(pts[0]) if isinstance(v, str)]
            pts = [tuple(names[v] if i in strs else v for i, v in enumerate(t)) for t in pts]
        out = [tuple((c.lo, c.hi) if hasattr(c, "lo") else frozenset(self.sval(v) for v in c) for c in b)
               for b in boxes]
        return pts, out

    # -- tables ----------------------------------------------------------------
    def table_call(self, e: M.TableCall, env, spec):
        table: M.Table = self.model.tables[e.table]
        args = tuple(self.share(self.expr(a, env, spec)) for a in e.args)
        key = (e.table, args)
        if key in self.table_cache:
            return self.table_cache[key]
        rtype = self.conv_type(table.result)
        if all(isinstance(a, Const) for a in args):
            v = table.lookup(tuple(self.decode.get(a.value, a.value) for a in args))
            out = self.val(v)
            self.table_cache[key] = out
            return out
        groups: dict = {}
        for k, v in table.rows.items():
            groups.setdefault(self.sval(v), set()).add(tuple(self.sval(x) for x in k))
        if table.default is not None:
            default = self.sval(table.default)
            groups.pop(default, None)
        else:
            default = max(groups, key=lambda v: (len(groups[v]), str(v)))
            groups.pop(default)
        arms = []
        for v in sorted(groups, key=lambda v: (-len(groups[v]), str(v))):
            cond = self.in_set(list(args), groups[v])
            if cond != FALSE:
                arms.append((cond, Const(v)))
        expr = Case(tuple(arms), Const(default)) if arms else Const(default)
        n = self.table_count[e.table] = self.table_count.get(e.table, 0) + 1
        prov = Provenance("aux", detail=f"table {e.table} call {n}")
        if len(table.rows) >= self.opts.table_invar_rows and arms:
            out = Ref(self.aux_var(f"{e.table}_call{n}", expr, rtype, prov, comment=f"lookup {e.table}"))
        else:
            out = Ref(self.define(f"{e.table}_call{n}", expr, rtype, prov, comment=f"lookup {e.table}"))
        self.table_cache[key] = out
        return out


def _several(members) -> bool:
    """The set has more than one member (a ValueSet is not normalised for that:
    its written size bounds the size; duplicates only matter for tiny sets)."""
    bound = members.size_bound() if hasattr(members, "size_bound") else len(members)
    return bound > 1 and (bound > 64 or len(members) > 1)
