"""Random small well-typed Models, built directly from `dsl.model` dataclasses.

For differential tests (interpreter vs. the SMV lowering on NuSMV) and for
the interpreter's own tests. Everything is seeded: `random_case(seed)` always
returns the same model.

    from randmodels import random_case
    case = random_case(7)                 # RandomCase(model, dfa, subset, seed)
    case.model                            # dsl.model.Model
    case.monitors('dfa')                  # {name: DfaMonitor} (or 'subset')

A model has 2–4 variables (small ints, bools, one enum; sometimes an
environment variable written by `environment` statements), a random tree of
depth ≤ 3 using every node type, parallel policy, one_shot policy and memory
variant, actions with
assignments, choices, ifs, returns and monitor statements, sometimes a
prerequisite and a table, 2–4 invariant specs (some with node-status
atoms) and one LTL spec `ltl0` (G F a, F G a, G (a -> F b), G (a -> X b),
a U b or G a). The product of all persistent domains (variables, node
memories, monitor states) is kept ≤ `max_states` (default 3000).

Monitors come from a small catalogue of LTL formulas with hand-written exact
LTL3 DFAs and Büchi automata (LTL2BA style) for the subset encoding;
`MonitorDecl.formula` holds the formula (atoms p0, p1), so
`monitors.build.build_monitor` can be compared against the hand-written ones.

The module also exports the small builders the hand-written tests use
(`ivar`, `bvar`, `lit`, `binop`, `action`, `seq`, ...).
"""
from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, field

from btm_verify.dsl import model as m
from btm_verify.dsl.btcpp_kinds import KINDS as BT_KINDS
from btm_verify.interp.btcpp import default as bt_default, domain as _bt_domain
from btm_verify.ltl.buchi import Buchi
from btm_verify.ltl.formula import Atom, BinOp, UnOp
from btm_verify.ltl.guards import TRUE_GUARD
from btm_verify.monitors.base import DfaMonitor, SubsetMonitor

# --------------------------------------------------------------------------- builders

BOOL = m.BOOL


def T(lo, hi):
    return m.IntType(lo, hi)


def var(name, typ):
    return m.Var(name, typ)


def lit(v, typ=None):
    if typ is None:
        if isinstance(v, bool):
            typ = BOOL
        elif isinstance(v, int):
            typ = m.IntType(v, v)
        elif v in m.STATUS.members:
            typ = m.STATUS
        elif v in m.VERDICT.members:
            typ = m.VERDICT
        else:
            raise ValueError(f"give the type of {v!r}")
    return m.Lit(v, typ)


def _itype(e) -> m.IntType:
    t = e.type
    assert isinstance(t, m.IntType), e
    return t


