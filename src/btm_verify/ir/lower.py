"""Lowering: checked Model + monitors → TransitionSystem (one step = one tick).

Rules (the README's section on the IR has the full story and an emitted example):

* Node activity and status are definitions ``act_<node>`` / ``st_<node>``
  computed from the pre-tick state, the tick's choices and earlier siblings'
  stages. ``st_<node>`` is the status the node returns *if it is ticked*.
* Every write creates a stage ``<var>_s<k>`` = ``run ? value : previous stage``
  where `run` is the statement's run condition (its node is active and the
  enclosing `if` conditions hold). Reads see the latest stage. The last stage
  is the next value of a state variable.
* Only what persists is state: memory of composites with memory (only when a
  child can return running), Repeat counters, OneShot status, monitor states
  (only when a `commit` exists), and variables whose pre-tick value can be
  observed (ir/analysis.py). Never-written variables with a fixed initial
  value become constants.
* Monitor statements instantiate ``<m>_step`` modules (pure step function:
  successor and its verdict); the monitor's state lives in one
  ``<m>_monitor`` instance ``mon_<m>`` whose next value is the final monitor
  stage of the tick.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..dsl import model as M
from ..errors import BtmError, InternalError
from ..ltl import formula as L
from ..monitors.base import DfaMonitor, SubsetMonitor
from ..semantics import INVERTED, TO_IR
from . import analysis
from .names import KEYWORDS, Namer, sanitize, symbol_for
from .provenance import Provenance
from .ts import (
    BOOL, FALSE, STATUS_T, TRUE, VERDICT_T, AuxVar, Case, ChoiceVar, Const, Define, EnumT,
    Instance, IntT, Ite, Member, ModuleDef, MonitorInfo, Op, Property, Ref, StateVar, Temporal,
    TransitionSystem, VarInfo, and_, binop, domain, eq, infer, int_type_of, ite, ne, not_, or_,
    refs, size,
)

S, F, R = analysis.S, analysis.F, analysis.R


@dataclass
class LowerOptions:
    liveness: bool = True  # variables not observable across ticks become definitions
    table_invar_rows: int = 32  # a table with at least this many rows: one aux VAR + INVAR per call
    atom_invar_size: int = 60  # a monitor atom bigger than this: aux VAR + INVAR
    pin_unused_choices: bool = True  # INVAR: a choice whose statement does not run takes its first value
    materialize_size: int | None = 40  # a define this big read twice or more: VAR + INVAR (None: never)
    permute_sets: bool = True  # try several coordinate orders for tuple sets
    gf_as_ctl: bool = True  # LTL `G F p` (p without temporal operators) is checked as CTL `AG AF p`


def lower(model: M.Model, monitors: dict, options: LowerOptions | None = None) -> TransitionSystem:
    return _Lowerer(model, monitors, options or LowerOptions()).run()


class _Lowerer:
    def __init__(self, model: M.Model, monitors: dict, opts: LowerOptions):
        self.model = model
        self.monitors = monitors
        self.opts = opts
        self.ts = TransitionSystem(name=model.name)
        self.namer = Namer()
        self.types: dict = {}
        self.prov = self.ts.provenance
        self.stage_count: dict = {}
        self.table_cache: dict = {}
        self.table_count: dict = {}
        self.mon_env: dict = {}
        self.mon_init: dict = {}
        self.mon_commit: set = set()
        self.step_modules: dict = {}
        self._after_status: list = []
        self.shared: dict = {}
        self.n_shared = 0
        self.def_by_name: dict = {}

    # ------------------------------------------------------------ symbols and types
    def _symbols(self):
        members: list = []
        enums = list(self.model.enums.values())
        for v in self.model.variables.values():
            if isinstance(v.type, M.EnumType):
                enums.append(v.type)
        for t in self.model.tables.values():
            if isinstance(t.result, M.EnumType):
                enums.append(t.result)
            enums.extend(p for p in t.params if isinstance(p, M.EnumType))
        for e in enums:
            members.extend(e.members)
        members += list(STATUS_T.members) + list(VERDICT_T.members) + ["pending"]
        taken: set = set()
        for m in dict.fromkeys(members):
            sym = symbol_for(m, taken) if m not in ("succ", "verdict") else symbol_for("e_" + m, taken)
            taken.add(sym)
            self.ts.symbol_names[m] = sym
            self.namer.reserve(sym)
        self.ts.constants = sorted(set(self.ts.symbol_names.values()))
        self.decode = {sym: m for m, sym in self.ts.symbol_names.items() if sym != m}

    def conv_type(self, t):
        if isinstance(t, M.IntType):
            return IntT(t.lo, t.hi)
        if isinstance(t, M.BoolType):
            return BOOL
        if isinstance(t, M.EnumType):
            return EnumT(t.name, tuple(self.ts.symbol_names[m] for m in t.members))
        raise BtmError(f"type {t} cannot be a variable type")

    def val(self, v):
        if isinstance(v, str):
            return Const(self.ts.symbol_names[v])
        return Const(v)

    def sval(self, v):
        return self.ts.symbol_names[v] if isinstance(v, str) else v

    def dmap(self, t) -> tuple:
        if isinstance(t, EnumT):
            return tuple((s, self.decode[s]) for s in t.members if s in self.decode)
        return ()

    def define(self, raw: str, expr, typ=None, prov: Provenance | None = None, comment="") -> str:
        name = self.namer.fresh(raw)
        if typ is None:
            typ = infer(expr, self.types)
        d = Define(name, typ, expr, comment)
        self.ts.defines.append(d)
        self.def_by_name[name] = d
        self.types[name] = typ
        if prov is not None:
            self.prov[name] = _with_map(prov, self.dmap(typ))
        return name

    def aux_var(self, raw: str, expr, typ, prov: Provenance, comment="") -> str:
        name = self.namer.fresh(raw)
        self.ts.aux_vars.append(AuxVar(name, typ, expr, comment))
        self.types[name] = typ
        self.prov[name] = _with_map(prov, self.dmap(typ))
        return name

    def state_var(self, raw, typ, init, prov: Provenance, comment="") -> StateVar:
        vals = domain(typ)
        if len(vals) == 1:  # NuSMV turns single-value variables into constants: so do we
            name = self.define(raw, Const(vals[0]), typ, prov, comment=comment + " (single value)")
            return StateVar(name, typ, init, None, comment)
        name = self.namer.fresh(raw)
        sv = StateVar(name, typ, init, None, comment)
        self.ts.state_vars.append(sv)
        self.types[name] = typ
        self.prov[name] = _with_map(prov, self.dmap(typ))
        return sv

    # ------------------------------------------------------------ driver
    def run(self) -> TransitionSystem:
        model = self.model
        self._symbols()
        self.poss = analysis.possible_statuses(model.root)
        live, written = analysis.state_variables(model, self.poss)
        all_stmts = model.statements()
        for s in all_stmts:
            if isinstance(s, M.MonitorStmt) and s.mode == "commit":
                self.mon_commit.add(s.monitor)

        # model variables
        env: dict = {}
        self.state_of: dict = {}
        for v in model.variables.values():
            typ = self.conv_type(v.type)
            init = None
            if v.init is not None:
                init = (self.sval(v.init),)
            elif v.init_choices:
                init = tuple(self.sval(x) for x in v.init_choices)
            if len(domain(typ)) == 1:
                init = (domain(typ)[0],)
            if (v.name not in written and init is not None and len(init) == 1) or len(domain(typ)) == 1:
                name = self.define(v.name, Const(init[0]), typ, Provenance("var", var=v.name),
                                   comment="never written: constant")
                env[v.name] = Const(init[0])
                self.ts.variables[v.name] = VarInfo(v.name, "constant", name, name, v.init)
            elif v.name in live or not self.opts.liveness:
                sv = self.state_var(v.name, typ, init, Provenance("var", var=v.name),
                                    comment=("environment " if v.env else "") + "variable")
                self.state_of[v.name] = sv
                env[v.name] = Ref(sv.name)
                self.ts.variables[v.name] = VarInfo(v.name, "state", sv.name, sv.name, v.init)
            else:
                dont_care = init[0] if init else domain(typ)[0]
                env[v.name] = Const(dont_care)
                initial = v.init if v.init is not None else (v.init_choices[0] if v.init_choices else None)
                self.ts.variables[v.name] = VarInfo(v.name, "derived", None, "", initial)
                self.ts.notes.append(f"variable {v.name} is not state: it is written before it is read in every tick")

        # monitors
        used = []
        for s in all_stmts:
            if isinstance(s, M.MonitorStmt) and s.monitor not in used:
                used.append(s.monitor)
        for name in used:
            self._monitor_modules(name)

        # the tick
        prereq = model.prerequisite
        act_root = TRUE if prereq is None else self.expr(prereq, env)
        env = self.node(model.root, act_root, env)
        env = self.stmts(model.environment, TRUE, TRUE, env, None, [])

        # latch
        for vname, info in self.ts.variables.items():
            final = env[vname]
            if info.kind == "constant":
                continue
            if info.kind == "derived":
                if not isinstance(final, Ref):
                    final = Ref(self.define(f"{vname}_final", final, prov=Provenance("stage", var=vname, detail="final")))
                info.final = final.name
                p = self.prov.get(final.name)
                if p is not None and p.kind == "stage":
                    self.prov[final.name] = _replace(p, detail="final")
                continue
            sv = self.state_of[vname]
            sv.next = final
            if isinstance(final, Ref) and final.name != sv.name:
                info.final = final.name
                p = self.prov.get(final.name)
                if p is not None and p.kind == "stage":
                    self.prov[final.name] = _replace(p, detail="final")
        for mname, info in self.ts.monitors.items():
            if info.state_instance is not None:
                inst = next(i for i in self.ts.instances if i.name == info.state_instance)
                inst.args = list(self.mon_env[mname])

        self.specs(env)
        self.materialize()
        self.ts.defines = _topo(self.ts.defines)
        return self.ts

    def materialize(self):
        """A big define read in several places becomes one VAR pinned by one INVAR.

        NuSMV expands a DEFINE at every use site; a VAR constrained by
        ``INVAR v = expr`` is built once (DESIGN.md, performance facts)."""
        limit = self.opts.materialize_size
        if limit is None:
            return
        uses: dict = {}

        def count(e):
            for r in refs(e):
                uses[r] = uses.get(r, 0) + 1

        for d in self.ts.defines:
            count(d.expr)
        for v in self.ts.state_vars:
            if v.next is not None:
                count(v.next)
        for a in self.ts.aux_vars:
            count(a.expr)
        for i in self.ts.instances:
            for a in i.args:
                count(a)
        for p in self.ts.specs:
            count(p.expr)
        keep = []
        for d in self.ts.defines:
            if uses.get(d.name, 0) >= 2 and size(d.expr) >= limit and len(domain(d.type)) > 1 \
                    and not _reads_instance(d.expr):
                self.ts.aux_vars.append(AuxVar(d.name, d.type, d.expr, d.comment or "shared: VAR + INVAR"))
                self.ts.notes.append(f"{d.name} is a VAR pinned by an INVAR (size {size(d.expr)}, {uses[d.name]} uses)")
            else:
                keep.append(d)
        self.ts.defines = keep

    # ------------------------------------------------------------ expressions
    def expr(self, e, env, spec=False):
        if isinstance(e, M.Lit):
            return self.val(e.value)
        if isinstance(e, M.Var):
            if e.name not in env:
                raise InternalError(f"variable {e.name} unknown to the lowering")
            return env[e.name]
        if isinstance(e, M.Unary):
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
        if isinstance(e, M.Binary):
            a = self.expr(e.left, env, spec)
            b = self.expr(e.right, env, spec)
            op = _BIN.get(e.op)
            if op is not None:
                return binop(op, a, b)
            if e.op in ("min", "max"):
                a, b = self.share(a), self.share(b)
                if isinstance(a, Const) and isinstance(b, Const):
                    return Const(min(a.value, b.value) if e.op == "min" else max(a.value, b.value))
                ta, tb = infer(a, self.types), infer(b, self.types)
                if e.op == "min":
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
            raise InternalError(f"binary {e.op}")
        if isinstance(e, M.Ite):
            return ite(self.expr(e.cond, env, spec), self.expr(e.then, env, spec), self.expr(e.other, env, spec))
        if isinstance(e, M.InSet):
            elems = [self.expr(x, env, spec) for x in e.elems]
            if len(e.members) > 1:
                elems = [self.share(x) for x in elems]
            members = {tuple(self.sval(v) for v in t) for t in e.members}
            return self.in_set(elems, members)
        if isinstance(e, M.TableCall):
            return self.table_call(e, env, spec)
        if isinstance(e, M.NodeStatus):
            if not spec:
                raise InternalError("node status outside a spec")
            if e.node not in self.ts.nodes:
                raise BtmError(f"unknown node {e.node!r} in a spec", e.loc)
            st, act = self.ts.nodes[e.node]
            a = self._sref(act)
            if e.status == "active":
                return a
            return and_(a, eq(self._sref(st), Const(self.ts.symbol_names[e.status])))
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

    def _sref(self, name):
        """Ref to a define, or its value when the define is a constant (for folding)."""
        d = self.def_by_name.get(name)
        return d.expr if d is not None and isinstance(d.expr, Const) else Ref(name)

    # -- set membership -------------------------------------------------------
    def member(self, e, values, dom=None):
        """`e in values`, compactly (ranges for integer runs, complements)."""
        if dom is None:
            dom = self._dom(e)
        vs = set(values)
        if dom is not None:
            vs &= set(dom)
            if not vs:
                return FALSE
            if len(vs) == len(dom):
                return TRUE
        if isinstance(e, Const):
            return Const(e.value in vs)
        if dom is not None and all(isinstance(v, bool) for v in dom):
            return e if True in vs else not_(e)
        pos = self._member_plain(e, sorted(vs, key=_sortkey), dom)
        if dom is not None and len(dom) - len(vs) <= len(vs):
            neg = not_(self._member_plain(e, [v for v in dom if v not in vs], dom))
            if size(neg) < size(pos):
                return neg
        return pos

    def _member_plain(self, e, vs, dom):
        if len(vs) == 1:
            return eq(e, Const(vs[0]))
        if all(isinstance(v, int) and not isinstance(v, bool) for v in vs):
            lo_d = min(dom) if dom else None
            hi_d = max(dom) if dom else None
            parts, singles = [], []
            for run in _runs(sorted(vs)):
                if len(run) >= 3:
                    lo, hi = run[0], run[-1]
                    conds = []
                    if lo_d is None or lo > lo_d:
                        conds.append(Op("ge", (e, Const(lo))))
                    if hi_d is None or hi < hi_d:
                        conds.append(Op("le", (e, Const(hi))))
                    parts.append(and_(*conds))
                else:
                    singles.extend(run)
            if singles:
                parts.append(eq(e, Const(singles[0])) if len(singles) == 1 else Member(e, tuple(singles)))
            return or_(*parts)
        return Member(e, tuple(vs))

    def _dom(self, e):
        t = infer(e, self.types)
        if isinstance(t, IntT):
            if t.sparse is None and t.hi - t.lo > 100000:
                return None
            return list(t.values())
        if isinstance(t, EnumT) and t.name == "?":
            return None
        return list(t.values())

    def in_set(self, elems, members: set):
        doms = [self._dom(x) for x in elems]
        ms = {m for m in members if all(d is None or m[i] in d for i, d in enumerate(doms))}
        if len(elems) == 1:
            return self.member(elems[0], {m[0] for m in ms}, doms[0])
        orders = [list(range(len(elems)))]
        if self.opts.permute_sets and len(elems) > 1:
            orders.append(orders[0][::-1])
            if len(elems) > 3:
                h = len(elems) // 2
                orders.append(orders[0][h:] + orders[0][:h])
        best = None
        for order in orders:
            f = self._tuple_set([elems[i] for i in order], {tuple(m[i] for i in order) for m in ms},
                                [doms[i] for i in order])
            if best is None or size(f) < size(best):
                best = f
        return best

    def _tuple_set(self, elems, ms, doms):
        if not ms:
            return FALSE
        if len(elems) == 1:
            return self.member(elems[0], {m[0] for m in ms}, doms[0])
        rest: dict = {}
        for m in ms:
            rest.setdefault(m[0], set()).add(m[1:])
        groups: dict = {}
        for v, r in rest.items():
            groups.setdefault(frozenset(r), []).append(v)
        parts = []
        for r, vs in sorted(groups.items(), key=lambda kv: _sortkey(min(kv[1], key=_sortkey))):
            parts.append(and_(self.member(elems[0], vs, doms[0]), self._tuple_set(elems[1:], set(r), doms[1:])))
        return or_(*parts)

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

    # ------------------------------------------------------------ nodes
    def node(self, n, act, env) -> dict:
        act_name = self.define(f"act_{n.id}", act, BOOL, Provenance("active", node=n.id), comment=f"{n.kind} {n.name} is ticked")
        A = act if isinstance(act, Const) else Ref(act_name)
        st_name = self.namer.fresh(f"st_{n.id}")
        poss = self.poss[n.id]
        status, env = self._node_body(n, A, env, st_name)
        if len(poss) == 1:
            status = Const(next(iter(poss)))
        d = Define(st_name, STATUS_T, status, f"status of {n.kind} {n.name} (if ticked)")
        self.ts.defines.append(d)
        self.def_by_name[st_name] = d
        self.types[st_name] = STATUS_T
        self.prov[st_name] = Provenance("status", node=n.id)
        self.ts.nodes[n.id] = (st_name, act_name)
        # memory next-values need st_name: done after the define exists
        pending, self._after_status = self._after_status, []
        for fn in pending:
            fn()
        return env

    def _st(self, n):
        return self._sref(self.ts.nodes[n.id][0])

    def _act(self, n):
        return self._sref(self.ts.nodes[n.id][1])

    def _node_body(self, n, A, env, st_name):
        if isinstance(n, M.Check):
            c = self.expr(n.cond, env)
            return ite(c, Const(S), Const(F)), env
        if isinstance(n, M.Action):
            returns: list = []
            env = self.stmts(n.body, A, TRUE, env, n, returns)
            arms = []
            for pc, st in returns:
                arms.append((pc, st))
                if pc == TRUE:
                    break
            return _case(arms, Const(S)), env
        if isinstance(n, (M.Sequence, M.Selector)):
            return self._seq_sel(n, A, env, st_name)
        if isinstance(n, M.Parallel):
            return self._parallel(n, A, env, st_name)
        if isinstance(n, (M.Inverter, M.Force)):
            env = self.node(n.child, A, env)
            sc = self._st(n.child)
            if isinstance(n, M.Inverter):
                mapping = dict(INVERTED)
            else:
                mapping = {S: S, F: F, R: R, n.source: n.target}
            return _map_status(sc, mapping), env
        if isinstance(n, M.Repeat):
            return self._repeat(n, A, env, st_name)
        if isinstance(n, M.OneShot):
            return self._one_shot(n, A, env, st_name)
        raise InternalError(f"unknown node {n!r}")

    def _seq_sel(self, n, A, env, st_name):
        cont = S if isinstance(n, M.Sequence) else F
        memory = analysis.has_memory(n, self.poss)
        mem = None
        if memory:
            k = len(n.children)
            mem = self.state_var(f"mem_{n.id}", IntT(0, k - 1), (0,), Provenance("memory", node=n.id, detail="index"),
                                 comment=f"{n.kind} {n.name}: child to resume at")
            M_ = Ref(mem.name)
        arms = []
        prev = None
        for i, c in enumerate(n.children):
            if i == 0:
                a = and_(A, eq(M_, Const(0))) if memory else A
            else:
                pc, pst = prev
                go_on = and_(pc, eq(pst, Const(cont)))
                a = and_(A, or_(eq(M_, Const(i)), go_on)) if memory else go_on
            env = self.node(c, a, env)
            ca, cs = self._act(c), self._st(c)
            arms.append((and_(ca, ne(cs, Const(cont))), cs))
            prev = (ca, cs)
        status = _case([x for x in arms if x[0] != FALSE], Const(cont))
        if memory:
            def latch(n=n, mem=mem):
                marms = []
                for i, c in enumerate(n.children):
                    if i > 0 and R in self.poss[c.id]:
                        marms.append((and_(self._act(c), eq(self._st(c), Const(R))), Const(i)))
                nxt = self.define(f"mem_{n.id}_next", _case(marms, Const(0)), mem.type,
                                  Provenance("memory", node=n.id, detail="index_next"))
                mem.next = Ref(nxt)
            self._after_status.append(latch)
        return status, env

    def _parallel(self, n, A, env, st_name):
        memory = analysis.has_memory(n, self.poss)
        dones = []
        effs = []
        for i, c in enumerate(n.children):
            if memory:
                d = self.state_var(f"done_{n.id}_{i}", BOOL, (False,), Provenance("memory", node=n.id, detail=f"done[{i}]"),
                                   comment=f"parallel {n.name}: child {i} already succeeded")
                dones.append(d)
                a = and_(A, not_(Ref(d.name)))
            else:
                a = A
            env = self.node(c, a, env)
            cs = self._st(c)
            effs.append(ite(Ref(dones[i].name), Const(S), cs) if memory else cs)

        def any_is(s):
            return or_(*[eq(x, Const(s)) for x in effs])

        if n.policy == "success_on_all":
            status = _case([(any_is(F), Const(F)), (any_is(R), Const(R))], Const(S))
        elif n.policy == "success_on_one":
            status = _case([(any_is(S), Const(S)), (any_is(R), Const(R))], Const(F))
        else:
            raise BtmError(f"unknown parallel policy {n.policy!r}", n.loc)
        if memory:
            def latch(n=n, dones=dones):
                keep = and_(self._act(n), eq(self._st(n), Const(R)))
                for i, (c, d) in enumerate(zip(n.children, dones)):
                    nxt = self.define(f"done_{n.id}_{i}_next", and_(keep, or_(Ref(d.name), eq(self._st(c), Const(S)))),
                                      BOOL, Provenance("memory", node=n.id, detail=f"done[{i}]_next"))
                    d.next = Ref(nxt)
            self._after_status.append(latch)
        return status, env

    def _repeat(self, n, A, env, st_name):
        env = self.node(n.child, A, env)
        sc = self._st(n.child)
        if not analysis.has_memory(n, self.poss):
            return sc, env
        cnt = self.state_var(f"cnt_{n.id}", IntT(0, n.n - 1), (0,), Provenance("memory", node=n.id, detail="count"),
                             comment=f"repeat {n.name}: successes so far")
        C = Ref(cnt.name)
        status = _case([(and_(eq(sc, Const(S)), eq(C, Const(n.n - 1))), Const(S)), (eq(sc, Const(S)), Const(R))], sc)

        def latch():
            a = self._act(n)
            nxt = _case([(and_(a, eq(sc, Const(S)), Op("lt", (C, Const(n.n - 1)))), Op("add", (C, Const(1)))),
                         (and_(a, eq(sc, Const(R))), C)], Const(0))
            cnt.next = Ref(self.define(f"cnt_{n.id}_next", nxt, cnt.type, Provenance("memory", node=n.id, detail="count_next")))
        self._after_status.append(latch)
        return status, env

    def _one_shot(self, n, A, env, st_name):
        t = EnumT("OneShot", (self.ts.symbol_names["pending"], S, F))
        os_ = self.state_var(f"os_{n.id}", t, (t.members[0],), Provenance("memory", node=n.id, detail="oneshot"),
                             comment=f"one_shot {n.name}: pending or the child's final status")
        O = Ref(os_.name)
        pending = Const(t.members[0])
        env = self.node(n.child, and_(A, eq(O, pending)), env)
        sc, ca = self._st(n.child), self._act(n.child)
        status = _case([(eq(O, pending), sc)], O)
        nxt = _case([(and_(ca, eq(sc, Const(S))), Const(S)), (and_(ca, eq(sc, Const(F))), Const(F))], O)
        os_.next = Ref(self.define(f"os_{n.id}_next", nxt, t, Provenance("memory", node=n.id, detail="oneshot_next")))
        return status, env

    # ------------------------------------------------------------ statements
    def stage(self, var, stmt, node, rc, value, env):
        k = self.stage_count[var] = self.stage_count.get(var, 0) + 1
        prev = env[var]
        typ = self.conv_type(self.model.variables[var].type)
        name = self.define(f"{var}_s{k}", ite(rc, value, prev), typ,
                           Provenance("stage", var=var, node=node.id if node else None, stmt=stmt.id, stage=k))
        self.ts.variables[var].stages.append((stmt.id, node.id if node else None, name))
        env = dict(env)
        env[var] = Ref(name)
        return env

    def ran(self, s, node, rc, monitor=None):
        """`ran_<stmt>`: statement s runs in this tick (traces show only the choices
        and monitor steps of statements that ran)."""
        self.define(f"ran_{s.id}", rc, BOOL, Provenance("aux", monitor=monitor, stmt=s.id,
                                                        node=node.id if node else None, detail="ran"),
                    comment=f"{s.id} runs in this tick")

    def stmts(self, body, rc, pc, env, node, returns) -> dict:
        """rc: run condition (node active and path); pc: path condition inside the node."""
        for s in body:
            if isinstance(s, M.Assign):
                env = self.stage(s.var, s, node, rc, self.expr(s.expr, env), env)
            elif isinstance(s, M.Choose):
                vals = tuple(self.sval(v) for v in s.values)
                if len(set(vals)) == 1:
                    value = Const(vals[0])
                else:
                    typ = self.conv_type(self.model.variables[s.var].type)
                    if isinstance(typ, IntT):
                        typ = int_type_of(vals)
                    elif isinstance(typ, EnumT):
                        typ = EnumT(typ.name, tuple(m for m in typ.members if m in vals))
                    name = self.namer.fresh(f"ch_{s.choice}")
                    self.ts.choices.append(ChoiceVar(name, typ, f"choice of {s.id}"))
                    self.types[name] = typ
                    self.prov[name] = _with_map(Provenance("choice", var=s.var, stmt=s.id, node=node.id if node else None,
                                                           detail=s.choice), self.dmap(typ))
                    value = Ref(name)
                    self.ran(s, node, rc)
                    if self.opts.pin_unused_choices and rc != TRUE:
                        # a choice matters only when its statement runs: elsewhere pin it to one
                        # value, so the reachable set does not carry every irrelevant value
                        self.ts.invars.append(or_(rc, eq(value, Const(domain(typ)[0]))))
                env = self.stage(s.var, s, node, rc, value, env)
            elif isinstance(s, M.If):
                c = self.expr(s.cond, env)
                if not isinstance(c, (Const, Ref)):
                    c = Ref(self.define(f"c_{s.id}", c, BOOL, Provenance("aux", node=node.id if node else None, stmt=s.id,
                                                                         detail="if condition")))
                env = self.stmts(s.then, and_(rc, c), and_(pc, c), env, node, returns)
                env = self.stmts(s.other, and_(rc, not_(c)), and_(pc, not_(c)), env, node, returns)
            elif isinstance(s, M.Return):
                returns.append((pc, self.expr(s.status, env)))
            elif isinstance(s, M.MonitorStmt):
                env = self.monitor_stmt(s, rc, env, node)
            else:
                raise InternalError(f"unknown statement {s!r}")
        return env

    # ------------------------------------------------------------ monitors
    def _monitor_modules(self, name):
        if name not in self.monitors:
            raise BtmError(f"monitor {name!r} is used but was not built",
                           hint="pass its automaton to lower(), or remove it with --without-monitor")
        mon = self.monitors[name]
        base = sanitize(name)
        step_mod = self.namer.fresh(f"{base}_step")
        local = Namer()
        for c in self.ts.constants:
            local.reserve(c)
        atom_params = [local.fresh(a) for a in mon.atoms]
        amap = dict(zip(mon.atoms, atom_params))

        def guard(g):
            return or_(*[and_(*[Ref(amap[a]) if pol else not_(Ref(amap[a])) for a, pol in sorted(cube)]) for cube in g])

        V = {v: Const(self.ts.symbol_names[v]) for v in VERDICT_T.members}
        vtype = VERDICT_T
        if isinstance(mon, DfaMonitor):
            qt = IntT(0, mon.n_states - 1)
            qp = local.fresh("q")
            state_params = [qp]
            succ_arms = []
            for src in range(mon.n_states):
                by_dst: dict = {}
                for s_, g, d in mon.delta:
                    if s_ == src:
                        by_dst.setdefault(d, []).extend(g)
                # the guards of one source partition the letters: the last group needs no guard;
                # a self-loop group goes last and needs no arm (the default is `q`)
                items = sorted(by_dst.items(), key=lambda kv: (kv[0] == src, kv[0]))
                for j, (d, g) in enumerate(items):
                    if j < len(items) - 1:
                        succ_arms.append((and_(eq(Ref(qp), Const(src)), guard(tuple(g))), Const(d)))
                    elif d != src:
                        succ_arms.append((eq(Ref(qp), Const(src)), Const(d)))
            succ = Case(tuple(succ_arms), Ref(qp)) if succ_arms else Ref(qp)

            def verdict_of(x):
                arms = []
                for v in ("unsafe", "safe"):
                    sts = [i for i in range(mon.n_states) if mon.verdicts[i] == v]
                    if sts:
                        arms.append((_member_int(x, sts, mon.n_states), V[v]))
                return _case(arms, V["unknown"])

            step = ModuleDef(step_mod, state_params + atom_params,
                             defines=[Define("succ", qt, succ), Define("verdict", vtype, verdict_of(Ref("succ")))],
                             template="monitor_step.smv.j2",
                             comment=f"monitor {name} (dfa, {mon.n_states} states): one step from state {qp}")
            succ_names = ["succ"]
            init_vals = [Const(mon.initial)]
            state_types = [qt]
            state_meaning = ["q"]
            cur_verdict = verdict_of
        elif isinstance(mon, SubsetMonitor):
            b = mon.buchi
            st_names = {s: local.fresh(f"q_{s}") for s in b.states}
            state_params = [st_names[s] for s in b.states]
            defines = []
            succ_names = []
            for d in b.states:
                e = or_(*[and_(Ref(st_names[s_]), guard(g)) for s_, g, d2 in b.edges if d2 == d])
                sn = local.fresh(f"succ_{d}")
                succ_names.append(sn)
                defines.append(Define(sn, BOOL, e))
            safe = mon.safe_states()

            def verdict_from(cells):
                return _case([(not_(or_(*cells)), V["unsafe"]),
                              (or_(*[c for s, c in zip(b.states, cells) if s in safe]), V["safe"])], V["unknown"])

            defines.append(Define("verdict", vtype, verdict_from([Ref(s) for s in succ_names])))
            step = ModuleDef(step_mod, state_params + atom_params, defines=defines, template="monitor_step.smv.j2",
                             comment=f"monitor {name} (subset of {len(b.states)} Buchi states): one step")
            init_vals = [Const(s == b.initial) for s in b.states]
            state_types = [BOOL] * len(b.states)
            state_meaning = list(b.states)
            cur_verdict = None
        else:
            raise InternalError(f"unknown monitor type {type(mon).__name__}")
        self.ts.modules.append(step)
        self.step_modules[name] = (step, succ_names, init_vals, state_types, state_meaning, len(state_params))
        info = MonitorInfo(name, mon.encoding, None, None, [], state_meaning)
        if name in self.mon_commit and state_params and all(len(domain(t)) > 1 for t in state_types):
            smod = self.namer.fresh(f"{base}_monitor")
            nq = [local.fresh(f"n{p}") for p in state_params]
            svars = [StateVar(p, t, (iv.value,), Ref(q)) for p, t, iv, q in zip(state_params, state_types, init_vals, nq)]
            if cur_verdict is not None:
                vdef = cur_verdict(Ref(state_params[0]))
            else:
                vdef = verdict_from([Ref(p) for p in state_params])
            sm = ModuleDef(smod, nq, vars=svars, defines=[Define("verdict", vtype, vdef)],
                           template="monitor_state.smv.j2",
                           comment=f"monitor {name}: state before the tick (next = last commit's result)")
            self.ts.modules.append(sm)
            inst = self.namer.fresh(f"mon_{base}")
            self.ts.instances.append(Instance(inst, smod, [], f"state of monitor {name}"))
            syms = [f"{inst}.{p}" for p in state_params]
            for sym, t, meaning in zip(syms, state_types, state_meaning):
                self.types[sym] = t
                self.prov[sym] = Provenance("monitor_state", monitor=name, detail=meaning)
            self.types[f"{inst}.verdict"] = vtype
            self.prov[f"{inst}.verdict"] = Provenance("verdict", monitor=name, detail="current")
            info.state_module, info.state_instance, info.state_symbols = smod, inst, syms
            self.mon_env[name] = [Ref(s) for s in syms]
        else:
            self.mon_env[name] = list(init_vals)
        self.ts.monitors[name] = info

    def monitor_stmt(self, s: M.MonitorStmt, rc, env, node):
        mon = self.monitors[s.monitor]
        decl = self.model.monitors[s.monitor]
        step, succ_names, init_vals, state_types, meaning, nstate = self.step_modules[s.monitor]
        nid = node.id if node else None
        atoms = []
        for a in mon.atoms:
            if a not in decl.atoms:
                raise BtmError(f"monitor {s.monitor}: atom {a} has no condition", decl.loc)
            x = self.expr(decl.atoms[a], env)
            if size(x) > self.opts.atom_invar_size:
                x = Ref(self.aux_var(f"{sanitize(s.monitor)}_{a}_at_{s.id}", x, BOOL,
                                     Provenance("aux", monitor=s.monitor, stmt=s.id, node=nid, detail=f"atom {a}")))
            atoms.append(x)
        q_in = self.mon_env[s.monitor]
        inst = self.namer.fresh(f"{sanitize(s.monitor)}_at_{s.id}")
        self.ts.instances.append(Instance(inst, step.name, list(q_in) + atoms, f"{s.mode} {s.monitor} at {s.id}"))
        for d in step.defines:
            sym = f"{inst}.{d.name}"
            self.types[sym] = d.type
            if d.name == "verdict":
                self.prov[sym] = Provenance("verdict", monitor=s.monitor, stmt=s.id, node=nid, detail="step")
            else:
                det = meaning[succ_names.index(d.name)] if d.name in succ_names else d.name
                self.prov[sym] = Provenance("monitor_state", monitor=s.monitor, stmt=s.id, node=nid,
                                            detail=("succ" if det == "q" else f"succ {det}"))
        verdict = Ref(f"{inst}.verdict")
        self.ran(s, node, rc, monitor=s.monitor)
        env = self.stage(s.var, s, node, rc, verdict, env)
        self.ts.monitors[s.monitor].steps.append((s.id, nid, inst))
        if s.mode == "commit":
            U, Sf = Const(self.ts.symbol_names["unsafe"]), Const(self.ts.symbol_names["safe"])
            if s.reset == "reset":
                reset = or_(eq(verdict, U), eq(verdict, Sf))
            elif s.reset == "reset_on_failure":
                reset = eq(verdict, U)
            elif s.reset == "no_reset":
                reset = FALSE
            else:
                raise BtmError(f"unknown reset policy {s.reset!r}", s.loc)
            new = []
            for i, (sn, iv, t, mean) in enumerate(zip(succ_names, init_vals, state_types, meaning)):
                e = ite(rc, ite(reset, iv, Ref(f"{inst}.{sn}")), q_in[i])
                label = "q" if mean == "q" else sanitize(mean)
                nm = self.define(f"{sanitize(s.monitor)}_{label}_after_{s.id}", e, t,
                                 Provenance("monitor_state", monitor=s.monitor, stmt=s.id, node=nid,
                                            detail="after" if mean == "q" else f"after {mean}"))
                new.append(Ref(nm))
            self.mon_env[s.monitor] = new
        return env

    # ------------------------------------------------------------ specs
    def specs(self, env_final):
        env = {}
        for vname, info in self.ts.variables.items():
            if info.kind == "state":
                env[vname] = Ref(info.symbol)
            elif info.kind == "constant":
                env[vname] = Const(self._const_of(info))
        used = set()
        for spec in self.model.specs.values():
            name = spec.name if (sanitize(spec.name) == spec.name and spec.name not in KEYWORDS) else sanitize(spec.name) + "_spec"
            while name in used:
                name += "_2"
            used.add(name)
            if spec.kind == "invariant":
                e = self.expr(spec.expr, env, spec=True)
            elif spec.kind == "ltl" and self.opts.gf_as_ctl and _is_gf(spec.formula):
                # A G F p ≡ AG AF p on a total transition relation (every state of
                # ours has a successor); NuSMV's CTL fixpoint is far cheaper than
                # its LTL tableau, and the counterexample is still a lasso.
                p = self.formula(spec.formula.arg.arg, env)
                self.ts.specs.append(Property(name, "ctl", Temporal("AG", (Temporal("AF", (p,)),)),
                                              comment=f"{spec.name} (LTL G F p checked as AG AF p)",
                                              spec=spec.name))
                continue
            elif spec.kind in ("ltl", "ctl"):
                e = self.formula(spec.formula, env)
            else:
                raise BtmError(f"unknown spec kind {spec.kind!r}", spec.loc)
            self.ts.specs.append(Property(name, spec.kind, e, comment=spec.name, spec=spec.name))

    def _const_of(self, info):
        d = next(d for d in self.ts.defines if d.name == info.symbol)
        return d.expr.value

    def formula(self, f, env):
        if isinstance(f, L.Const):
            return Const(f.value)
        if isinstance(f, L.Atom):
            p = f.payload
            if isinstance(p, M.Expr):
                return self.expr(p, env, spec=True)
            raise InternalError(f"spec atom without a checked condition: {p!r}")
        if isinstance(f, L.Not):
            return not_(self.formula(f.arg, env))
        if isinstance(f, L.BinOp):
            a, b = self.formula(f.left, env), self.formula(f.right, env)
            if f.op in ("and", "or", "implies", "iff"):
                return binop(f.op, a, b)
            if f.op == "U":
                return Temporal("U", (a, b))
            if f.op == "R":
                return Temporal("V", (a, b))
            if f.op == "W":
                return or_(Temporal("U", (a, b)), Temporal("G", (a,)))
        if isinstance(f, L.UnOp):
            return Temporal(f.op, (self.formula(f.arg, env),))
        if isinstance(f, L.PathQ):
            p = f.path
            if isinstance(p, L.UnOp):
                return Temporal(f.quant + p.op, (self.formula(p.arg, env),))
            if isinstance(p, L.BinOp) and p.op == "U":
                return Temporal(f.quant + "U", (self.formula(p.left, env), self.formula(p.right, env)))
            raise BtmError(f"CTL path formula {f.quant} must apply to X, G, F or U")
        raise InternalError(f"cannot lower formula {f!r}")


_BIN = TO_IR


def _is_gf(f) -> bool:
    """f is G F p with p free of temporal operators."""
    return (isinstance(f, L.UnOp) and f.op == "G" and isinstance(f.arg, L.UnOp) and f.arg.op == "F"
            and not L.is_temporal(f.arg.arg))


def _reads_instance(e) -> bool:
    return any("." in r for r in refs(e))


def _case(arms, default):
    out = []
    for c, v in arms:
        if c == FALSE:
            continue
        if c == TRUE:
            default = v
            break
        out.append((c, v))
    while out and out[-1][1] == default:
        out.pop()
    if not out:
        return default
    if len(out) == 1:
        return ite(out[0][0], out[0][1], default)
    return Case(tuple(out), default)


def _map_status(sc, mapping):
    if isinstance(sc, Const):
        return Const(mapping[sc.value])
    arms = [(eq(sc, Const(k)), Const(v)) for k, v in mapping.items() if k != v]
    if not arms:
        return sc
    return _case(arms, sc)


def _member_int(x, values, n):
    values = sorted(set(values))
    if len(values) == n:
        return TRUE
    if len(values) == 1:
        return eq(x, Const(values[0]))
    return Member(x, tuple(values))


def _runs(vs):
    run = [vs[0]]
    for v in vs[1:]:
        if v == run[-1] + 1:
            run.append(v)
        else:
            yield run
            run = [v]
    yield run


def _sortkey(v):
    return (0, v, "") if isinstance(v, (int, bool)) else (1, 0, str(v))


def _with_map(p: Provenance, m: tuple) -> Provenance:
    return _replace(p, decode_map=m) if m else p


def _replace(p: Provenance, **kw) -> Provenance:
    from dataclasses import replace

    return replace(p, **kw)


def _topo(defines):
    """Stable topological order (each define after the defines it reads)."""
    by = {d.name: d for d in defines}
    out, done, busy = [], set(), set()

    def visit(d):
        if d.name in done:
            return
        if d.name in busy:
            raise InternalError(f"cyclic definition {d.name}")
        busy.add(d.name)
        for r in sorted(refs(d.expr)):
            if r in by:
                visit(by[r])
        busy.discard(d.name)
        done.add(d.name)
        out.append(d)

    import sys

    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 10000 + 4 * len(defines)))
    try:
        for d in defines:
            visit(d)
    finally:
        sys.setrecursionlimit(old)
    return out
