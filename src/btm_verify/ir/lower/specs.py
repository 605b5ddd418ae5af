"""Lowering of specs: invariants, LTL and CTL properties over the pre-tick state.

Specs read the state before a tick (state variables and constants), node
statuses of the tick taken from that state, and never a stage. LTL ``G F p``
with p free of temporal operators is checked as CTL ``AG AF p`` when
`LowerOptions.gf_as_ctl` (equivalent here: every state has a successor).
A syntactically safe LTL spec is an invariant over its monitors (safety.py)
when `LowerOptions.safety_as_invariant`.
"""
from __future__ import annotations

from ...errors import BtmError, InternalError
from ...dsl import model as M
from ...ltl import formula as L
from ...monitors.safety import safety_monitors
from ..names import KEYWORDS, sanitize
from ..ts import Const, Property, Ref, Temporal, binop, not_, or_
from .safety import SafetySpecs


class Specs(SafetySpecs):
    """Mixin of the lowering (needs `Symbols`, `Expressions`)."""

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
            elif spec.kind == "ltl" and self.opts.gf_as_ctl and is_gf(spec.formula):
                # A G F p ≡ AG AF p on a total transition relation (every state of
                # ours has a successor); NuSMV's CTL fixpoint is far cheaper than
                # its LTL tableau, and the counterexample is still a lasso.
                p = self.formula(spec.formula.arg.arg, env)
                self.ts.specs.append(Property(name, "ctl", Temporal("AG", (Temporal("AF", (p,)),)),
                                              comment=f"{spec.name} (LTL G F p checked as AG AF p)",
                                              spec=spec.name))
                continue
            elif spec.kind == "ltl" and self.opts.safety_as_invariant \
                    and (mons := safety_monitors(spec.name, spec.formula)) is not None:
                # a bad prefix kills a monitor: the spec holds iff no monitor ever dies
                self.ts.specs.append(Property(name, "invariant", self.safety_invariant(name, mons, env),
                                              comment=f"{spec.name} (LTL safety checked as an invariant "
                                                      f"of its monitors)", spec=spec.name))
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
        """The IR expression (with `Temporal` operators) of an LTL/CTL formula."""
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


def is_gf(f) -> bool:
    """f is G F p with p free of temporal operators."""
    return (isinstance(f, L.UnOp) and f.op == "G" and isinstance(f.arg, L.UnOp) and f.arg.op == "F"
            and not L.is_temporal(f.arg.arg))
