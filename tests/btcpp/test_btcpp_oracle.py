"""Real BehaviorTree.CPP 4 (the `behaviortreepy` wheel) as the oracle of the
BT.CPP node kinds (issue 14).

Random trees of the kinds the wheel registers, whose leaves follow a per-tick
script, run on:

1. real BT.CPP: XML built per tree; every leaf a Python StatefulActionNode
   returning its script's status (so BT.CPP halts it like any action); every
   node wrapped in a Python pass-through decorator ("Probe") that records
   the status the node returned; one `tick_exactly_once()` per tick
   (Tree::tickOnce would re-tick at once after a wake-up signal: one tick of
   the model is one root tick);
2. the interpreter (interp/), on the same tree as a model whose leaves read
   the tick counter `t`;
3. NuSMV, through the IR lowering, many trees batched into one model (as in
   test_pytrees_oracle.py): every node's statuses in every tick must be
   BT.CPP's.

Nav2's RecoveryNode is not in the wheel (and the wheel registers no Python
control nodes): `NavRecovery` is a line-by-line port of
nav2_behavior_tree/plugins/control/recovery_node.cpp whose two children are
real BT.CPP trees of their own (the node's main and recovery subtrees, each
ticked with `execute_tick()` and halted with `halt_node()`, as
ControlNode::haltChild does), placed in the tree as a Python decorator over
AlwaysSuccess, so its parent ticks and halts it like any node. A halt by
the parent is seen at the node's next tick (its status is IDLE although the
port left it RUNNING) and done then: the subtrees are ticked through the
port only, so nothing observes the delay.

A node may be ticked more than once in one BT.CPP tick (Repeat/Retry over a
child that completes after running; RecoveryNode's loop, main up to N+1
times): per tick and node the probe records the list of statuses in order;
the interpreter must give the same list (its runs), NuSMV the same set (a
status atom holds iff some run returned it). Every tree is compared over
all its ticks.

The probes are BT.CPP decorators, so a probed node's status is reset to IDLE
right after it completes (DecoratorNode::executeTick). For a leaf that is
the point: a .bt leaf computes its status at every tick, while a
StatefulActionNode that completed and was not reset by its parent (e.g.
WhileDoElse's condition, PipelineSequence's earlier children) returns its
old status without running user code (action_node.cpp). For other nodes it
only matters for `isStatusActive(status())` reads (Sequence's and
Fallback's skipped-children count), which parents reset anyway.

"""
from __future__ import annotations

import random

import pytest
from randmodels import (OracleCase, _OracleGen, binop, conjunction, lit, oracle_leaf, oracle_model,
                        status_atom)

from btm_verify.dsl import model as m
from btm_verify.engines import Property
from btm_verify.interp import Interpreter
from btm_verify.ir.lower import lower
from btm_verify.smv.emit import render

import behaviortreepy as bt  # noqa: E402  real BT.CPP 4, a declared test dependency: missing = a failure, not a skip

N_TREES = 300
TICKS = 10
S, F, R, K = "success", "failure", "running", "skipped"
FROM_BT = {bt.NodeStatus.SUCCESS: S, bt.NodeStatus.FAILURE: F, bt.NodeStatus.RUNNING: R,
           bt.NodeStatus.SKIPPED: K}
TO_BT = {v: k for k, v in FROM_BT.items()}

# kind -> weight; all registered by BT.CPP's factory but Nav2's RecoveryNode (the port, NavRecovery)
KINDS = {
    "Sequence": 4, "SequenceWithMemory": 3, "ReactiveSequence": 3, "Fallback": 4, "ReactiveFallback": 3,
    "Parallel": 3, "ParallelAll": 2, "IfThenElse": 2, "WhileDoElse": 2, "Switch2": 2,
    "Inverter": 1, "ForceSuccess": 1, "ForceFailure": 1, "KeepRunningUntilFailure": 1,
    "Repeat": 2, "RetryUntilSuccessful": 2, "RunOnce": 2, "Timeout": 1, "RecoveryNode": 2,
}
CONTROL_CHILDREN = {"IfThenElse": (2, 3), "WhileDoElse": (2, 3), "Switch2": (3, 3), "RecoveryNode": (2, 2)}


