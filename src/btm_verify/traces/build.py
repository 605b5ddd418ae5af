"""Engine trace → BT tick trace, through the IR's provenance map.

Every symbol in an engine trace state is looked up in `ts.provenance` (see
ir/provenance.py); the tree structure comes from the checked Model. State i of
the engine trace holds the values before tick i, the choices of tick i and
tick i's definitions (statuses, stages, monitor steps). So:

* a lasso of n states (the last equal to the loop-start state) is n-1 ticks;
* a finite path of n states is n-1 ticks and the final (violating) state, or
  n ticks when the spec reads node statuses (it is violated *during* the
  last tick; `final_state` is then empty).
"""
from __future__ import annotations

from ..dsl.model import MonitorStmt, NodeStatus, Spec, Stage, children, subexpressions
from ..interp.btcpp_runs import run_name, tick_runs
from ..errors import EngineError
from ..ltl.formula import atoms
from ..ir.ts import domain
from ..smv.fold import Folded, fold_choices
from .ticktrace import MonitorUse, NodeRun, Tick, TickTrace, Write


def _reads_statuses(spec: Spec) -> bool:
    exprs = [spec.expr] if spec.expr is not None else [a.payload for a in atoms(spec.formula)]
    return any(isinstance(x, (NodeStatus, Stage)) for e in exprs for x in subexpressions(e))  # Stage: after(x)


class _State:
    """One engine trace state, split by provenance kind."""

    def __init__(self, raw: dict, prov: dict):
        self.values, self.active, self.status, self.ran = {}, {}, {}, {}
        choices = {}  # choice name -> (statement, value)
        self.stages: dict[str, list] = {}  # var -> [(stage, stmt, node, value)]
        self.steps: dict[str, dict] = {}  # stmt -> {'verdict', 'succ', 'after', 'ran', ...}
        self.monitor_pre: dict[str, object] = {}
        for sym, raw_value in raw.items():
            p = prov.get(sym)
            if p is None:
                continue
            v = p.decode(raw_value)
            if p.kind == "var":
                self.values[p.var] = v
            elif p.kind == "choice":
                choices[p.detail] = ((p.stmt, p.run), v)
            elif p.kind == "active":
                self.active[(p.node, p.run)] = bool(v)
            elif p.kind == "status":
                self.status[(p.node, p.run)] = v
            elif p.kind == "stage" and p.stage is not None:
                self.stages.setdefault(p.var, []).append((p.stage, p.stmt, (p.node, p.run), v))
            elif p.kind == "verdict" and p.stmt is not None:
                self.steps.setdefault(p.stmt, {"monitor": p.monitor, "node": p.node})["verdict"] = v
            elif p.kind == "monitor_state":
                key = (p.detail or "").split(" ", 1)
                if p.stmt is None:
                    self._put(self.monitor_pre, p.monitor, key, v)
                else:
                    step = self.steps.setdefault(p.stmt, {"monitor": p.monitor, "node": p.node})
                    self._put(step, key[0], key, v)
            elif p.kind == "aux" and p.detail == "ran" and p.stmt is not None:
                self.ran[(p.stmt, p.run)] = bool(v)
        # a choice whose statement did not run is pinned to some value: not part of the tick
        self.choices = {c: v for c, (stmt, v) in choices.items() if self.ran.get(stmt, True)}

    @staticmethod
    def _put(target: dict, slot: str, key: list, v):
        """dfa monitors have one int state ('q'); subset monitors one bool per Büchi state."""
        if len(key) == 1 and key[0] in ("q", "succ", "after"):
            target[slot] = v
        else:
            target.setdefault(slot, set())
            if v:
                target[slot].add(key[-1])


def _nodes(model, st: _State) -> list[NodeRun]:
    """The runs of the nodes in tick order: pre-order, and the runs of a child
    that a BT.CPP loop ticks again in the tick after its first (RecoveryNode:
    main, recovery, main again, ...)."""
    out = []

    def visit(node, depth, run):
        if not st.active.get((node.id, run), False):
            return
        out.append(NodeRun(node.id, node.name, node.kind, depth, st.status.get((node.id, run)), run))
        kids = children(node)

        def ran(i, k):
            key = (kids[i].id, run + (run_name(node, k) if k > 1 else ""))
            return st.status.get(key) if st.active.get(key, False) else None
        for k, i in tick_runs(node, len(kids), ran):
            visit(kids[i], depth + 1, run + (run_name(node, k) if k > 1 else ""))

    visit(model.root, 0, "")
    return out


def statement_order(model) -> dict[str, int]:
    """Statement id -> position in the model (actions in tree order, then the environment)."""
    return {s.id: i for i, s in enumerate(model.statements())}


def _writes(st: _State, order: dict) -> list[Write]:
    out = []
    for var, stages in st.stages.items():
        prev = st.values.get(var)
        for _, stmt, (node, run), value in sorted(stages, key=lambda s: s[0]):
            if value != prev:
                out.append(Write(var, prev, value, node or "environment", stmt, order.get(stmt, 0), run or ""))
            prev = value
    return sorted(out, key=lambda w: (w.run.count("@"), w.order))


def _monitor_uses(model, st: _State, order: dict) -> list[MonitorUse]:
    """The monitor statements that ran in this tick, in statement order."""
    out, current = [], dict(st.monitor_pre)
    for s in model.statements():
        if not (isinstance(s, MonitorStmt) and s.id in st.steps and st.ran.get((s.id, ""))):
            continue
        step = st.steps[s.id]
        before = current.get(s.monitor)
        after = step.get("after", before) if s.mode == "commit" else before
        out.append(MonitorUse(s.monitor, s.mode, step["node"] or "environment", s.id,
                              _plain(before), _plain(after), step.get("verdict"), order.get(s.id, 0)))
        current[s.monitor] = after
    return out


