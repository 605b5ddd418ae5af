"""The checker's part for BehaviorTree.CPP/Nav2 nodes: `KIND(ports) NAME { … }`
→ `model.BtNode` (child counts, ports and their values; dsl/btcpp_kinds.py)."""
from __future__ import annotations

from .. import ast_nodes as P
from .. import model as m
from ..btcpp_kinds import BOOL, IGNORED, INT, KINDS, VAR, switch_cases, threshold
from .common import Ctx, _err


class BtNodes:
    """Part of `Checker` (used by `Tree._expand`)."""

    def _expand_bt(self, t: P.TBt, nid: str) -> m.Node:
        kind = KINDS[t.kind]
        kids = tuple(self._expand(c) for c in t.children)
        lo, hi = kind.children
        if len(kids) < lo or (hi is not None and len(kids) > hi):
            want = f"exactly {lo}" if lo == hi else f"{lo} to {hi}" if hi else f"at least {lo}"
            raise _err(f"{t.kind} '{t.name}' has {len(kids)} children, needs {want}", t.loc,
                       "a decorator takes one child: `KIND { child }`" if hi == 1 else
                       "BT.CPP throws on a wrong child count when the tree is ticked")
        given = {}
        for key, val, loc in t.ports:
            if key in given:
                raise _err(f"port '{key}' is given twice", loc, "give each port once")
            if key not in kind.ports and not kind.gate:
                known = ", ".join(kind.ports) or "none"
                raise _err(f"{t.kind} has no port '{key}'", loc, f"its ports: {known}")
            if isinstance(val, str) and kind.ports.get(key, ("ignored",))[0] != IGNORED:
                raise _err(f"port '{key}' of {t.kind} takes an integer, true/false or a name, not {val}", loc)
            given[key] = (val, loc)
        var = self._bt_switch_var(t, given) if switch_cases(t.kind) else None
        ports = []
        for key, (typ, default) in kind.ports.items():
            if typ in (IGNORED, VAR):
                continue
            if key not in given:
                if default is None:
                    raise _err(f"{t.kind} '{t.name}' needs the port '{key}'", t.loc,
                               f"write {t.kind}({key}: …)")
                ports.append((key, default))
                continue
            val, loc = given[key]
            ports.append((key, self._bt_port_value(t, key, typ, val, loc, var)))
        node = m.BtNode(nid, t.name, t.kind, kids, tuple(ports), var, t.loc)
        self._bt_limits(node, t)
        return node

    def _bt_switch_var(self, t: P.TBt, given: dict) -> m.Expr:
        if "variable" not in given:
            raise _err(f"{t.kind} '{t.name}' needs the port 'variable'", t.loc,
                       f"write {t.kind}(variable: VAR, case_1: …)")
        val, loc = given["variable"]
        if not isinstance(val, P.Name) or val.name not in self.variables:
            raise _err(f"{t.kind}: 'variable' must name a blackboard or environment variable", loc,
                       "e.g. Switch2(variable: mode, case_1: idle, case_2: busy)")
        e = self._expr(val, Ctx(f"the variable of {t.kind} '{t.name}'"))
        if not isinstance(e.type, (m.EnumType, m.IntType)):
            raise _err(f"{t.kind}: variable '{val.name}' must be an enum or an integer", loc)
        return e

    def _bt_port_value(self, t, key, typ, val, loc, var):
        if typ == INT:
            if not isinstance(val, (P.Num, P.Name)):
                raise _err(f"port '{key}' of {t.kind} must be an integer", loc)
            return self._const_int(val, f"port '{key}'")
        if typ == BOOL:
            if not isinstance(val, P.BoolLit):
                raise _err(f"port '{key}' of {t.kind} must be true or false", loc)
            return val.value
        # CASE: a value of the Switch variable's type
        if isinstance(var.type, m.IntType):
            if not isinstance(val, (P.Num, P.Name)):
                raise _err(f"{key} must be an integer (the variable is one)", loc)
            return self._const_int(val, key)
        if not isinstance(val, P.Name) or val.name not in var.type.members:
            raise _err(f"{key} must be a member of {var.type.name}", loc,
                       "members: " + ", ".join(var.type.members))
        return val.name

    def _bt_limits(self, n: m.BtNode, t: P.TBt) -> None:
        """The counts BT.CPP rejects or that need a bounded counter."""
        k = len(n.children)
        if n.bt == "Parallel":
            s, f = threshold(n.port("success_count"), k), threshold(n.port("failure_count"), k)
            if k < s or k < f:
                raise _err(f"Parallel '{n.name}': {k} children but success_count {s} / failure_count {f}",
                           t.loc, "BT.CPP: 'Number of children is less than threshold'")
        if n.bt == "ParallelAll" and k < threshold(n.port("max_failures"), k):
            raise _err(f"ParallelAll '{n.name}': {k} children but max_failures "
                       f"{threshold(n.port('max_failures'), k)}", t.loc, "BT.CPP: 'Can never fail'")
        for key in ("num_cycles", "num_attempts", "number_of_retries"):
            if key in dict(n.ports):
                v = n.port(key)
                lo = 0 if key == "number_of_retries" else -1
                if v < lo or v > 1000:
                    raise _err(f"{n.bt} '{n.name}': {key} {v} is out of {lo}..1000", t.loc,
                               "-1 means forever (Repeat, RetryUntilSuccessful)" if lo < 0 else None)