class Gen(_OracleGen):
    """Random BT.CPP trees: BtNode kinds over scripted action leaves."""

    def node(self, depth):
        r = self.r
        if depth >= 4 or self.n >= self.max_nodes or (depth > 0 and r.random() < 0.3):
            return self.leaf()
        kind = r.choices(list(KINDS), list(KINDS.values()))[0]
        nid = self.new_id(kind.lower())
        if kind in ("Inverter", "ForceSuccess", "ForceFailure", "KeepRunningUntilFailure", "Repeat",
                    "RetryUntilSuccessful", "RunOnce", "Timeout"):
            kids = (self.node(depth + 1),)
        else:
            lo, hi = CONTROL_CHILDREN.get(kind, (1, 3))
            kids = tuple(self.node(depth + 1) for _ in range(r.randint(lo, hi)))
            if kind in ("IfThenElse", "WhileDoElse"):  # a skipped condition makes BT.CPP throw
                kids = (self.leaf(),) + kids[1:]
        return m.BtNode(nid, nid, kind, kids, self.ports(kind, len(kids)), self._var(kind))

    def leaf(self):
        nid = self.new_id("a")
        script = self.script(self.r.choice([(S, F), (S, F, R), (S, R), (F, R)]))
        self.scripts[nid] = script
        return oracle_leaf(nid, script, self.ticks)

    def _var(self, kind):
        return self.tvar if kind == "Switch2" else None

    def ports(self, kind, k):
        r = self.r
        if kind == "Parallel":
            return (("success_count", r.choice([-1, 1, k] + ([2] if k >= 2 else []))),
                    ("failure_count", r.choice([1, -1, k])))
        if kind == "ParallelAll":
            return (("max_failures", r.randint(1, k)),)
        if kind == "Repeat":
            return (("num_cycles", r.choice([1, 2, 3, -1])),)
        if kind == "RetryUntilSuccessful":
            return (("num_attempts", r.choice([1, 2, 3, -1])),)
        if kind == "RunOnce":
            return (("then_skip", r.random() < 0.6),)
        if kind == "Switch2":
            a, b = r.sample(range(self.ticks), 2)
            return (("case_1", a), ("case_2", b))
        if kind == "RecoveryNode":
            return (("number_of_retries", r.choice([1, 2, 3])),)
        return ()


def make_case(seed: int) -> OracleCase:
    g = Gen(random.Random(f"btcpp/{seed}/rn"), TICKS, f"b{seed}_", {}, 16)
    root = g.node(0)
    return OracleCase(seed, TICKS, oracle_model(root, TICKS, f"btcpp{seed}"), g.scripts)


# --------------------------------------------------------------------------- real BT.CPP

def to_xml(n: m.Node, subtrees: dict) -> str:
    """n as BT.CPP XML; a RecoveryNode's children go to `subtrees` (tree ID -> XML)."""
    if isinstance(n, m.Action):  # the probe also resets a completed leaf (see the docstring)
        return f'<Probe name="{n.id}"><L_{n.id} name="{n.id}"/></Probe>'
    if n.bt == "RecoveryNode":
        for i, c in enumerate(n.children):
            subtrees[f"{n.id}_{i}"] = to_xml(c, subtrees)
        return f'<Probe name="{n.id}"><NavRecovery_{n.id} name="{n.id}"><AlwaysSuccess/></NavRecovery_{n.id}></Probe>'
    ports = "".join(f' {k}="{_xml_value(v)}"' for k, v in n.ports)
    if n.bt == "Switch2":
        ports += ' variable="{t}"'
    if n.bt == "Timeout":
        ports += ' msec="100000000"'  # never fires within the test: the choice `fired` is false
    kids = "".join(to_xml(c, subtrees) for c in n.children)
    return f'<Probe name="{n.id}"><{n.bt} name="{n.id}"{ports}>{kids}</{n.bt}></Probe>'


def _xml_value(v):
    return str(v).lower() if isinstance(v, bool) else str(v)


