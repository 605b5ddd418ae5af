"""The lowering's shared state and symbol table: names, types, provenance.

`Symbols` is the base of the lowering (ir/lower/__init__.py composes it with
the expression, node, statement, monitor and spec parts). It owns the
`TransitionSystem` being built and every way of adding a symbol to it.
"""
from __future__ import annotations

from dataclasses import replace

from ...dsl import model as M
from ...errors import BtmError
from ...semantics import PENDING, TICK_STATUSES, Status, Verdict
from ..names import Namer, symbol_for
from ..provenance import Provenance
from ..ts import BOOL, AuxVar, Const, Define, EnumT, IntT, Ref, StateVar, TransitionSystem, domain, domain_size, infer
from .options import LowerOptions


class Symbols:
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
        self.safety_vars: list = []  # ir/lower/safety.py

    def _symbols(self):
        """One legal SMV symbol for every enum member, status, verdict and `pending`."""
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
        members += [s.value for s in TICK_STATUSES] + [v.value for v in Verdict] + [PENDING]
        if any(isinstance(n, M.BtNode) for n in self.model.nodes()):
            members.append(Status.SKIPPED.value)  # BT.CPP's fourth status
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
            return IntT(t.lo, t.hi, t.sparse)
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
            self.prov[name] = with_map(prov, self.dmap(typ))
        return name

    def aux_var(self, raw: str, expr, typ, prov: Provenance, comment="") -> str:
        name = self.namer.fresh(raw)
        self.ts.aux_vars.append(AuxVar(name, typ, expr, comment))
        self.types[name] = typ
        self.prov[name] = with_map(prov, self.dmap(typ))
        return name

    def state_var(self, raw, typ, init, prov: Provenance, comment="") -> StateVar:
        if domain_size(typ) == 1:  # NuSMV turns single-value variables into constants: so do we
            name = self.define(raw, Const(domain(typ)[0]), typ, prov, comment=comment + " (single value)")
            return StateVar(name, typ, init, None, comment)
        name = self.namer.fresh(raw)
        sv = StateVar(name, typ, init, None, comment)
        self.ts.state_vars.append(sv)
        self.types[name] = typ
        self.prov[name] = with_map(prov, self.dmap(typ))
        return sv

    def _sref(self, name):
        """Ref to a define, or its value when the define is a constant (for folding)."""
        d = self.def_by_name.get(name)
        return d.expr if d is not None and isinstance(d.expr, Const) else Ref(name)


def with_map(p: Provenance, m: tuple) -> Provenance:
    return replace(p, decode_map=m) if m else p
