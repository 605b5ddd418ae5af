"""py_trees itself as the oracle of the node semantics (issue 10).

Random trees of every node kind (tests/randmodels.py `oracle_case`: memory
composites, decorators and parallels mixed) whose leaves follow a per-tick
script are run four ways, and every node's status in every tick must agree:

1. on real py_trees 2.x, each node kind built from py_trees' own class
   (`to_pytrees` below; leaves are Behaviours returning their script's status);
2. in the interpreter (interp/), on the same tree as a model whose leaves
   read the tick counter `t`;
3. (60 of them) through the generated py_trees package (`build --target
   python`), which must tick like the trees built from py_trees' classes;
4. on NuSMV, through the IR lowering: many trees are checked in one model
   (each under `failure_is_running success_is_running`, which always returns
   running and so never stops it, all under one parallel), with one
   invariant per tree: in the state where `t == k`, every node has the
   status py_trees gave it in tick k (or is not ticked). The model is
   deterministic, so "holds" means the lowering's run is py_trees' run.
   A deliberately wrong expectation in every batch must be violated, so the
   NuSMV check can fail.

Issue 10's four examples are named tests here too, on py_trees, the
interpreter, the generated py_trees package and NuSMV.
"""
from __future__ import annotations

import importlib
import sys

import py_trees
import pytest
from py_trees.common import Status
from randmodels import (ORACLE_KINDS, ORACLE_PYTREES_KINDS, STATUSES, OracleCase, binop, conjunction,
                        lit, status_atom, oracle_case,
                        oracle_leaf, oracle_model)

from btm_verify.dsl import model as m
from btm_verify.engines import Property
from btm_verify.interp import Interpreter
from btm_verify.ir.lower import lower
from btm_verify.runtime.pytrees_build import build_package
from btm_verify.smv.emit import render

TO_PY = {"success": Status.SUCCESS, "failure": Status.FAILURE, "running": Status.RUNNING}
FROM_PY = {v: k for k, v in TO_PY.items()}

N_TREES = 320
BATCH = 40
TICKS = 8
PY_KINDS = {k: w for k, w in ORACLE_KINDS.items() if k in ORACLE_PYTREES_KINDS}


class Clock:
    """The tick number the scripted leaves read, and a monotonic time for
    py_trees' Timeout: the tick number plus a tiny step per reading (so a
    tick's update() is later than its initialise())."""

    tick = 0
    _reads = 0

    def monotonic(self):
        self._reads += 1
        return self.tick + self._reads * 1e-9


class FailureOnly:
    """A OneShot policy py_trees does not name (BehaVerify's failure_only):
    py_trees' OneShot only reads `policy.value`, the statuses that latch."""

    value = [Status.FAILURE]


ONE_SHOT = {"on_completion": py_trees.common.OneShotPolicy.ON_COMPLETION,
            "on_successful_completion": py_trees.common.OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
            "failure_only": FailureOnly}


class Scripted(py_trees.behaviour.Behaviour):
    """A py_trees leaf returning ``script[clock.tick]``."""

    def __init__(self, name, script, clock):
        super().__init__(name)
        self.script, self.clock = script, clock

    def update(self):
        return TO_PY[self.script[self.clock.tick]]


FORCE = {
    ("failure", "success"): py_trees.decorators.FailureIsSuccess,
    ("failure", "running"): py_trees.decorators.FailureIsRunning,
    ("running", "failure"): py_trees.decorators.RunningIsFailure,
    ("running", "success"): py_trees.decorators.RunningIsSuccess,
    ("success", "failure"): py_trees.decorators.SuccessIsFailure,
    ("success", "running"): py_trees.decorators.SuccessIsRunning,
}


def _parallel_policy(n: m.Parallel, kids):
    pol = py_trees.common.ParallelPolicy
    if n.policy == "success_on_all":
        return pol.SuccessOnAll(synchronise=n.memory)
    if n.policy == "success_on_one":
        return pol.SuccessOnOne()
    if n.policy == "success_on_selected":
        return pol.SuccessOnSelected([kids[i] for i in n.selected], synchronise=n.memory)
    raise AssertionError(f"no py_trees policy for {n.policy}")


