"""A BDD variable order for NuSMV/nuXmv (``-i FILE``), read off the transition system.

NuSMV names the bits of a variable with n values ``v.(k-1)`` … ``v.0``, k = ceil(log2 n)
(a boolean is its own bit; a variable of one value has none). The order:

1. *comparator groups*: state variables compared for equality with each other
   (``x = goal_x``) form one group whose bits are interleaved, most significant
   first, the classic order for a comparator; groups in declaration order;
2. the pinned shared sub-expressions (AuxVar: a VAR fixed by an INVAR);
3. the state of monitor module instances (``mon_loop.q``);
4. the choices (free in every state), last; but a choice that smv/fold.py turns
   into its stage VAR (``goal_x_s1``, the stage the choice writes into ``goal_x``)
   has each bit right after the same bit of that variable, inside its group.

Names the model does not declare (a folded choice) are ignored by NuSMV and
variables not listed are placed after the others, so the order never changes a
verdict, only BDD sizes. `variable_order` returns None when no two state
variables are compared for equality (NuSMV's own heuristic order stays), and for
models with an explicit declaration order (`ts.var_blocks`, BT.CPP trees).
Measured on the drone (docs/engines-abc.md, Liveness): dense AG AF liveness and
safety 2-3x cheaper in CPU than NuSMV's own order; choices placed right after
the group they feed were 2-3x slower on dense liveness, interleaved with it
slower still (sparse safety: 1.5x slower than NuSMV's own order). The stage VARs
interleaved with their variable: dense 15x15 liveness 35 -> 6 s CPU.
"""
from __future__ import annotations

from ..ir.ts import BoolT, EnumT, Expr, IntT, Op, Ref, TransitionSystem


def bits(name: str, typ) -> list[str]:
    """NuSMV's bits of a variable, most significant first."""
    if isinstance(typ, BoolT):
        return [name]
    n = typ.size() if isinstance(typ, (IntT, EnumT)) else 0
    k = (n - 1).bit_length() if n > 1 else 0
    return [f"{name}.{i}" for i in reversed(range(k))]


def _equalities(e: Expr, names: set, out: list) -> None:
    """(a, b) for every ``a = b`` / ``a != b`` between two of `names` inside `e`."""
    stack = [e]
    seen = set()
    while stack:
        x = stack.pop()
        if id(x) in seen:
            continue
        seen.add(id(x))
        if isinstance(x, Op) and x.op in ("eq", "ne") and len(x.args) == 2:
            a, b = x.args
            if isinstance(a, Ref) and isinstance(b, Ref) and a.name in names and b.name in names \
                    and a.name != b.name:
                out.append((a.name, b.name))
        for v in vars(x).values() if hasattr(x, "__dict__") else ():
            if isinstance(v, Expr):
                stack.append(v)
            elif isinstance(v, tuple):
                for w in v:
                    if isinstance(w, Expr):
                        stack.append(w)
                    elif isinstance(w, tuple):
                        stack.extend(u for u in w if isinstance(u, Expr))


def _interleave(lists: list[list[str]]) -> list[str]:
    out = []
    for i in range(max((len(x) for x in lists), default=0)):
        for x in lists:
            j = i - (max(len(y) for y in lists) - len(x))  # align the least significant bits
            if 0 <= j < len(x):
                out.append(x[j])
    return out


def variable_order(ts: TransitionSystem) -> list[str] | None:
    """The bit order (see the module docstring), or None to keep NuSMV's own."""
    if ts.var_blocks:
        return None
    state = {v.name: v for v in ts.state_vars}
    pairs: list = []
    for group in (ts.defines, ts.aux_vars, ts.specs, ts.invars):
        for d in group:
            _equalities(d if isinstance(d, Expr) else d.expr, set(state), pairs)
    if not pairs:
        return None
    parent = {n: n for n in state}

    def root(n):
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    for a, b in pairs:
        parent[root(a)] = root(b)
    from .fold import stage_folds

    after: dict = {}  # state variable -> the stage VARs (smv/fold.py) whose bits follow each of its bits
    ctypes = {c.name: c.type for c in ts.choices}
    folded = set()
    for s in stage_folds(ts):
        if isinstance(s.prev, Ref) and s.prev.name in state:
            after.setdefault(s.prev.name, []).append(bits(s.stage, ctypes[s.choice]))
            folded.add(s.choice)
    order, done = [], set()
    for v in ts.state_vars:  # declaration order; a group where its first member is declared
        r = root(v.name)
        if r in done:
            continue
        done.add(r)
        members = [w for w in ts.state_vars if root(w.name) == r]
        order += _with_stages(_interleave([bits(w.name, w.type) for w in members]),
                              {w.name: after.pop(w.name) for w in members if w.name in after})
    for a in ts.aux_vars:
        order += bits(a.name, a.type)
    mods = {m.name: m for m in ts.modules}
    for inst in ts.instances:
        for mv in mods[inst.module].vars if inst.module in mods else ():
            order += bits(f"{inst.name}.{mv.name}", mv.type)
    for c in ts.choices:
        if c.name not in folded:
            order += bits(c.name, c.type)
    return order


def _with_stages(order: list, stages: dict) -> list:
    """`order` with, after each bit k of a variable, bit k of each of its stage VARs (least
    significant bits aligned; a stage's extra high bits go before the variable's first bit)."""
    if not stages:
        return order
    out = []
    width = {v: sum(1 for b in order if b.rsplit(".", 1)[0] == v or b == v) for v in stages}
    pending = {v: [list(sb) for sb in sbs] for v, sbs in stages.items()}
    for b in order:
        v = b.rsplit(".", 1)[0] if b not in stages else b
        if v in pending:
            for sb in pending[v]:
                while len(sb) > width[v]:  # extra high bits
                    out.append(sb.pop(0))
        out.append(b)
        if v in pending:
            width[v] -= 1
            for sb in pending[v]:
                if len(sb) > width[v]:
                    out.append(sb.pop(0))
    return out


def order_text(ts: TransitionSystem) -> str | None:
    """The order as the text of a NuSMV order file (one bit per line), or None."""
    order = variable_order(ts)
    return None if order is None else "\n".join(order) + "\n"