class NavRecovery:
    """Nav2's RecoveryNode (recovery_node.cpp, tick() and halt()) over two real
    BT.CPP subtrees (their root nodes; halt_node() = ControlNode::haltChild)."""

    def __init__(self, retries: int):
        self.number_of_retries, self.children = retries, []
        self.current_child_idx, self.retry_count, self.running = 0, 0, False

    def halt_child(self, i):
        self.children[i].halt_node()

    def halt(self):  # RecoveryNode::halt: ControlNode::halt (resetChildren), then the members
        for i in range(len(self.children)):
            self.halt_child(i)
        self.retry_count, self.current_child_idx = 0, 0

    def callback(self, _child_status, node):
        if self.running and node.status() != bt.NodeStatus.RUNNING:
            self.halt()  # the parent halted this node after its last tick
        status = self.tick()
        self.running = status == bt.NodeStatus.RUNNING
        return status

    def tick(self):
        NS = bt.NodeStatus
        while self.current_child_idx < 2 and self.retry_count <= self.number_of_retries:
            child_status = self.children[self.current_child_idx].execute_tick()
            if self.current_child_idx == 0:
                if child_status == NS.SKIPPED:
                    self.halt()
                    return NS.SKIPPED
                if child_status == NS.SUCCESS:
                    self.halt_child(1)
                    self.halt()
                    return NS.SUCCESS
                if child_status == NS.RUNNING:
                    return NS.RUNNING
                if self.retry_count < self.number_of_retries:  # FAILURE
                    self.halt_child(0)
                    self.current_child_idx += 1
                else:
                    self.halt()
                    return NS.FAILURE
            else:
                if child_status == NS.SKIPPED:
                    self.current_child_idx = 0
                    self.halt_child(1)
                    return NS.FAILURE
                if child_status == NS.RUNNING:
                    return child_status
                if child_status == NS.SUCCESS:
                    self.halt_child(1)
                    self.retry_count += 1
                    self.current_child_idx = 0
                else:
                    self.halt()
                    return NS.FAILURE
        self.halt()
        return NS.FAILURE


class Run:
    """One BT.CPP run: per tick, node id -> the statuses it returned, in order
    ([]: not ticked)."""

    def __init__(self, case: OracleCase):
        self.case, self.k, self.ticks = case, 0, []
        f = bt.BehaviorTreeFactory()
        f.register_simple_decorator("Probe", self._probe)
        for leaf in case.scripts:
            step = self._leaf(leaf)
            f.register_simple_stateful_action(f"L_{leaf}", step, step)
        recs = {n.id: NavRecovery(n.port("number_of_retries")) for n in case.model.nodes()
                if isinstance(n, m.BtNode) and n.bt == "RecoveryNode"}
        for nid, rec in recs.items():
            f.register_simple_decorator(f"NavRecovery_{nid}", rec.callback)
        subtrees: dict = {}
        main = to_xml(case.model.root, subtrees)
        xml = "".join(f'<BehaviorTree ID="T{case.seed}_{k}">{v}</BehaviorTree>' for k, v in subtrees.items())
        f.register_behavior_tree_from_text(f'<root BTCPP_format="4"><BehaviorTree ID="T{case.seed}">{main}'
                                           f'</BehaviorTree>{xml}</root>')
        self.tree = f.create_tree(f"T{case.seed}")
        self.trees = [self.tree]
        for nid, rec in recs.items():
            for i in (0, 1):
                sub = f.create_tree(f"T{case.seed}_{nid}_{i}")
                self.trees.append(sub)
                rec.children.append(sub.root_node())
        self.ids = [n.id for n in case.model.nodes()]

    def _record(self, nid, status):
        self.ticks[-1][nid].append(status)

    def _probe(self, status, node):
        self._record(node.name(), FROM_BT[status])
        return status

    def _leaf(self, nid):
        script = self.case.scripts[nid]

        def step(node):
            return TO_BT[script[min(self.k, len(script) - 1)]]
        return step

    def run(self) -> list[dict]:
        for k in range(self.case.ticks):
            self.k = k
            for tree in self.trees:
                tree.root_blackboard().set_string("t", str(k))
            self.ticks.append({i: [] for i in self.ids})
            self.tree.tick_exactly_once()
        return self.ticks


def run_btcpp(case) -> list[dict]:
    return Run(case).run()


def run_interpreter(case) -> list[dict]:
    """Per tick: node id -> its statuses in the order of its runs."""
    it = Interpreter(case.model, {})
    state = next(iter(it.initial_states()))
    out = []
    for _ in range(case.ticks):
        r = it.tick(state, {c: False for c in it.choice_domains()})
        tick = {n.id: [] for n in case.model.nodes()}
        for (nid, _run), s in r.runs.items():
            tick[nid].append(s)
        out.append(tick)
        state = r.next_state
    return out


def _diff(case, got, want):
    for k in range(case.ticks):
        bad = {i: (got[k][i], want[k][i]) for i in want[k] if got[k][i] != want[k][i]}
        if bad:
            return f"seed {case.seed} tick {k}: (ours, BT.CPP) {bad}\nscripts {case.scripts}"
    return None


CASES = [make_case(s) for s in range(N_TREES)]
EXPECTED = [(case, run_btcpp(case)) for case in CASES]


