"""IR → .smv text through the jinja2 templates of smv_templates/ (see `template_dir`).

Only knows ir/ts.py (never the tree). The output is accepted by NuSMV 2.5.4
and nuXmv: no max()/min()/abs() builtins (ite instead), boolean case
conditions with a final `TRUE` arm, no next() in INVAR, fully parenthesised
binary operators with spaces (``-`` is legal inside identifiers), no range
constants inside `in` (NuSMV 2.5.4 cannot print traces of them), and
C semantics for div/mod made explicit whenever an operand can be negative
(so the engine's own convention for negative operands never matters).
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import jinja2

from ..errors import InternalError
from ..ir.names import KEYWORDS
from .fold import choice_set, fold_choices
from .order import variable_order
from ..ir.ts import (
    BoolT, Case, ChoiceVar, Const, EnumT, Expr, IntT, Ite, Member, Op, Ref, Temporal, TransitionSystem, eq,
    infer, or_, ordered_refs,
)

_BINOPS = {
    "and": "&", "or": "|", "implies": "->", "iff": "<->", "eq": "=", "ne": "!=", "lt": "<", "le": "<=",
    "gt": ">", "ge": ">=", "add": "+", "sub": "-", "mul": "*",
}


def template_dir() -> Path:
    """The .smv templates: btm_verify/smv_templates in an installed wheel (setup.py copies
    the top-level smv_templates/ there), else the checkout's smv_templates/ (editable install)."""
    packaged = Path(__file__).resolve().parents[1] / "smv_templates"
    if (packaged / "main.smv.j2").is_file():
        return packaged
    return Path(__file__).resolve().parents[3] / "smv_templates"


@lru_cache(maxsize=1)
def _env() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(template_dir())),
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )


def type_str(t) -> str:
    if isinstance(t, BoolT):
        return "boolean"
    if isinstance(t, IntT):
        if t.sparse is not None:
            return "{" + ", ".join(str(v) for v in t.sparse) + "}"
        return f"{t.lo}..{t.hi}"
    if isinstance(t, EnumT):
        return "{" + ", ".join(str(m) for m in t.members) + "}"
    raise InternalError(f"no SMV type for {t!r}")


def const_str(v) -> str:
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    return str(v)


class Printer:
    """Expression printer; `types` gives symbol types for div/mod sign analysis."""

    def __init__(self, types: dict):
        self.types = types

    def __call__(self, e: Expr, top: bool = False) -> str:
        return self.p(e, top)

    def p(self, e, top=False) -> str:
        if isinstance(e, Const):
            return const_str(e.value)
        if isinstance(e, Ref):
            return e.name
        if isinstance(e, Op):
            if e.op == "not":
                return "!" + self.p(e.args[0])
            if e.op == "neg":
                return "(- " + self.p(e.args[0]) + ")"
            if e.op in ("div", "mod"):
                return self.divmod(e)
            sym = _BINOPS[e.op]
            return "(" + f" {sym} ".join(self.p(a) for a in e.args) + ")"
        if isinstance(e, Ite):
            return f"({self.p(e.cond)} ? {self.p(e.then)} : {self.p(e.other)})"
        if isinstance(e, Case):
            arms = [f"{self.p(c)} : {self.p(v)};" for c, v in e.arms] + [f"TRUE : {self.p(e.default)};"]
            if top:
                return "case\n      " + "\n      ".join(arms) + "\n    esac"
            return "case " + " ".join(arms) + " esac"
        if isinstance(e, Member):
            return f"({self.p(e.arg)} in {{{', '.join(const_str(v) for v in e.values)}}})"
        if isinstance(e, Temporal):
            op, args = e.op, e.args
            if op in ("X", "G", "F", "AX", "AG", "AF", "EX", "EG", "EF"):
                return f"{op} {self.p(args[0])}" if top else f"({op} {self.p(args[0])})"
            if op in ("U", "V"):
                return f"({self.p(args[0])} {op} {self.p(args[1])})"
            if op in ("AU", "EU"):
                return f"{op[0]} [ {self.p(args[0])} U {self.p(args[1])} ]"
        raise InternalError(f"cannot print {e!r}")

    def divmod(self, e: Op) -> str:
        a, b = e.args
        ta, tb = infer(a, self.types), infer(b, self.types)
        pa, pb = self.p(a), self.p(b)
        if ta.lo >= 0 and tb.lo > 0:  # no sign question: every engine agrees
            return f"({pa} {'/' if e.op == 'div' else 'mod'} {pb})"
        abs_a = pa if ta.lo >= 0 else f"({pa} < 0 ? (- {pa}) : {pa})"
        abs_b = pb if tb.lo > 0 else (f"(- {pb})" if tb.hi < 0 else f"({pb} < 0 ? (- {pb}) : {pb})")
        if e.op == "mod":  # remainder takes the dividend's sign
            r = f"({abs_a} mod {abs_b})"
            return r if ta.lo >= 0 else f"({pa} < 0 ? (- {r}) : {r})"
        q = f"({abs_a} / {abs_b})"  # quotient truncates toward zero
        neg_a = ta.lo < 0
        neg_b = tb.lo <= 0
        if neg_a and neg_b:
            if tb.hi < 0:
                return f"({pa} < 0 ? {q} : (- {q}))"
            return f"(({pa} < 0) = ({pb} < 0) ? {q} : (- {q}))"
        if neg_a:
            return f"({pa} < 0 ? (- {q}) : {q})"
        return f"(- {q})"  # b < 0 <= a


