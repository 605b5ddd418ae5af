"""Temporal formulas, monitors, specs and views.

Temporal formulas become `Formula`s whose maximal temporal-free subformulas
are single `Atom(expr)`s (monitors are then abstracted to p0, p1, … by
`ltl.abstraction.abstract`).
"""
from __future__ import annotations

from ...errors import BtmError
from ...ltl import formula as F
from ...ltl.abstraction import abstract
from .. import ast_nodes as P
from .. import model as m
from ..limits import check_size
from .common import Ctx, _err, input_file


def _literal(e: m.Expr) -> F.Formula:
    """An atom with its negations pulled out (`a != b` is `not (a == b)`), so
    that a condition and its negation share one predicate p_i, as in the paper."""
    if isinstance(e, m.Unary) and e.op == "not":
        return F.Not(_literal(e.arg))
    if isinstance(e, m.Binary) and e.op == "!=":
        return F.Not(F.Atom(m.Binary("==", e.left, e.right, e.type, e.loc)))
    return F.Atom(e)


class Formulas:
    """Part of `Checker`: LTL/CTL formulas, monitors, specs and views."""

    def _has_temporal(self, ast) -> bool:
        if isinstance(ast, P.PathE):
            return True
        if isinstance(ast, P.Unop) and ast.op in P.TEMPORAL_UNARY:
            return True
        if isinstance(ast, P.Binop) and ast.op in P.TEMPORAL_BINARY:
            return True
        for v in vars(ast).values():
            if isinstance(v, P.A) and self._has_temporal(v):
                return True
            if isinstance(v, list):
                for x in v:
                    if isinstance(x, P.A) and self._has_temporal(x):
                        return True
                    if isinstance(x, tuple) and any(isinstance(y, P.A) and self._has_temporal(y) for y in x):
                        return True
                    if isinstance(x, tuple):
                        for y in x:
                            if isinstance(y, list) and any(self._has_temporal(z) for z in y):
                                return True
        return False

    def _formula(self, ast, ctx, kind, under_q=False) -> F.Formula:
        """kind 'ltl' | 'ctl'. Maximal temporal-free subformulas become Atom(expr)."""
        if not self._has_temporal(ast):
            e = self._bool(ast, ctx)
            if isinstance(e, m.Lit):
                return F.TRUE if e.value else F.FALSE
            return _literal(e)
        if isinstance(ast, P.Unop) and ast.op == "not":
            return F.Not(self._formula(ast.arg, ctx, kind))
        if isinstance(ast, P.Binop) and ast.op in ("and", "or", "implies", "iff"):
            return F.BinOp(ast.op, self._formula(ast.left, ctx, kind), self._formula(ast.right, ctx, kind))
        if isinstance(ast, P.PathE):
            if kind != "ctl":
                raise _err("CTL path quantifier in an LTL formula", ast.loc,
                           "write the spec as `ctl …`, or drop A/E for LTL")
            inner = ast.inner
            ok = (isinstance(inner, P.Unop) and inner.op in P.TEMPORAL_UNARY) or (
                isinstance(inner, P.Binop) and inner.op == "U")
            if not ok:
                raise _err(f"{ast.quant}[…] needs an until inside: {ast.quant}[p U q]", ast.loc)
            return F.PathQ(ast.quant, self._formula(inner, ctx, kind, under_q=True))
        if isinstance(ast, P.Unop) and ast.op in P.TEMPORAL_UNARY:
            if kind == "ctl" and not under_q:
                raise _err(f"CTL needs a path quantifier before {ast.op}", ast.loc,
                           f"write A{ast.op} or E{ast.op}")
            return F.UnOp(ast.op, self._formula(ast.arg, ctx, kind))
        if isinstance(ast, P.Binop) and ast.op in P.TEMPORAL_BINARY:
            if kind == "ctl" and (not under_q or ast.op != "U"):
                raise _err(f"CTL needs a path quantifier around {ast.op}", ast.loc,
                           "write A[p U q] or E[p U q]")
            return F.BinOp(ast.op, self._formula(ast.left, ctx, kind), self._formula(ast.right, ctx, kind))
        raise _err("temporal operator inside a condition", ast.loc,
                   "temporal operators combine conditions with not/and/or/->; "
                   "they cannot appear inside arithmetic, comparisons, if or case")

    def _monitor(self, d) -> m.MonitorDecl:
        ctx = Ctx(f"monitor '{d.name}'")
        if isinstance(d, P.MonitorLtl):
            f = self._formula(d.formula, ctx, "ltl")
            abstracted, atoms = abstract(f)
            return m.MonitorDecl(d.name, abstracted, atoms, None, d.loc)
        path = input_file(self.base_dir, d.file, d.file_loc, "never claim file")
        atoms = {}
        for pname, expr, loc in d.where:
            if pname in atoms:
                raise _err(f"predicate '{pname}' is given twice", loc)
            atoms[pname] = self._bool(expr, ctx)
        # read the claim now, so that a malformed claim or a predicate without a
        # `where` binding is reported when the model is loaded
        from ...ltl.never_claim import parse_never_claim

        try:
            text = path.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as exc:
            raise _err(f"cannot read never claim \"{d.file}\": {exc}", d.file_loc) from None
        try:
            parse_never_claim(text, atoms=tuple(sorted(atoms)), file=str(path))
        except BtmError as exc:
            if "undeclared atom" in exc.message:
                raise _err(f"{exc.message} in never claim \"{d.file}\"", d.loc,
                           "bind every predicate of the claim: where p0 = cond, p1 = cond") from None
            raise
        return m.MonitorDecl(d.name, None, atoms, str(path), d.loc)

    def _spec(self, s: P.SpecDecl) -> m.Spec:
        if s.kind == "lemma":  # an invariant, proved first and then assumed
            if self._has_temporal(s.formula):
                raise _err("a lemma is an invariant: a condition without temporal operators", s.formula.loc,
                           f"write `spec {s.name} = ltl …` for a temporal property")
            expr = self._bool(s.formula, Ctx(f"lemma '{s.name}'", status=True, stages=True))
            return m.Spec(s.name, "invariant", expr=expr, loc=s.loc, lemma=True)
        ctx = Ctx(f"spec '{s.name}'", status=True, stages=True)
        if s.kind == "invariant":
            if self._has_temporal(s.formula):
                raise _err("an invariant is a condition without temporal operators", s.formula.loc,
                           f"write `spec {s.name} = ltl …` for a temporal property")
            return m.Spec(s.name, "invariant", expr=self._bool(s.formula, ctx), loc=s.loc)
        f = self._formula(s.formula, ctx, s.kind)  # CTL structure is enforced while building
        return m.Spec(s.name, s.kind, formula=f, loc=s.loc)

    def _view(self, v: P.ViewDecl) -> dict:
        out = {}
        ctx = Ctx(f"view '{v.name}'", status=True)
        for key, val, loc in v.items:
            if key in out:
                raise _err(f"view key '{key}' is given twice", loc)
            if isinstance(val, (P.SetE, P.RangeE)) or (
                    isinstance(val, P.Name) and self.decls.get(val.name, ("",))[0] == "constant"
                    and isinstance(self._const(val.name, val.loc), tuple)):
                members = self._set(val)[0]
                check_size(len(members), loc, f"view key '{key}'")
                out[key] = frozenset(members)  # views are drawn cell by cell
                continue
            e = self._expr(val, ctx)
            out[key] = e.value if isinstance(e, m.Lit) else e
        return out