def test_interpreter_equals_btcpp_on_random_trees():
    node_ticks, kinds, twice = 0, set(), 0
    for case, want in EXPECTED:
        got = run_interpreter(case)
        assert _diff(case, got, want) is None, _diff(case, got, want)
        node_ticks += sum(len(s) for tick in want for s in tick.values())
        kinds |= {n.bt for n in case.model.nodes() if isinstance(n, m.BtNode)}
        twice += any(len(s) > 1 for tick in want for s in tick.values())
    assert kinds == set(KINDS), set(KINDS) - kinds
    assert node_ticks > 8_000, node_ticks
    assert twice >= 5, f"only {twice} trees tick a node twice in one tick"
    loops = sum(len(tick[n.children[0].id]) > 2 for case, want in EXPECTED for tick in want
                for n in case.model.nodes() if isinstance(n, m.BtNode) and n.bt == "RecoveryNode")
    assert loops >= 10, f"only {loops} ticks run a RecoveryNode's main more than twice"


def test_statuses_of_every_kind_are_seen():
    """The trees exercise the kinds: each BT.CPP kind returns each status it can."""
    seen = set()
    for case, want in EXPECTED:
        nodes = {n.id: n for n in case.model.nodes()}
        for tick in want:
            for i, ss in tick.items():
                for s in ss:
                    if isinstance(nodes[i], m.BtNode):
                        seen.add((nodes[i].bt, s))
    for kind in ("Sequence", "Fallback", "ReactiveSequence", "Parallel", "SequenceWithMemory"):
        assert {(kind, S), (kind, F), (kind, R)} <= seen, kind
    assert ("RunOnce", K) in seen and ("Fallback", K) in seen


# --------------------------------------------------------------------------- NuSMV

BATCH = 5  # NuSMV time grows faster than the batch (BDDs): 5 trees a run keeps each run about a second


def observation_spec(name, case, expected) -> m.Spec:
    """Invariant: in the state with t == k, every node returned exactly BT.CPP's statuses of tick k
    (each of them, and no other; none: not active)."""
    t = m.Var("t", m.IntType(0, case.ticks))

    def exactly(i, ss):
        if not ss:
            return status_atom(i, None)
        return conjunction([status_atom(i, s) if s in ss else m.Unary("not", status_atom(i, s), m.BOOL)
                            for s in (S, F, R, K)])
    parts = [binop("implies", binop("==", t, lit(k)), conjunction([exactly(i, ss) for i, ss in expected[k].items()]))
             for k in range(case.ticks)]
    return m.Spec(name, "invariant", conjunction(parts))


def batch_model(batch) -> m.Model:
    """The trees of `batch` under one parallel, each wrapped so that it never stops
    (the wrappers pass skipped on; the parallel then returns running)."""
    kids, specs = [], []
    for case, want in batch:
        inner = m.Force(f"w{case.seed}s", f"w{case.seed}s", case.model.root, "success", "running")
        kids.append(m.Force(f"w{case.seed}f", f"w{case.seed}f", inner, "failure", "running"))
        specs.append(observation_spec(f"tree{case.seed}", case, want))
    case0, want0 = batch[0]
    flipped = [dict(x) for x in want0]
    rid = case0.model.root.id
    flipped[0][rid] = [next(s for s in (S, F, R, K) if s not in flipped[0][rid])]
    specs.append(observation_spec("control", case0, flipped))  # NuSMV must find this one false
    root = m.Parallel("oracle_root", "oracle_root", tuple(kids), "success_on_all", False)
    return oracle_model(root, TICKS, "btcpp_batch", specs)


def _deterministic(case):
    """Trees without a per-tick choice (Timeout's `fired`): NuSMV explores every choice."""
    return not any(isinstance(n, m.BtNode) and n.bt == "Timeout" for n in case.model.nodes())


NUSMV_CASES = [x for x in EXPECTED if _deterministic(x[0])]


@pytest.mark.engine
@pytest.mark.parametrize("batch_no", range((len(NUSMV_CASES) + BATCH - 1) // BATCH))
def test_nusmv_equals_btcpp_on_random_trees(batch_no, nusmv, tmp_path):
    batch = NUSMV_CASES[batch_no * BATCH:(batch_no + 1) * BATCH]
    ts = lower(batch_model(batch), {})
    smv = tmp_path / "btcpp.smv"
    smv.write_text(render(ts))
    by_name = {r.name: r for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
    verdicts = {p.spec: by_name[p.name].verdict for p in ts.specs}
    assert verdicts.pop("control") == "violated"
    bad = sorted(k for k, v in verdicts.items() if v != "holds")
    assert not bad, f"NuSMV disagrees with BT.CPP on {bad}"
    assert len(verdicts) == len(batch)


def test_most_trees_go_to_nusmv():
    assert len(NUSMV_CASES) >= 250, len(NUSMV_CASES)