def to_pytrees(n: m.Node, case: OracleCase, clock: Clock):
    """The py_trees tree of `n`: py_trees' own class for every node kind."""
    if isinstance(n, (m.Action, m.Check)):
        b = Scripted(n.name, case.scripts[n.id], clock)
    elif isinstance(n, m.COMPOSITES):
        kids = [to_pytrees(c, case, clock) for c in n.children]
        if isinstance(n, m.Sequence):
            b = py_trees.composites.Sequence(n.name, memory=n.memory, children=kids)
        elif isinstance(n, m.Selector):
            b = py_trees.composites.Selector(n.name, memory=n.memory, children=kids)
        else:
            b = py_trees.composites.Parallel(n.name, policy=_parallel_policy(n, kids), children=kids)
    else:
        child = to_pytrees(n.child, case, clock)
        if isinstance(n, m.Inverter):
            b = py_trees.decorators.Inverter(n.name, child)
        elif isinstance(n, m.Force):
            b = FORCE[(n.source, n.target)](n.name, child)
        elif isinstance(n, m.Repeat):
            b = py_trees.decorators.Repeat(n.name, child, num_success=n.n)
        elif isinstance(n, m.Retry):
            b = py_trees.decorators.Retry(n.name, child, num_failures=n.n)
        elif isinstance(n, m.Timeout):
            b = py_trees.decorators.Timeout(n.name, child, duration=n.n)  # time: Clock (ticks)
        elif isinstance(n, m.OneShot):
            b = py_trees.decorators.OneShot(n.name, child, policy=ONE_SHOT[n.policy])
        elif isinstance(n, m.EternalGuard):
            script = case.scripts[n.id]
            b = py_trees.decorators.EternalGuard(n.name, child,
                                                 condition=lambda: script[clock.tick] == "success")
        else:
            raise AssertionError(f"no py_trees class for {type(n).__name__}")
    b.node_id = n.id
    return b


@pytest.fixture(autouse=True)
def _tick_clock(monkeypatch):
    """py_trees' Timeout reads time.monotonic(): make it read the tick clock."""
    monkeypatch.setattr(py_trees.decorators, "time", _CLOCK)


_CLOCK = Clock()


def run_pytrees(case: OracleCase) -> list[dict]:
    """Per tick: node id -> the status it returned (None: not ticked)."""
    clock = _CLOCK
    clock.tick = 0
    root = to_pytrees(case.model.root, case, clock)
    ids = [n.id for n in case.model.nodes()]
    out = []
    for k in range(case.ticks):
        clock.tick = k
        sts = dict.fromkeys(ids)
        for node in root.tick():  # each node is yielded right after its own tick
            assert sts[node.node_id] is None, f"{node.node_id} ticked twice"
            sts[node.node_id] = FROM_PY[node.status]
        out.append(sts)
    return out


def run_interpreter(case: OracleCase) -> list[dict]:
    it = Interpreter(case.model, {})
    state = next(iter(it.initial_states()))
    out = []
    for _ in range(case.ticks):
        r = it.tick(state, {})
        out.append(dict(r.statuses))
        state = r.next_state
    return out


def cases(n=N_TREES, kinds=None):
    return [oracle_case(seed, TICKS, prefix=f"t{seed}_", kinds=kinds or PY_KINDS) for seed in range(n)]


def _diff(case, got, want):
    for k, (g, w) in enumerate(zip(got, want)):
        bad = {i: (g[i], w[i]) for i in w if g[i] != w[i]}
        if bad:
            return f"seed {case.seed} tick {k}: (ours, py_trees) {bad}\nscripts {case.scripts}"
    return None


def test_interpreter_equals_pytrees_on_random_trees():
    n_node_ticks = 0
    kinds_seen = set()
    for case in cases():
        want = run_pytrees(case)
        got = run_interpreter(case)
        assert _diff(case, got, want) is None, _diff(case, got, want)
        n_node_ticks += sum(s is not None for tick in want for s in tick.values())
        kinds_seen |= {_kind(n) for n in case.model.nodes()}
    assert kinds_seen >= {_kind_word(k) for k in PY_KINDS}, kinds_seen
    assert n_node_ticks > 10_000


def _kind(n):
    if isinstance(n, (m.Sequence, m.Selector)):
        return n.kind + ("_memory" if n.memory else "")
    if isinstance(n, m.Parallel):
        return f"parallel {n.policy}" + (" memory" if n.memory else "")
    if isinstance(n, m.OneShot):
        return f"one_shot {n.policy}"
    return n.kind