def _check_name(n: str):
    base = n.split(".")
    for part in base:
        if part in KEYWORDS or part.startswith("__") or not part or "-" in part:
            raise InternalError(f"illegal SMV name {n!r}")


def render(ts: TransitionSystem) -> str:
    types = ts.types()
    pr = Printer(types)
    env = _env()

    modules = []
    for m in ts.modules:
        for x in list(m.params) + [v.name for v in m.vars] + [d.name for d in m.defines]:
            _check_name(x)
        mctx = {
            "name": m.name,
            "params": m.params,
            "comment": m.comment,
            "vars": [
                {"name": v.name, "type": type_str(v.type), "init": _init_str(v.init), "next": pr(v.next)}
                for v in m.vars
            ],
            "defines": [{"name": d.name, "expr": pr(d.expr, top=True)} for d in m.defines],
        }
        modules.append(env.get_template(m.template).render(m=mctx).rstrip())

    for group in (ts.state_vars, ts.choices, ts.aux_vars, ts.defines):
        for d in group:
            _check_name(d.name)
    folded = fold_choices(ts)  # choices that only pick a next value: a set in next(), not state
    by_var, ctypes = folded.by_var(), {c.name: c.type for c in ts.choices}
    assigns = []
    for v in ts.state_vars:
        if v.init is not None:
            assigns.append(f"init({v.name}) := {_init_str(v.init)};")
        if v.name in by_var:
            f = by_var[v.name]
            values = choice_set(ctypes[f.choice], type_str)
            value = values if f.cond is None else f"({pr(f.cond)} ? {values} : {pr(f.prev)})"
            assigns.append(f"next({v.name}) := {value}; -- the choice {f.choice}")
        elif v.next is not None:
            assigns.append(f"next({v.name}) := {pr(v.next, top=True)};")
    invars = [f"{a.name} = {pr(a.expr)}" for a in ts.aux_vars]
    invars += [pr(e) for i, e in enumerate(ts.invars) if i not in folded.invars]
    invars += [pr(or_(s.cond, eq(Ref(s.stage), s.prev))) for s in folded.stages if s.cond is not None]
    inits = [pr(e) for e in ts.inits]
    kw = {"invariant": "INVARSPEC", "ltl": "LTLSPEC", "ctl": "SPEC"}
    specs = [{"keyword": kw[p.kind], "name": p.name, "expr": pr(p.expr, top=True), "comment": p.comment}
             for p in ts.specs]
    return env.get_template("main.smv.j2").render(
        title=f"model {ts.name}",
        modules=modules,
        constants=ts.constants,
        var_blocks=_var_blocks(ts, folded.removed, folded.stages),
        instances=[
            {"name": i.name, "call": i.module + (f"({', '.join(pr(a) for a in i.args)})" if i.args else ""),
             "comment": i.comment}
            for i in ts.instances
        ],
        defines=[{"name": d.name, "expr": pr(d.expr, top=True), "comment": d.comment} for d in ts.defines
                 if d.name not in folded.removed],
        assigns=assigns,
        invars=invars,
        inits=inits,
        specs=specs,
    )


_GROUPS = ("state: what persists from one tick to the next", "choices used by this tick (free in every state)",
           "shared sub-expressions, pinned by INVAR below")