def _range_of(op, a: m.IntType, b: m.IntType) -> m.IntType:
    if op == "+":
        return m.IntType(a.lo + b.lo, a.hi + b.hi)
    if op == "-":
        return m.IntType(a.lo - b.hi, a.hi - b.lo)
    if op == "*":
        ps = [x * y for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
        return m.IntType(min(ps), max(ps))
    if op == "min":
        return m.IntType(min(a.lo, b.lo), min(a.hi, b.hi))
    if op == "max":
        return m.IntType(max(a.lo, b.lo), max(a.hi, b.hi))
    if op in ("div", "mod"):
        from btm_verify.interp.expr import div_trunc, mod_trunc
        f = div_trunc if op == "div" else mod_trunc
        vals = [f(x, y) for x in range(a.lo, a.hi + 1) for y in range(b.lo, b.hi + 1) if y != 0]
        return m.IntType(min(vals), max(vals))
    raise ValueError(op)


def binop(op, a, b):
    if op in ("+", "-", "*", "min", "max", "div", "mod"):
        typ = _range_of(op, _itype(a), _itype(b))
    else:
        typ = BOOL
    return m.Binary(op, a, b, typ)


def status_atom(node_id, status):
    """`status(node)` for a spec; `None` means the node was not ticked (not active)."""
    if status is None:
        return m.Unary("not", m.NodeStatus("active", node_id), m.BOOL)
    return m.NodeStatus(status, node_id)


def conjunction(xs):
    out = xs[0]
    for x in xs[1:]:
        out = binop("and", out, x)
    return out


def neg(a):
    t = _itype(a)
    return m.Unary("neg", a, m.IntType(-t.hi, -t.lo))


def absv(a):
    t = _itype(a)
    lo = 0 if t.lo <= 0 <= t.hi else min(abs(t.lo), abs(t.hi))
    return m.Unary("abs", a, m.IntType(lo, max(abs(t.lo), abs(t.hi))))


def not_(a):
    return m.Unary("not", a, BOOL)


def ite(c, a, b):
    if isinstance(a.type, m.IntType):
        typ = m.IntType(min(a.type.lo, b.type.lo), max(a.type.hi, b.type.hi))
    else:
        typ = a.type
    return m.Ite(c, a, b, typ)


def clamp(e, lo, hi):
    return binop("min", binop("max", e, lit(lo)), lit(hi))


def inset(elems, members):
    return m.InSet(tuple(elems), frozenset(tuple(x) if isinstance(x, tuple) else (x,) for x in members))


def status(st, node):
    return m.NodeStatus(st, node)


def check(id, cond, env=False):
    return m.Check(id, id, cond, env)


def action(id, *body):
    return m.Action(id, id, tuple(body))


def assign(id, v, e):
    return m.Assign(id, v, e)


def choose(id, v, values, choice=None):
    return m.Choose(id, v, tuple(values), choice or id.replace("#", "_"))


def if_(id, cond, then=(), other=()):
    return m.If(id, cond, tuple(then), tuple(other))


def ret(id, st):
    return m.Return(id, lit(st) if isinstance(st, str) else st)


def seq(id, *ch, memory=False):
    return m.Sequence(id, id, tuple(ch), memory)


def sel(id, *ch, memory=False):
    return m.Selector(id, id, tuple(ch), memory)


def par(id, *ch, policy="success_on_all", memory=False):
    return m.Parallel(id, id, tuple(ch), policy, memory)


def make_model(root, variables, *, enums=(), tables=(), monitors=(), environment=(),
               prerequisite=None, specs=(), name="test"):
    """variables: iterable of Variable or (name, type, init[, env[, init_choices]])."""
    vs = {}
    for v in variables:
        if not isinstance(v, m.Variable):
            name_, typ, init, *rest = v
            env = rest[0] if rest else False
            choices = tuple(rest[1]) if len(rest) > 1 else ()
            v = m.Variable(name_, typ, env, init, choices)
        vs[v.name] = v
    en = {e.name: e for e in enums}
    for v in vs.values():
        if isinstance(v.type, m.EnumType):
            en.setdefault(v.type.name, v.type)
    return m.Model(
        name=name, file=f"<{name}>", enums=en, variables=vs,
        tables={t.name: t for t in tables}, monitors={d.name: d for d in monitors},
        root=root, environment=tuple(environment), prerequisite=prerequisite,
        specs={s.name: s for s in specs},
    )


# --------------------------------------------------------------------------- monitor catalogue

def _g(*lits):
    """A one-cube guard from literals like 'p0', '!p1'."""
    return (frozenset((x.lstrip("!"), not x.startswith("!")) for x in lits),)


_P0, _P1 = Atom("p0"), Atom("p1")

CATALOGUE = {
    # name: (formula, atoms, dfa (n, initial, delta, verdicts), buchi (states, init, accepting, edges))
    "always": (
        UnOp("G", _P0), ("p0",),
        (2, 0, ((0, _g("p0"), 0), (0, _g("!p0"), 1), (1, TRUE_GUARD, 1)), ("unknown", "unsafe")),
        (["accept_init"], "accept_init", {"accept_init"}, [("accept_init", _g("p0"), "accept_init")]),
    ),
    "eventually": (
        UnOp("F", _P0), ("p0",),
        (2, 0, ((0, _g("p0"), 1), (0, _g("!p0"), 0), (1, TRUE_GUARD, 1)), ("unknown", "safe")),
        (["T0_init", "accept_all"], "T0_init", {"accept_all"},
         [("T0_init", TRUE_GUARD, "T0_init"), ("T0_init", _g("p0"), "accept_all"),
          ("accept_all", TRUE_GUARD, "accept_all")]),
    ),
    "response": (  # G (p0 -> X p1)
        UnOp("G", BinOp("implies", _P0, UnOp("X", _P1))), ("p0", "p1"),
        (3, 0, ((0, _g("!p0"), 0), (0, _g("p0"), 1), (1, _g("!p1"), 2),
                (1, _g("p1", "p0"), 1), (1, _g("p1", "!p0"), 0), (2, TRUE_GUARD, 2)),
         ("unknown", "unknown", "unsafe")),
        (["accept_init", "accept_S2"], "accept_init", {"accept_init", "accept_S2"},
         [("accept_init", _g("!p0"), "accept_init"), ("accept_init", TRUE_GUARD, "accept_S2"),
          ("accept_S2", _g("!p0", "p1"), "accept_init"), ("accept_S2", _g("p1"), "accept_S2")]),
    ),
    "until": (
        BinOp("U", _P0, _P1), ("p0", "p1"),
        (3, 0, ((0, _g("p1"), 1), (0, _g("p0", "!p1"), 0), (0, _g("!p0", "!p1"), 2),
                (1, TRUE_GUARD, 1), (2, TRUE_GUARD, 2)), ("unknown", "safe", "unsafe")),
        (["T0_init", "accept_all"], "T0_init", {"accept_all"},
         [("T0_init", _g("p0"), "T0_init"), ("T0_init", _g("p1"), "accept_all"),
          ("accept_all", TRUE_GUARD, "accept_all")]),
    ),
}


def catalogue_monitor(kind: str, name: str, encoding: str):
    """The hand-written monitor for catalogue entry `kind`, named `name`."""
    formula, atoms, dfa, bu = CATALOGUE[kind]
    if encoding == "dfa":
        n, init, delta, verdicts = dfa
        return DfaMonitor(name, atoms, n, init, delta, verdicts)
    states, init, acc, edges = bu
    return SubsetMonitor(name, atoms, Buchi(atoms, list(states), init, frozenset(acc), list(edges)))


# --------------------------------------------------------------------------- random models

MODE = m.EnumType("Mode", ("idle", "go", "halt"))
STATUSES = ("success", "failure", "running")


@dataclass
class RandomCase:
    seed: int
    model: m.Model
    dfa: dict = field(default_factory=dict)
    subset: dict = field(default_factory=dict)
    catalogue: dict = field(default_factory=dict)  # monitor name -> catalogue kind

    def monitors(self, encoding: str = "dfa") -> dict:
        return self.dfa if encoding == "dfa" else self.subset


class _Gen:
    def __init__(self, rng: random.Random, with_monitors: bool, max_depth: int, btcpp: bool = False):
        self.btcpp = btcpp  # also BehaviorTree.CPP / Nav2 kinds (model.BtNode)
        self.r = rng
        self.with_monitors = with_monitors
        self.max_depth = max_depth
        self.n_nodes = 0
        self.n_choices = 0
        self.max_choices = 3
        self.node_ids = []

    # --- variables
    def variables(self):
        r = self.r
        n = r.randint(2, 4)
        kinds = ["int", "bool", "enum", "int"]
        r.shuffle(kinds)
        vs = []
        for i, k in enumerate(kinds[:n]):
            if k == "int":
                lo = r.choice([0, 0, -1])
                t = m.IntType(lo, lo + r.randint(1, 3))
            elif k == "bool":
                t = BOOL
            else:
                t = MODE
            vals = t.values()
            if r.random() < 0.3:
                init, choices = None, tuple(r.sample(vals, r.randint(1, min(2, len(vals)))))
                if len(choices) == len(vals):
                    choices = ()
            else:
                init, choices = r.choice(vals), ()
            vs.append(m.Variable(f"v{i}", t, False, init, choices))
        self.env_vars = []
        if r.random() < 0.35:
            t = r.choice([BOOL, m.IntType(0, 1)])
            vs.append(m.Variable("e0", t, True, t.values()[0], ()))
            self.env_vars.append(vs[-1])
        self.vars = vs
        self.bb = [v for v in vs if not v.env]

    # --- expressions
    def vref(self, pred=None, env_ok=True):
        cands = [v for v in self.vars if (env_ok or not v.env) and (pred is None or pred(v.type))]
        if not cands:
            return None
        v = self.r.choice(cands)
        return m.Var(v.name, v.type)

    def int_expr(self, depth=0):
        r = self.r
        x = self.vref(lambda t: isinstance(t, m.IntType))
        if x is None or depth >= 2 or r.random() < 0.3:
            return x if x is not None and r.random() < 0.6 else lit(r.randint(-1, 3))
        k = r.random()
        if k < 0.35:
            return binop(r.choice(["+", "-", "min", "max"]), x, self.int_expr(depth + 1))
        if k < 0.45:
            return binop("*", x, lit(r.choice([-1, 2])))
        if k < 0.55:
            return binop(r.choice(["div", "mod"]), self.int_expr(depth + 1), lit(r.choice([2, 3, -2])))
        if k < 0.65:
            return neg(x) if r.random() < 0.5 else absv(binop("-", x, lit(1)))
        if k < 0.8:
            return ite(self.bool_expr(depth + 1), x, self.int_expr(depth + 1))
        if self.table is not None:
            return m.TableCall(self.table.name, (m.Var(self.table_arg.name, self.table_arg.type),),
                               self.table.result)
        return x

    def enum_expr(self, depth=0):
        r = self.r
        x = self.vref(lambda t: t == MODE)
        if x is None or r.random() < 0.4:
            return lit(r.choice(MODE.members), MODE)
        if depth < 2 and r.random() < 0.3:
            return ite(self.bool_expr(depth + 1), x, lit(r.choice(MODE.members), MODE))
        return x

    def bool_expr(self, depth=0, statuses=False):
        r = self.r
        k = r.random()
        if statuses and self.node_ids and k < 0.3:
            return status(r.choice(STATUSES + ("active",)), r.choice(self.node_ids))
        if depth >= 2 or k < 0.25:
            b = self.vref(lambda t: isinstance(t, m.BoolType))
            if b is not None and r.random() < 0.7:
                return b if r.random() < 0.7 else not_(b)
            return lit(r.random() < 0.5)
        if k < 0.5:
            op = r.choice(["==", "!=", "<", "<=", ">", ">="])
            return binop(op, self.int_expr(depth + 1), self.int_expr(depth + 1))
        if k < 0.6 and any(v.type == MODE for v in self.vars):
            return binop(r.choice(["==", "!="]), self.enum_expr(depth + 1), self.enum_expr(depth + 1))
        if k < 0.7:
            x = self.int_expr(depth + 1)
            if r.random() < 0.5 and any(v.type == MODE for v in self.vars):
                e = self.enum_expr(depth + 1)
                mem = {(r.randint(-1, 3), r.choice(MODE.members)) for _ in range(r.randint(1, 4))}
                return m.InSet((x, e), frozenset(mem))
            return inset([x], {r.randint(-1, 3) for _ in range(r.randint(1, 3))})
        if k < 0.8:
            return not_(self.bool_expr(depth + 1, statuses))
        op = r.choice(["and", "or", "implies", "iff"])
        return binop(op, self.bool_expr(depth + 1, statuses), self.bool_expr(depth + 1, statuses))

    def expr_of(self, t, depth=0):
        if isinstance(t, m.IntType):
            e = self.int_expr(depth)
            et = e.type
            if et.lo < t.lo or et.hi > t.hi:
                e = clamp(e, t.lo, t.hi)
            return e
        if isinstance(t, m.BoolType):
            return self.bool_expr(depth)
        if t == m.VERDICT:
            return lit(self.r.choice(m.VERDICT.members), m.VERDICT)
        return self.enum_expr(depth)

    def update_of(self, v):
        """An expression that moves `v` relative to its own value."""
        r = self.r
        x = m.Var(v.name, v.type)
        t = v.type
        if isinstance(t, m.IntType):
            k = r.random()
            if k < 0.4:
                return clamp(binop("+", x, lit(r.choice([1, -1, 2]))), t.lo, t.hi)
            if k < 0.7:
                return ite(binop(">=", x, lit(t.hi)), lit(t.lo), binop("+", x, lit(1)))
            e = self.int_expr(1)
            return clamp(binop("+", x, e), t.lo, t.hi)
        if isinstance(t, m.BoolType):
            return not_(x) if r.random() < 0.7 else binop(r.choice(["and", "or", "iff"]), x,
                                                          self.bool_expr(1))
        if t == MODE:
            a, b, c = r.sample(MODE.members, 3)
            return ite(binop("==", x, lit(a, MODE)), lit(b, MODE), lit(c, MODE))
        return self.expr_of(t)

    def status_expr(self):
        r = self.r
        if r.random() < 0.4:
            return lit(r.choice(STATUSES))
        return ite(self.bool_expr(1), lit(r.choice(STATUSES)), lit(r.choice(STATUSES)))

    def ltl_formula(self):
        """A small LTL spec over bool-Expr atoms (possibly node statuses)."""
        r = self.r
        a = Atom(self.bool_expr(1, statuses=True))
        b = Atom(self.bool_expr(1, statuses=True))
        shapes = [
            lambda: UnOp("G", UnOp("F", a)),
            lambda: UnOp("F", UnOp("G", a)),
            lambda: UnOp("G", BinOp("implies", a, UnOp("F", b))),
            lambda: UnOp("G", BinOp("implies", a, UnOp("X", b))),
            lambda: BinOp("U", a, b),
            lambda: UnOp("G", a),
        ]
        return r.choice(shapes)()

    # --- statements
    def stmt(self, aid, k, depth, env=False):
        r = self.r
        sid = f"{aid}#{k[0]}"
        k[0] += 1
        targets = self.env_vars if env else self.bb
        x = r.random()
        if x < 0.4:
            v = r.choice(targets)
            if r.random() < 0.5:
                return m.Assign(sid, v.name, self.update_of(v))
            return m.Assign(sid, v.name, self.expr_of(v.type))
        if x < 0.6 and self.n_choices < self.max_choices:
            v = r.choice(targets)
            vals = v.type.values()
            picked = tuple(sorted(r.sample(vals, r.randint(1, min(3, len(vals)))), key=vals.index))
            self.n_choices += 1
            return m.Choose(sid, v.name, picked, f"c{self.n_choices}")
        if x < 0.75 and depth < 1:
            then = tuple(self.stmt(aid, k, depth + 1, env) for _ in range(r.randint(1, 2)))
            other = tuple(self.stmt(aid, k, depth + 1, env) for _ in range(r.randint(0, 1)))
            return m.If(sid, self.bool_expr(1), then, other)
        if x < 0.9 and self.monitor_names and not env:
            return m.MonitorStmt(sid, "verdict", r.choice(self.monitor_names),
                                 r.choice(["test", "commit", "commit"]),
                                 r.choice(["reset", "reset_on_failure", "no_reset"]))
        if not env:
            return m.Return(sid, self.status_expr())
        v = r.choice(targets)
        return m.Assign(sid, v.name, self.expr_of(v.type))

    # --- nodes
    def new_id(self, kind):
        self.n_nodes += 1
        nid = f"{kind}{self.n_nodes}"
        self.node_ids.append(nid)
        return nid

    def leaf(self):
        r = self.r
        if r.random() < 0.25:
            nid = self.new_id("check")
            env = bool(self.env_vars) and r.random() < 0.3
            return m.Check(nid, nid, self.bool_expr(1), env)
        nid = self.new_id("act")
        k = [0]
        body = [self.stmt(nid, k, 0) for _ in range(r.randint(1, 4))]
        if r.random() < 0.5:  # usually return somewhere, sometimes before other statements
            body.insert(r.randint(0, len(body)), m.Return(f"{nid}#{k[0]}", self.status_expr()))
        return m.Action(nid, nid, tuple(body))

    def node(self, depth):
        r = self.r
        if depth >= self.max_depth or (depth > 0 and r.random() < 0.35) or self.n_nodes > 12:
            return self.leaf()
        if self.btcpp and r.random() < 0.6:
            return self.bt_node(depth)
        kinds = ["sequence", "selector", "parallel", "inverter", "force", "repeat", "one_shot",
                 "sequence", "selector", "retry", "timeout", "eternal_guard"]
        kind = r.choice(kinds[:3] if depth == 0 else kinds)
        nid = self.new_id(kind)
        if kind in ("sequence", "selector", "parallel"):
            ch = tuple(self.node(depth + 1) for _ in range(r.randint(2 if depth == 0 else 1, 3)))
            mem = r.random() < 0.4
            if kind == "sequence":
                return m.Sequence(nid, nid, ch, mem)
            if kind == "selector":
                return m.Selector(nid, nid, ch, mem)
            policy = r.choice(["success_on_all", "success_on_one", "success_on_one_or_all_fail",
                               "success_on_selected"])
            sel_ = tuple(sorted(r.sample(range(len(ch)), r.randint(1, len(ch))))) \
                if policy == "success_on_selected" else ()
            return m.Parallel(nid, nid, ch, policy, mem, None, sel_)
        child = self.node(depth + 1)
        if kind == "inverter":
            return m.Inverter(nid, nid, child)
        if kind == "force":
            src, dst = r.sample(STATUSES, 2)
            return m.Force(nid, nid, child, src, dst)
        if kind in ("repeat", "retry", "timeout"):
            cls = {"repeat": m.Repeat, "retry": m.Retry, "timeout": m.Timeout}[kind]
            return cls(nid, nid, child, r.randint(1, 3))
        if kind == "eternal_guard":
            return m.EternalGuard(nid, nid, child, self.bool_expr(1), nid)
        return m.OneShot(nid, nid, child, None,
                         r.choice(["on_completion", "on_successful_completion", "failure_only"]))

    def bt_node(self, depth):
        """A random BT.CPP/Nav2 node (dsl/btcpp_kinds.py) with random ports."""
        r = self.r
        name = r.choice(sorted(BT_KINDS))
        lo, hi = BT_KINDS[name].children
        nid = self.new_id(name.lower())
        var = None
        if name.startswith("Switch"):
            var = self.vref(lambda t: isinstance(t, (m.IntType, m.EnumType)))
            if var is None:
                name, lo, hi = "Fallback", 1, None
        kids = tuple(self.node(depth + 1) for _ in range(r.randint(lo, min(hi or 3, lo + 2))))
        if name in ("RoundRobin", "RecoveryNode") and bt_reorder_conflict(kids):
            name = "Fallback"  # the lowering refuses children reading a sibling's writes there
        ports = []
        for key, (typ, default) in BT_KINDS[name].ports.items():
            if typ == "int":
                k = len(kids)
                ports.append((key, {"success_count": r.choice([-1, 1, k]), "failure_count": r.choice([1, -1, k]),
                                    "max_failures": r.randint(1, k), "number_of_retries": r.randint(0, 2)}
                              .get(key, r.choice([1, 2, 3, -1]))))
            elif typ == "bool":
                ports.append((key, r.random() < 0.5))
            elif typ == "case":
                vals = list(var.type.values())
                ports.append((key, r.choice(vals)))
        return m.BtNode(nid, nid, name, kids, tuple(ports), var)

    def build(self, seed) -> RandomCase:
        r = self.r
        self.variables()
        # a table over one int variable
        self.table = None
        ints = [v for v in self.vars if isinstance(v.type, m.IntType)]
        if ints and r.random() < 0.3:
            a = r.choice(ints)
            res = m.IntType(0, 2)
            keys = a.type.values()
            full = r.random() < 0.5
            rows = {(k,): r.randint(0, 2) for k in keys if full or r.random() < 0.6}
            self.table = m.Table("tab", (a.type,), res, rows, None if full else 0)
            self.table_arg = a
        # monitors
        self.monitor_names = []
        decls, dfa, subset, cat = [], {}, {}, {}
        if self.with_monitors and r.random() < 0.5:
            self.vars.append(m.Variable("verdict", m.VERDICT, False, "unknown", ()))
            self.bb.append(self.vars[-1])
            for i in range(r.randint(1, 2)):
                name = f"mon{i}"
                kind = r.choice(sorted(CATALOGUE))
                formula, atoms, _, _ = CATALOGUE[kind]
                decls.append(m.MonitorDecl(name, formula, {p: self.bool_expr(1) for p in atoms}))
                dfa[name] = catalogue_monitor(kind, name, "dfa")
                subset[name] = catalogue_monitor(kind, name, "subset")
                cat[name] = kind
                self.monitor_names.append(name)
        root = self.node(0)
        env = []
        if self.env_vars:
            k = [0]
            env = []
            for _ in range(r.randint(1, 2)):
                if r.random() < 0.6 and self.n_choices < self.max_choices + 1:
                    v = r.choice(self.env_vars)
                    self.n_choices += 1
                    env.append(m.Choose(f"env#{k[0]}", v.name, tuple(v.type.values()),
                                        f"c{self.n_choices}"))
                    k[0] += 1
                else:
                    env.append(self.stmt("env", k, 0, env=True))
        prereq = None
        if self.env_vars and any(isinstance(x, m.Choose) for x in env) and r.random() < 0.4:
            e = self.env_vars[0]
            x = m.Var(e.name, e.type)
            prereq = x if e.type == BOOL else binop("==", x, lit(r.choice(e.type.values())))
        specs = []
        for i in range(r.randint(2, 4)):
            specs.append(m.Spec(f"inv{i}", "invariant", self.bool_expr(0, statuses=True)))
        specs.append(m.Spec("ltl0", "ltl", formula=self.ltl_formula()))
        # drop monitors that no statement uses (the checker rejects unused monitors)
        used = set()
        for n in m.walk(root):
            if isinstance(n, m.Action):
                used |= {s.monitor for s in m.statements(n.body) if isinstance(s, m.MonitorStmt)}
        decls = [d for d in decls if d.name in used]
        dfa = {k: v for k, v in dfa.items() if k in used}
        subset = {k: v for k, v in subset.items() if k in used}
        cat = {k: v for k, v in cat.items() if k in used}
        model = make_model(root, self.vars, enums=[MODE] if any(v.type == MODE for v in self.vars)
                           else [], tables=[self.table] if self.table else [],
                           monitors=decls, environment=env, prerequisite=prereq, specs=specs,
                           name=f"rand{seed}")
        return RandomCase(seed, model, dfa, subset, cat)


def bt_reorder_conflict(kids) -> bool:
    from btm_verify.interp.btcpp_runs import writes
    from btm_verify.ir.lower.btcpp import _read
    return any(i != j and writes(a) & _read(b) for i, a in enumerate(kids) for j, b in enumerate(kids))


def bt_domain(node) -> tuple:
    return _bt_domain(node) if bt_default(node) is not None else ()


def state_space_bound(model: m.Model, monitors: dict) -> int:
    """Product of the persistent domains: variables, node memories, monitor states."""
    n = 1
    for v in model.variables.values():
        n *= len(v.type.values())
    for node in m.walk(model.root):
        if isinstance(node, (m.Sequence, m.Selector)) and node.memory:
            n *= len(node.children)
        elif isinstance(node, m.Parallel) and node.memory:
            n *= 2 ** len(node.children)
        elif isinstance(node, (m.Repeat, m.Retry)):
            n *= node.n
        elif isinstance(node, m.Timeout):
            n *= node.n + 1
        elif isinstance(node, m.OneShot):
            n *= 3
        elif isinstance(node, m.BtNode) and bt_domain(node):
            n *= len(bt_domain(node))
    for mon in monitors.values():
        n *= mon.n_states if isinstance(mon, DfaMonitor) else 2 ** len(mon.buchi.states)
    return n


def random_case(seed: int, *, with_monitors: bool = True, max_depth: int = 3,
                max_states: int = 3000, btcpp: bool = False) -> RandomCase:
    """A random small model (deterministic in `seed`); `btcpp`: with BT.CPP/Nav2 kinds."""
    for attempt in itertools.count():
        rng = random.Random(f"{seed}/{attempt}" if not btcpp else f"btcpp/{seed}/{attempt}")
        case = _Gen(rng, with_monitors, max_depth, btcpp).build(seed)
        if state_space_bound(case.model, case.subset) <= max_states:
            return case


def random_model(seed: int, **kw) -> m.Model:
    return random_case(seed, **kw).model


# --------------------------------------------------------------------------- py_trees oracle trees

@dataclass
class OracleCase:
    """A random tree whose leaves follow a per-tick script (tests/interp/test_pytrees_oracle.py).

    Leaves read only the tick counter `t` (0..ticks, an environment variable
    that the environment advances, saturating at `ticks`): leaf `id` returns
    ``scripts[id][t]`` in tick t (checks: success/failure only). So the model
    is deterministic and the same tree with the same scripts runs on py_trees."""

    seed: int
    ticks: int
    model: m.Model
    scripts: dict  # leaf id -> tuple of statuses, one per tick


# node kind -> relative weight in oracle trees (composites get children, decorators one child)
ORACLE_KINDS = {
    "sequence": 3, "sequence_memory": 3, "selector": 3, "selector_memory": 3,
    "parallel_all": 2, "parallel_all_memory": 2, "parallel_one": 2, "parallel_one_or_all_fail": 1,
    "parallel_selected": 2, "parallel_selected_memory": 1,
    "inverter": 1, "force": 3, "repeat": 2, "retry": 2, "timeout": 2,
    "one_shot": 1, "one_shot_success": 1, "one_shot_failure": 1, "eternal_guard": 2,
}
# the kinds py_trees has a class for (the others are btm-verify's own)
ORACLE_PYTREES_KINDS = frozenset(ORACLE_KINDS) - {"parallel_one_or_all_fail"}

TICK_T = "t"


class _OracleGen:
    def __init__(self, rng: random.Random, ticks: int, prefix: str, kinds: dict, max_nodes: int):
        self.r, self.ticks, self.prefix = rng, ticks, prefix
        self.kinds = kinds
        self.max_nodes = max_nodes
        self.n = 0
        self.scripts: dict = {}
        self.tvar = m.Var(TICK_T, m.IntType(0, ticks))

    def new_id(self, kind):
        self.n += 1
        return f"{self.prefix}{kind}{self.n}"

    def script(self, statuses):
        """Statuses per tick, sticky: long runs of running, some flips."""
        r = self.r
        weights = [r.random() + 0.2 for _ in statuses]
        cur = r.choices(statuses, weights)[0]
        out = []
        for _ in range(self.ticks):
            if r.random() < 0.45:
                cur = r.choices(statuses, weights)[0]
            out.append(cur)
        return tuple(out)

    def by_tick(self, values):
        """`if t == 0 then v0 else if t == 1 then v1 ... else v_last` (status literals)."""
        e = lit(values[-1])
        for k in range(len(values) - 2, -1, -1):
            e = m.Ite(binop("==", self.tvar, lit(k)), lit(values[k]), e, m.STATUS)
        return e

    def condition(self, nid):
        """A condition true in the ticks where its script says success."""
        sc = self.script(("success", "failure"))
        self.scripts[nid] = sc
        holds = {k for k, s in enumerate(sc) if s == "success"}
        return m.InSet((self.tvar,), frozenset((k,) for k in holds)) if holds else lit(False)

    def leaf(self):
        if self.r.random() < 0.25:
            nid = self.new_id("c")
            return m.Check(nid, nid, self.condition(nid), True)
        nid = self.new_id("a")
        sc = self.script(STATUSES)
        self.scripts[nid] = sc
        return m.Action(nid, nid, (m.Return(f"{nid}#0", self.by_tick(sc)),))

    def node(self, depth):
        r = self.r
        if depth >= 4 or (depth > 0 and r.random() < 0.3) or self.n >= self.max_nodes:
            return self.leaf()
        names = sorted(self.kinds)
        kind = r.choices(names, [self.kinds[k] for k in names])[0]
        nid = self.new_id(kind.split("_")[0][:3])
        return oracle_node(kind, nid, self, depth)

    def children(self, depth, lo=1, hi=3):
        return tuple(self.node(depth + 1) for _ in range(self.r.randint(lo, hi)))


def oracle_leaf(nid: str, script, ticks: int) -> m.Action:
    """An action returning ``script[t]`` in tick t (the last entry from then on)."""
    g = _OracleGen(random.Random(0), ticks, "", {}, 0)
    return m.Action(nid, nid, (m.Return(f"{nid}#0", g.by_tick(tuple(script))),))


def oracle_node(kind, nid, g: _OracleGen, depth):
    """One node of `kind` (an ORACLE_KINDS key) with random children/parameters."""
    r = g.r
    if kind.startswith(("sequence", "selector")):
        cls = m.Sequence if kind.startswith("sequence") else m.Selector
        return cls(nid, nid, g.children(depth), kind.endswith("_memory"))
    if kind.startswith("parallel"):
        policy = {"parallel_all": "success_on_all", "parallel_all_memory": "success_on_all",
                  "parallel_one": "success_on_one",
                  "parallel_one_or_all_fail": "success_on_one_or_all_fail",
                  "parallel_selected": "success_on_selected",
                  "parallel_selected_memory": "success_on_selected"}[kind]
        kids = g.children(depth, 2, 3)
        selected = ()
        if policy == "success_on_selected":
            selected = tuple(sorted(r.sample(range(len(kids)), r.randint(1, len(kids)))))
        return m.Parallel(nid, nid, kids, policy, kind.endswith("_memory"), None, selected)
    child = g.node(depth + 1)
    if kind == "inverter":
        return m.Inverter(nid, nid, child)
    if kind == "force":
        src, dst = r.sample(STATUSES, 2)
        return m.Force(nid, nid, child, src, dst)
    if kind in ("repeat", "retry", "timeout"):
        cls = {"repeat": m.Repeat, "retry": m.Retry, "timeout": m.Timeout}[kind]
        return cls(nid, nid, child, r.randint(1, 3))
    if kind.startswith("one_shot"):
        policy = {"one_shot": "on_completion", "one_shot_success": "on_successful_completion",
                  "one_shot_failure": "failure_only"}[kind]
        return m.OneShot(nid, nid, child, None, policy)
    if kind == "eternal_guard":
        return m.EternalGuard(nid, nid, child, g.condition(nid), nid)
    raise ValueError(f"unknown oracle kind {kind!r}")


def oracle_case(seed: int, ticks: int = 8, *, prefix: str = "", kinds: dict | None = None,
                max_nodes: int = 14) -> OracleCase:
    """A random scripted tree (deterministic in `seed`); node ids start with `prefix`."""
    rng = random.Random(f"oracle/{seed}")
    g = _OracleGen(rng, ticks, prefix, kinds or ORACLE_KINDS, max_nodes)
    root = g.node(0)
    return OracleCase(seed, ticks, oracle_model(root, ticks, f"oracle{seed}"), g.scripts)


def oracle_model(root, ticks: int, name: str, specs=()) -> m.Model:
    """The model around an oracle tree: `t` counts ticks (saturating at `ticks`)."""
    tt = m.IntType(0, ticks)
    tv = m.Var(TICK_T, tt)
    step = m.Assign("env#0", TICK_T, clamp(binop("+", tv, lit(1)), 0, ticks))
    return make_model(root, [(TICK_T, tt, 0, True)], environment=[step], specs=specs, name=name)