def _kind_word(k):
    return {"parallel_all": "parallel success_on_all", "parallel_all_memory": "parallel success_on_all memory",
            "parallel_one": "parallel success_on_one",
            "parallel_selected": "parallel success_on_selected",
            "parallel_selected_memory": "parallel success_on_selected memory",
            "one_shot": "one_shot on_completion", "one_shot_success": "one_shot on_successful_completion",
            "one_shot_failure": "one_shot failure_only"}.get(k, k)


# --------------------------------------------------------------------------- NuSMV


def observation_spec(name, case: OracleCase, expected: list[dict]) -> m.Spec:
    """Invariant: in the state with t == k, every node of the tree has status expected[k]."""
    t = m.Var("t", m.IntType(0, case.ticks))
    parts = [binop("implies", binop("==", t, lit(k)), conjunction([status_atom(i, s) for i, s in sts.items()]))
             for k, sts in enumerate(expected)]
    return m.Spec(name, "invariant", conjunction(parts))


def batch_model(batch: list[OracleCase], expected: list[list[dict]]) -> m.Model:
    """All trees of `batch` under one parallel, each wrapped so that it never stops."""
    kids, specs = [], []
    for case, exp in zip(batch, expected):
        inner = m.Force(f"w{case.seed}s", f"w{case.seed}s", case.model.root, "success", "running")
        kids.append(m.Force(f"w{case.seed}f", f"w{case.seed}f", inner, "failure", "running"))
        specs.append(observation_spec(f"tree{case.seed}", case, exp))
    # the control: one status of the first tree's first tick flipped; NuSMV must find it
    case0, exp0 = batch[0], [dict(x) for x in expected[0]]
    rid = case0.model.root.id
    exp0[0][rid] = next(s for s in STATUSES if s != exp0[0][rid])
    specs.append(observation_spec("control", case0, exp0))
    root = m.Parallel("oracle_root", "oracle_root", tuple(kids), "success_on_all", False)
    return oracle_model(root, TICKS, "oracle_batch", specs)