def _plain(v):
    return sorted(v) if isinstance(v, (set, frozenset)) else v


def _fill_derived(model, ts, raw_states, states) -> list[str]:
    """Variables that are not state in the model checker (always written before
    read): their value before tick i is their final stage in tick i-1."""
    derived = [v for v, info in ts.variables.items() if info.kind == "derived"]
    for name in derived:
        info = ts.variables[name]
        value = info.initial if info.initial is not None else model.variables[name].type.values()[0]
        prov = ts.provenance.get(info.final)
        for raw, st in zip(raw_states, states):
            st.values[name] = value
            if info.final in raw:
                value = prov.decode(raw[info.final]) if prov else raw[info.final]
    order = list(model.variables)
    for st in states:
        st.values = {v: st.values[v] for v in order if v in st.values}
    return derived


def _fill_folded(ts, folded, raw_states, states) -> None:
    """A choice the .smv wrote as a set in next(v) (smv/fold.py): its value in tick i, and its
    stages', is v in state i+1 (when its statement ran); in a last tick without a next state,
    where nothing can read it, its first value."""
    ctypes = {c.name: c.type for c in ts.choices}
    for f in folded.folds:
        pv, pc = ts.provenance[f.var], ts.provenance[f.choice]
        for i, st in enumerate(states):
            nxt = raw_states[i + 1] if i + 1 < len(raw_states) else None
            if nxt is not None and f.var in nxt:
                value = pv.decode(nxt[f.var])
            else:
                value = pc.decode(domain(ctypes[f.choice])[0])
            if st.ran.get((pc.stmt, pc.run), True):
                st.choices[pc.detail] = value
            for d in f.defines:
                pd = ts.provenance.get(d)
                if pd is not None and pd.kind == "stage" and pd.stage is not None:
                    st.stages.setdefault(pd.var, []).append((pd.stage, pd.stmt, (pd.node, pd.run), value))


def _fill_stage_choices(ts, folded, raw_states, states) -> None:
    """A choice the .smv replaced by its stage VAR (smv/fold.py): its value is the stage's
    in the same state (when its statement ran)."""
    for s in folded.stages:
        ps, pc = ts.provenance[s.stage], ts.provenance[s.choice]
        for raw, st in zip(raw_states, states):
            if s.stage in raw and st.ran.get((pc.stmt, pc.run), True):
                st.choices[pc.detail] = pc.decode(raw[s.stage]) if ps is None else ps.decode(raw[s.stage])


def tick_trace(model, ts, result, without_monitors=()) -> TickTrace:
    """The tick trace of a counterexample (`result`: an engine PropertyResult).

    The engine prints every symbol of the model in a trace's first state; a trace
    whose first state lacks one was cut or garbled: :class:`EngineError`."""
    folded = fold_choices(ts)  # absent from a NuSMV trace; an AIGER (ABC) trace has them all
    if result.trace.states and any(f.choice in result.trace.states[0] for f in folded.folds + folded.stages):
        folded = Folded()
    stages = {s.stage for s in folded.stages}  # a VAR in the .smv: in the trace
    missing = [sym for sym in ts.provenance if sym not in result.trace.states[0]
               and (sym not in folded.removed or sym in stages)]
    if missing:
        raise EngineError(f"{result.engine}'s counterexample for {result.name} is incomplete: its "
                          f"first state lacks {len(missing)} of the model's {len(ts.provenance)} "
                          f"symbols (e.g. {missing[0]}); the engine's output was cut or garbled")
    checked_as = next((p.kind for p in ts.specs if p.spec == result.name), None)
    if (result.trace.loop_start is None and result.method.startswith("bdd")
            and model.specs[result.name].kind == "ltl" and checked_as != "invariant"):
        # BDD checks of an LTL spec (also G F p as AG AF p) always give a lasso; a safe
        # one checked as an invariant of its monitors (ir/lower/safety.py) gives a finite path
        raise EngineError(f"{result.engine}'s counterexample for {result.name} has lost its loop "
                          "(a BDD check of an LTL spec always gives a lasso): the engine's output "
                          "was cut or garbled")
    states = [_State(raw, ts.provenance) for raw in result.trace.states]
    _fill_folded(ts, folded, result.trace.states, states)
    _fill_stage_choices(ts, folded, result.trace.states, states)
    derived = _fill_derived(model, ts, result.trace.states, states)
    loop = result.trace.loop_start
    spec = model.specs[result.name]
    n = len(states)
    if loop is not None or not _reads_statuses(spec):
        n_ticks, final, final_choices = n - 1, states[-1].values, states[-1].choices
    else:
        n_ticks, final, final_choices = n, {}, {}
    ticks, order = [], statement_order(model)
    for i in range(n_ticks):
        st = states[i]
        nodes = _nodes(model, st)
        ticks.append(Tick(i, st.values, st.choices, ticked=st.active.get((model.root.id, ""), True),
                          nodes=nodes, writes=_writes(st, order),
                          monitors=_monitor_uses(model, st, order)))
    return TickTrace(model.name, model.file, spec.name, spec.kind, result.verdict, ticks, final,
                     final_choices=final_choices, loop_start=loop, without_monitors=list(without_monitors),
                     derived=derived)