def _var_blocks(ts: TransitionSystem, removed, stages=()) -> list[dict]:
    """The VAR blocks in declaration order (NuSMV's BDD order): the state
    variables, choices and pinned sub-expressions of no block in
    `ts.var_blocks`, as three groups, then ts.var_blocks (ir/lower/order.py).
    When NuSMV gets no order file either (smv/order.py: no comparisons between
    state variables) the state variables come in the order the tick first reads
    them, each choice right after the variable it writes (`_beside_writes`)."""
    ctypes = {c.name: c for c in ts.choices}
    choices = [c for c in ts.choices if c.name not in removed]
    choices += [ChoiceVar(s.stage, ctypes[s.choice].type, f"stage = {ctypes[s.choice].comment or s.choice} "
                          "(smv/fold.py)") for s in stages]
    groups = (ts.state_vars, choices, ts.aux_vars)
    decl = {v.name: {"name": v.name, "type": type_str(v.type), "comment": v.comment} for g in groups for v in g}
    placed = {n for _, names in ts.var_blocks for n in names}
    if not ts.var_blocks and choices and variable_order(ts) is None:
        groups = (_beside_writes(ts, choices), [], ts.aux_vars)
        heads = (_GROUPS[0] + "; in the order the tick first reads them, each choice after the variable it writes",
                 *_GROUPS[1:])
        return [b for b in ({"comment": h, "vars": [decl[v.name] for v in g]} for h, g in zip(heads, groups))
                if b["vars"]]
    out = [{"comment": h, "vars": [decl[v.name] for v in g if v.name not in placed]} for h, g in zip(_GROUPS, groups)]
    out += [{"comment": c, "vars": [decl[n] for n in names if n in decl]} for c, names in ts.var_blocks]
    return [b for b in out if b["vars"]]


def _beside_writes(ts: TransitionSystem, choices) -> list:
    """The state variables in the order the tick first reads them (`_first_reads`), each followed
    by the choices that write it (its next value depends on them: the transition relation stays
    local in the BDD, as in BehaVerify's .smv where a choice's stage VAR is declared next to the
    variable). Measured on the VMCAI BlueROV (docs/migrating-from-behaverify.md): choices beside
    their variable, `AG AX` 4.5 s CPU against 45 s with the choices in a group of their own; the
    first-read order, its reachable states 0.03 s CPU against 2.3 s in declaration order."""
    after: dict = {}
    rest = []
    for c in choices:
        var = getattr(ts.provenance.get(c.name), "var", None)
        (after.setdefault(var, []) if var is not None else rest).append(c)
    out = []
    for v in _first_reads(ts):
        out.append(v)
        out += after.pop(v.name, [])
    return out + [c for cs in after.values() for c in cs] + rest


def _first_reads(ts: TransitionSystem) -> list:
    """The state variables in the order the tick's defines (written in tick order) first read them,
    a choice's read counting for the variable it writes; then the rest in declaration order.
    Variables read together in one step of the tick end up near each other in NuSMV's BDD order
    (its declaration order when it gets no order file)."""
    state = {v.name: v for v in ts.state_vars}
    writes = {c.name: getattr(ts.provenance.get(c.name), "var", None) for c in ts.choices}
    seen: dict = {}
    for d in ts.defines:
        for n in ordered_refs(d.expr):
            n = writes.get(n) or n
            if n in state:
                seen.setdefault(n, None)
    return [state[n] for n in seen] + [v for v in ts.state_vars if v.name not in seen]


def _init_str(init) -> str:
    if len(init) == 1:
        return const_str(init[0])
    return "{" + ", ".join(const_str(v) for v in init) + "}"


def assumptions(ts: TransitionSystem, names) -> str:
    """``INVAR`` lines that assume the invariant properties `names` (proved lemmas),
    to append to the .smv of `ts` (its last module is `main`). Sound once each is
    proved: the states it removes are unreachable, so the reachable states and the
    paths through them stay the same."""
    props = {p.name: p for p in ts.specs}
    pr = Printer(ts.types())
    lines = []
    for n in names:
        p = props[n]
        if p.kind != "invariant":
            raise InternalError(f"only an invariant can be assumed, not {p.kind} {n}")
        lines.append(f"-- assumed: lemma {p.comment or n} (proved)\nINVAR {pr(p.expr, top=True)};")
    return "".join(f"\n{ln}\n" for ln in lines)
