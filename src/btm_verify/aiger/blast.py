"""Bit-blasting the IR transition system (ir/ts.py) into an AIG.

One AIG frame is one IR step (one tick): latches hold the state variables
(main and monitor-module instances), inputs the choices of the step.

* Integers are signed bit-vectors sized from the types and, for expressions,
  from the exact intervals bitvec.py computes; enum symbols get global codes
  0, 1, ... (one table for the whole system) and are unsigned vectors.
* Definitions, auxiliary variables and monitor-module symbols are built once
  (memoised by qualified name) where they are first read: substitution, not
  extra state. Expressions are memoised by object identity and scope.
* Latches reset to 0 and hold ``value xor init`` for a variable with one
  initial value; a variable with several (or any) initial values reads a free
  input in the first frame (a `started` latch tells which frame that is).
* Constraints: choice and state domains (when the bits can encode more than
  the type), each AuxVar's INVAR when its expression can leave the type, a next
  value outside its variable's type (no successor), and every INVAR of the
  system. They are folded into a `violated` latch (set once a constraint fails),
  so an invariant spec P becomes the output ``bad = !violated & C & !P``.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field

from ..errors import EngineError, InternalError
from ..ir.ts import (
    BoolT, Case, Const, EnumT, IntT, Ite, Member, Op, Ref, StateVar, Temporal, TransitionSystem, refs,
)
from . import bitvec as B
from .builder import FALSE, TRUE, Aig


@dataclass
class Symbol:
    """How one IR symbol is encoded: its literal (booleans) or bit-vector."""

    name: str
    type: object
    value: object  # int literal (bool) or B.BV


@dataclass
class _Scope:
    prefix: str  # '' for main, 'inst.' for a module instance
    params: dict = field(default_factory=dict)  # param -> argument Expr (read in main)
    locals: set = field(default_factory=set)


class Blaster:
    """Builds the AIG of `ts`: `symbol(name)` (lazily), `constraint`, `bad(spec)`."""

    def __init__(self, ts: TransitionSystem):
        self.ts = ts
        self.g = Aig()
        self.codes: dict[str, int] = {}
        self.types = ts.types()
        for t in self.types.values():
            if isinstance(t, EnumT):
                for m in t.members:
                    self.codes.setdefault(m, len(self.codes))
        for c in ts.constants:
            self.codes.setdefault(c, len(self.codes))
        self.names = {v: k for k, v in self.codes.items()}
        self.main = _Scope("")
        self.decls: dict[str, tuple] = {}  # qualified name -> (kind, decl, scope)
        self.values: dict[str, object] = {}
        self.memo: dict[tuple, object] = {}
        self.constraints: list[int] = []
        self.inputs_of: dict[str, list[int]] = {}  # choice / init / free-next name -> input lits
        self._cuts: set[str] = set()  # AuxVars built as pinned inputs (_find_cuts)
        self._started = None
        self._declare()
        self._cuts = self._find_cuts()
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, 20000))
        try:
            self._build_state()
        finally:
            sys.setrecursionlimit(old)

    # --- declarations ----------------------------------------------------------------------------
    def _declare(self):
        ts = self.ts
        for v in ts.state_vars:
            self.decls[v.name] = ("state", v, self.main)
        for c in ts.choices:
            self.decls[c.name] = ("choice", c, self.main)
        for a in ts.aux_vars:
            self.decls[a.name] = ("aux", a, self.main)
        for d in ts.defines:
            self.decls[d.name] = ("define", d, self.main)
        mods = {m.name: m for m in ts.modules}
        for inst in ts.instances:
            m = mods[inst.module]
            scope = _Scope(inst.name + ".", dict(zip(m.params, inst.args)),
                           {v.name for v in m.vars} | {d.name for d in m.defines})
            for v in m.vars:
                self.decls[scope.prefix + v.name] = ("state", v, scope)
            for d in m.defines:
                self.decls[scope.prefix + d.name] = ("define", d, scope)

    def interval(self, t) -> tuple[int, int]:
        if isinstance(t, IntT):
            return t.lo, t.hi
        codes = [self.codes[m] for m in t.members]
        return min(codes), max(codes)

    def _domain_ok(self, bits: tuple, t) -> int:
        """The constraint that raw bits encode a value of type t."""
        if isinstance(t, BoolT):
            return TRUE
        lo, hi = self.interval(t)
        w = len(bits)
        raw = B.BV(bits, -(1 << (w - 1)), (1 << (w - 1)) - 1)
        if isinstance(t, IntT) and t.sparse is None:
            return B.in_range(self.g, raw, lo, hi)
        vals = t.sparse if isinstance(t, IntT) else [self.codes[m] for m in t.members]
        if isinstance(t, EnumT) and sorted(vals) == list(range(lo, hi + 1)):
            return B.in_range(self.g, raw, lo, hi)
        return B.member_of(self.g, raw, vals)

    def _widths(self, t) -> tuple[int, int]:
        """(bits of the vector, bits that vary): a type without negative values has a
        constant 0 sign bit, which needs no latch or input."""
        if isinstance(t, BoolT):
            return 1, 1
        lo, hi = self.interval(t)
        w = B.width_for(lo, hi)
        return w, (w - 1 if lo >= 0 else w)

    def _fresh_bits(self, name: str, t) -> tuple:
        w, k = self._widths(t)
        lits = [self.g.input(f"{name}[{i}]" if w > 1 else name) for i in range(k)]
        self.inputs_of[name] = lits
        return tuple(lits) + (FALSE,) * (w - k)

    def _wrap(self, bits: tuple, t):
        if isinstance(t, BoolT):
            return bits[0]
        lo, hi = self.interval(t)
        return B.BV(bits, lo, hi)

    def _code_of(self, v, t) -> tuple:
        if isinstance(t, BoolT):
            return (TRUE if v else FALSE,)
        c = self.codes[v] if isinstance(v, str) else v
        return B.sext(B.const(c), B.width_for(*self.interval(t)))

    @property
    def started(self) -> int:
        if self._started is None:
            self._started = self.g.latch("started")
            self.g.set_next(self._started, TRUE)
        return self._started

    # --- state -----------------------------------------------------------------------------------
    def _build_state(self):
        g = self.g
        self._latches = []  # (name, decl, scope, latch bits, xor bits)
        for name, (kind, d, scope) in self.decls.items():
            if kind != "state":
                continue
            t = d.type
            w, k = self._widths(t)
            lat = tuple(g.latch(f"{name}[{i}]" if w > 1 else name) for i in range(k)) + (FALSE,) * (w - k)
            init = d.init
            if init is not None and len(init) == 1:
                xor = self._code_of(init[0], t)
                cur = tuple(g.xor(b, x) for b, x in zip(lat, xor))
            else:
                xor = (FALSE,) * w
                first = self._fresh_bits(f"{name}@init", t)
                cur = tuple(g.mux(self.started, b, f) for b, f in zip(lat, first))
                if init is not None:
                    ok = g.any_(g.all_(g.xor(b, x) ^ 1 for b, x in zip(cur, self._code_of(v, t)))
                                for v in init)
                    self.constraints.append(g.or_(self.started, ok))
            self.constraints.append(self._domain_ok(cur, t))
            self.values[name] = self._wrap(cur, t)
            self._latches.append((name, d, scope, lat, xor))
        for c in self.ts.choices:
            bits = self._fresh_bits(c.name, c.type)
            self.constraints.append(self._domain_ok(bits, c.type))
            self.values[c.name] = self._wrap(bits, c.type)
        for name, d, scope, lat, xor in self._latches:
            nxt = self._next_bits(name, d, scope, len(lat))
            for b, x, n in zip(lat, xor, nxt):
                if b != FALSE:  # the constant sign bit of a non-negative type is no latch
                    g.set_next(b, g.xor(n, x))
        for a in self.ts.aux_vars:
            self.symbol_value(a.name)
        for e in self.ts.invars:
            self.constraints.append(self.ev(e, self.main))
        self.ok = g.all_(self.constraints)
        self._n_constraints, self._assumed = len(self.constraints), {}
        self.violated = g.latch("violated")
        g.set_next(self.violated, g.or_(self.violated, self.ok ^ 1))
        self.valid = g.and_(self.violated ^ 1, self.ok)  # every constraint held up to now

    def _next_bits(self, name: str, d: StateVar, scope: _Scope, w: int) -> tuple:
        t = d.type
        if d.next is None:
            return self._fresh_bits(f"{name}@next", t)
        v = self.ev(d.next, scope)
        if isinstance(t, BoolT):
            return (v,)
        lo, hi = self.interval(t)
        if v.lo < lo or v.hi > hi:  # a next value outside the type: no successor
            self.constraints.append(B.in_range(self.g, v, lo, hi))
        return B.sext(v, w)

    # --- symbols -----------------------------------------------------------------------------------
    def symbol_value(self, name: str):
        got = self.values.get(name)
        if got is not None:
            return got
        try:
            kind, d, scope = self.decls[name]
        except KeyError:
            raise InternalError(f"AIGER lowering: unknown symbol {name!r}") from None
        if name in self._cuts:  # a free input pinned to its expression (its INVAR)
            bits = self._fresh_bits(name, d.type)
            self.constraints.append(self._domain_ok(bits, d.type))
            cut = self.values[name] = self._wrap(bits, d.type)
            v = self.ev(d.expr, scope)
            self.constraints.append(self.g.xor(cut, v) ^ 1 if isinstance(d.type, BoolT) else B.eq(self.g, cut, v))
            return cut
        v = self.ev(d.expr, scope)
        if kind == "aux" and not isinstance(d.type, BoolT):
            lo, hi = self.interval(d.type)
            if v.lo < lo or v.hi > hi or (isinstance(d.type, IntT) and d.type.sparse is not None):
                self.constraints.append(self._domain_ok(B.sext(v, max(len(v), B.width_for(lo, hi))), d.type))
        self.values[name] = v
        return v

    def _find_cuts(self) -> set:
        """AuxVars to build as free inputs pinned by their INVAR (what they are in
        SMV), one per cycle of definitions: BT.CPP RecoveryNode/RoundRobin status
        aliases read each other in different tick orders, never both in one tick.
        A cycle through DEFINEs only is an error (NuSMV refuses it too)."""
        main = {k: v for k, v in self.decls.items() if v[2] is self.main and v[0] in ("define", "aux")}
        edges = {k: sorted(r for r in refs(v[1].expr) if r in main) for k, v in main.items()}
        cuts: set = set()
        while True:
            cycle = _a_cycle(edges, cuts)
            if cycle is None:
                return cuts
            aux = [x for x in cycle if main[x][0] == "aux"]
            if not aux:
                raise EngineError(f"the AIGER encoding (ABC) cannot take the cyclic definition {cycle[0]}",
                                  hint="check this model with NuSMV: --engine nusmv")
            cuts.add(aux[0])

    def resolve(self, name: str, scope: _Scope):
        if scope.prefix:
            if name in scope.params:
                return self.ev(scope.params[name], self.main)
            if name in scope.locals:
                return self.symbol_value(scope.prefix + name)
        return self.symbol_value(name)

    # --- expressions ---------------------------------------------------------------------------------
    def ev(self, e, scope: _Scope):
        key = (id(e), scope.prefix)
        got = self.memo.get(key)
        if got is None:
            got = self.memo[key] = (e, self._ev(e, scope))
        return got[1]

    def _ev(self, e, scope):
        g = self.g
        if isinstance(e, Const):
            v = e.value
            if isinstance(v, bool):
                return TRUE if v else FALSE
            if isinstance(v, int):
                return B.const(v)
            return B.const(self._const_code(v))
        if isinstance(e, Ref):
            return self.resolve(e.name, scope)
        if isinstance(e, Op):
            return self._op(e, scope)
        if isinstance(e, Ite):
            c = self.ev(e.cond, scope)
            if c == TRUE:
                return self.ev(e.then, scope)
            if c == FALSE:
                return self.ev(e.other, scope)
            return self._mux(c, self.ev(e.then, scope), self.ev(e.other, scope))
        if isinstance(e, Case):
            out = self.ev(e.default, scope)
            for cond, val in reversed(e.arms):
                c = self.ev(cond, scope)
                if c == FALSE:
                    continue
                out = self.ev(val, scope) if c == TRUE else self._mux(c, self.ev(val, scope), out)
            return out
        if isinstance(e, Member):
            a = self.ev(e.arg, scope)
            if isinstance(a, int):
                return g.any_(a if v else a ^ 1 for v in e.values)
            return B.member_of(g, a, [self._const_code(v) for v in e.values])
        if isinstance(e, Temporal):
            raise InternalError("a temporal operator inside an invariant reached the AIGER lowering")
        raise InternalError(f"AIGER lowering: cannot encode {e!r}")

    def _const_code(self, v) -> int:
        if not isinstance(v, str):
            return int(v)
        if v not in self.codes:
            self.codes[v] = len(self.codes)
            self.names[self.codes[v]] = v
        return self.codes[v]

    def _mux(self, c, a, b):
        if isinstance(a, int):
            return self.g.mux(c, a, b)
        return B.mux(self.g, c, a, b)

    def _op(self, e: Op, scope):
        g, op = self.g, e.op
        if op == "and":
            out = TRUE
            for x in e.args:
                out = g.and_(out, self.ev(x, scope))
                if out == FALSE:
                    break
            return out
        if op == "or":
            out = FALSE
            for x in e.args:
                out = g.or_(out, self.ev(x, scope))
                if out == TRUE:
                    break
            return out
        if op == "not":
            return self.ev(e.args[0], scope) ^ 1
        if op == "neg":
            return B.negate(g, self.ev(e.args[0], scope))
        a, b = (self.ev(x, scope) for x in e.args)
        if op == "implies":
            return g.or_(a ^ 1, b)
        if op in ("iff", "eq", "ne"):
            r = g.xor(a, b) ^ 1 if isinstance(a, int) else B.eq(g, a, b)
            return r ^ 1 if op == "ne" else r
        if op == "lt":
            return B.lt(g, a, b)
        if op == "gt":
            return B.lt(g, b, a)
        if op == "le":
            return B.lt(g, b, a) ^ 1
        if op == "ge":
            return B.lt(g, a, b) ^ 1
        if op == "add":
            return B.add(g, a, b)
        if op == "sub":
            return B.sub(g, a, b)
        if op == "mul":
            return B.mul(g, a, b)
        if op in ("div", "mod"):
            return B.divmod_c(g, a, b, op)
        raise InternalError(f"AIGER lowering: unknown operator {op!r}")

    # --- properties ------------------------------------------------------------------------------------
    def bad(self, expr, valid: int | None = None) -> int:
        """The output literal of invariant `expr`: a valid state where it is false
        (`valid`: `self.valid` or one of `valid_under`)."""
        p = self.ev(expr, self.main)
        return self.g.and_(self.valid if valid is None else valid, p ^ 1)

    def valid_under(self, assumed: tuple) -> int:
        """`valid` with the invariants `assumed` (IR expressions of proved lemmas) as
        more constraints, folded into a `violated` latch of their own: every
        constraint and every assumed invariant held up to now. Memoised."""
        if not assumed:
            return self.valid
        key = tuple(id(e) for e in assumed)
        got = self._assumed.get(key)
        if got is None:
            g = self.g
            ok = g.all_([self.ok] + [self.ev(e, self.main) for e in assumed])
            extra = self.constraints[self._n_constraints:]  # built by the lemmas' own symbols
            ok = g.all_([ok] + extra) if extra else ok
            viol = g.latch(f"violated_assuming[{len(self._assumed)}]")
            g.set_next(viol, g.or_(viol, ok ^ 1))
            got = self._assumed[key] = (g.and_(viol ^ 1, ok), assumed)  # keep `assumed` alive for its ids
        return got[0]

    def decode(self, name: str, frame: list[bool]):
        """The IR value of symbol `name` in a simulated frame."""
        from .builder import value
        v = self.symbol_value(name)
        t = self.types.get(name)
        if isinstance(v, int):
            return value(frame, v)
        n = B.to_int([value(frame, b) for b in v.bits])
        if isinstance(t, EnumT):
            return self.names.get(n, n)
        return n


def _a_cycle(edges: dict, sinks: set):
    """One cycle of the graph (a list of names) avoiding `sinks`, or None (iterative DFS)."""
    state: dict = {}  # name -> 1 on the stack, 2 done
    for root in edges:
        if root in state or root in sinks:
            continue
        stack, path = [(root, iter(edges[root]))], [root]
        state[root] = 1
        while stack:
            x, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[x] = 2
                stack.pop()
                path.pop()
            elif nxt in sinks or state.get(nxt) == 2:
                continue
            elif state.get(nxt) == 1:
                return path[path.index(nxt):]
            else:
                state[nxt] = 1
                stack.append((nxt, iter(edges[nxt])))
                path.append(nxt)
    return None