@pytest.mark.engine
@pytest.mark.parametrize("batch_no", range(N_TREES // BATCH))
def test_nusmv_equals_pytrees_on_random_trees(batch_no, nusmv, tmp_path):
    batch = cases()[batch_no * BATCH:(batch_no + 1) * BATCH]
    expected = [run_pytrees(c) for c in batch]
    model = batch_model(batch, expected)
    ts = lower(model, {})
    smv = tmp_path / "oracle.smv"
    smv.write_text(render(ts))
    by_name = {r.name: r for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
    verdicts = {p.spec: by_name[p.name].verdict for p in ts.specs}
    assert verdicts.pop("control") == "violated"
    bad = sorted(k for k, v in verdicts.items() if v != "holds")
    assert not bad, f"NuSMV disagrees with py_trees on {bad}"
    assert len(verdicts) == len(batch)


def test_batch_wrapping_does_not_change_a_tree():
    """The NuSMV batch's premise, checked on the interpreter: a tree under the
    never-stopping wrappers and the parallel has the same statuses as alone."""
    batch = cases(30)
    model = batch_model(batch, [run_pytrees(c) for c in batch])
    it = Interpreter(model, {})
    state = next(iter(it.initial_states()))
    for k in range(TICKS):
        r = it.tick(state, {})
        for case in batch:
            alone = run_interpreter(case)[k]
            assert {i: r.statuses[i] for i in alone} == alone
        state = r.next_state


def test_scripts_reach_every_status_and_kind_mix():
    """The generator really mixes: memory nodes see running children and get stopped."""
    stopped_running = 0
    for case in cases(100):
        for tick in run_interpreter(case):
            for n in case.model.nodes():
                for c in m.children(n):
                    if tick[n.id] in ("success", "failure") and tick[c.id] == "running":
                        stopped_running += 1
    assert stopped_running > 50



# --------------------------------------------------------------------------- issue 10's examples, everywhere

def _issue_case(seed, root, scripts):
    return OracleCase(seed, TICKS, oracle_model(root, TICKS, f"issue{seed}"), scripts)


def issue_cases():
    """Issue 10's examples: (name, case, {(tick, node): status py_trees gives})."""
    def leaf(nid, *script):
        return oracle_leaf(nid, script, TICKS), {nid: tuple(script) + (script[-1],) * (TICKS - len(script))}

    out = []
    s, ss = leaf("i1_s", "success")
    f, fs = leaf("i1_f", "failure")
    out.append(("success_on_one_S_F_is_failure",
                _issue_case(1001, m.Parallel("i1_p", "i1_p", (s, f), "success_on_one"), {**ss, **fs}),
                {(0, "i1_p"): "failure"}))
    f, fs = leaf("i2_f", "failure")
    r, rs = leaf("i2_r", "running")
    out.append(("success_on_one_F_R_is_failure",
                _issue_case(1002, m.Parallel("i2_p", "i2_p", (f, r), "success_on_one"), {**fs, **rs}),
                {(0, "i2_p"): "failure"}))
    a1, s1 = leaf("i3_a1", "success")
    a2, s2 = leaf("i3_a2", "running")
    a3, s3 = leaf("i3_a3", "failure")
    seq_ = m.Sequence("i3_seq", "i3_seq", (a1, a2), True)
    out.append(("stopped_memory_sequence_reruns_a1",
                _issue_case(1003, m.Parallel("i3_p", "i3_p", (seq_, a3), "success_on_all"), {**s1, **s2, **s3}),
                {(0, "i3_p"): "failure", (1, "i3_a1"): "success", (1, "i3_a2"): "running"}))
    a1, s1 = leaf("i4_a1", "failure")
    a2, s2 = leaf("i4_a2", "success")
    rep = m.Repeat("i4_rep", "i4_rep", a2, 2)
    out.append(("stopped_repeat_back_at_zero",
                _issue_case(1004, m.Parallel("i4_p", "i4_p", (a1, rep), "success_on_all"), {**s1, **s2}),
                {(0, "i4_rep"): "running", (1, "i4_rep"): "running", (2, "i4_rep"): "running"}))
    return out


ISSUE = issue_cases()


def run_package(case: OracleCase, tmp_path, name: str) -> list[dict]:
    """The tree through `btm-verify build --target python`, ticked: statuses per tick."""
    build_package(case.model, {}, tmp_path, package=name)
    sys.path.insert(0, str(tmp_path))
    try:
        pkg = importlib.import_module(name)
    finally:
        sys.path.remove(str(tmp_path))
    tree = pkg.Tree(pkg.ScriptedEnvironment([{}] * case.ticks))
    return [tree.tick().statuses for _ in range(case.ticks)]


def test_generated_package_equals_pytrees_on_random_trees(tmp_path):
    """The build target (py_trees' classes, TickTimeout for `timeout`) ticks like
    the trees built here from py_trees' classes (py_trees' own Timeout)."""
    for case in cases(60):
        got = run_package(case, tmp_path / str(case.seed), f"oracle_pkg_{case.seed}")
        assert _diff(case, got, run_pytrees(case)) is None, _diff(case, got, run_pytrees(case))


@pytest.mark.parametrize("name,case,facts", ISSUE, ids=[x[0] for x in ISSUE])
def test_issue10_examples_pytrees_interpreter_and_build(name, case, facts, tmp_path):
    want = run_pytrees(case)
    assert {k: want[k[0]][k[1]] for k in facts} == facts, "py_trees itself"
    assert _diff(case, run_interpreter(case), want) is None
    got = run_package(case, tmp_path, f"issue10_{case.seed}")
    assert _diff(case, got, want) is None, "the generated py_trees package"


@pytest.mark.engine
def test_issue10_examples_on_nusmv(nusmv, tmp_path):
    cases_ = [c for _, c, _ in ISSUE]
    expected = [run_pytrees(c) for c in cases_]
    ts = lower(batch_model(cases_, expected), {})
    smv = tmp_path / "issue10.smv"
    smv.write_text(render(ts))
    by_name = {r.name: r for r in nusmv.check(smv, [Property(p.name, p.kind) for p in ts.specs])}
    verdicts = {p.spec: by_name[p.name].verdict for p in ts.specs}
    assert verdicts == {**{f"tree{c.seed}": "holds" for c in cases_}, "control": "violated"}
