"""Exploration against brute force on random models, and the generator itself."""
from __future__ import annotations

import itertools

import pytest
from randmodels import random_case, state_space_bound

from btm_verify.dsl import model as m
from btm_verify.interp import Interpreter, check_invariant, explore, replay
from btm_verify.interp.expr import in_domain

SEEDS = range(60)


def full_choice_product(it: Interpreter):
    doms = it.choice_domains()
    names = sorted(doms)
    for combo in itertools.product(*(doms[n] for n in names)):
        yield dict(zip(names, combo))


def brute_force(it: Interpreter):
    """Reachable states by fixpoint over the full choice product (no pruning, no BFS)."""
    reach = set(it.initial_states())
    frontier = set(reach)
    while frontier:
        new = set()
        for s in frontier:
            for ch in full_choice_product(it):
                new.add(it.tick(s, ch).next_state)
        frontier = new - reach
        reach |= frontier
    return reach


def check_domains(it: Interpreter, s):
    for name, v in s.vars:
        assert in_domain(it.model.variables[name].type, v), (name, v)
    doms = it.memory_domains()
    for nid, v in s.memory:
        assert v in doms[nid], (nid, v)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("encoding", ["dfa", "subset"])
def test_explore_matches_brute_force(seed, encoding):
    case = random_case(seed)
    it = Interpreter(case.model, case.monitors(encoding))
    g = explore(it)
    reach = brute_force(it)
    assert set(g.states) == reach
    assert len(g.states) == len(reach) <= state_space_bound(case.model, case.monitors(encoding))
    for s in reach:
        check_domains(it, s)
    # every invariant: exhaustive (state, full choices) search agrees with check_invariant
    for spec in case.model.specs.values():
        if spec.kind != "invariant":
            continue
        bad = [(s, ch) for s in reach for ch in full_choice_product(it)
               if not it.holds(spec.expr, s, it.tick(s, ch))]
        cex = check_invariant(it, spec.expr)
        assert (cex is None) == (not bad), spec.name
        if cex is not None:
            # the path is real: replaying its choices from its first state gives its states
            states = [s for s, _, _ in cex]
            assert states[0] in set(it.initial_states())
            rs = replay(it, states[0], [c for _, c, _ in cex])
            assert [r.next_state for r in rs[:-1]] == states[1:]
            assert not it.holds(spec.expr, states[-1], rs[-1])


@pytest.mark.parametrize("seed", SEEDS)
def test_successors_partition_the_choice_product(seed):
    case = random_case(seed)
    it = Interpreter(case.model, case.dfa)
    for s in itertools.islice(explore(it).states, 20):
        succ = list(it.successors(s))
        full = list(full_choice_product(it))
        for ch in full:
            matches = [r for c, r in succ if all(ch[k] == v for k, v in c.items())]
            assert len(matches) == 1
            r = it.tick(s, ch)
            assert r.next_state == matches[0].next_state
            assert r.statuses == matches[0].statuses
            assert r.events == matches[0].events


def test_generator_is_deterministic_and_varied():
    a, b = random_case(11), random_case(11)
    assert a.model.root == b.model.root and a.model.variables == b.model.variables
    kinds = set()
    memory = set()
    stmts = set()
    monitors = 0
    sizes = []
    for seed in range(150):
        case = random_case(seed)
        it = Interpreter(case.model, case.dfa)
        sizes.append(len(explore(it)))
        monitors += bool(case.dfa)
        for n in case.model.nodes():
            kinds.add(type(n).__name__)
            if getattr(n, "memory", False):
                memory.add(type(n).__name__)
            if isinstance(n, m.Action):
                stmts |= {type(s).__name__ for s in n.body}
        assert state_space_bound(case.model, case.subset) <= 3000
        depth = _depth(case.model.root)
        assert depth <= 3
    assert kinds == {"Check", "Action", "Sequence", "Selector", "Parallel", "Inverter", "Force",
                     "Repeat", "OneShot", "Retry", "Timeout", "EternalGuard"}
    assert memory == {"Sequence", "Selector", "Parallel"}
    assert stmts == {"Assign", "Choose", "If", "Return", "MonitorStmt"}
    assert monitors > 20
    assert max(sizes) > 15


def _depth(n):
    ch = m.children(n)
    return 0 if not ch else 1 + max(_depth(c) for c in ch)


def test_catalogue_dfa_and_subset_agree_on_verdicts():
    """The hand-written monitors: both encodings give the same verdict on every short word
    (for these formulas the subset encoding is exact)."""
    from randmodels import CATALOGUE, catalogue_monitor
    for kind, (_, atoms, _, _) in CATALOGUE.items():
        d, s = catalogue_monitor(kind, kind, "dfa"), catalogue_monitor(kind, kind, "subset")
        letters = [dict(zip(atoms, bits)) for bits in itertools.product((False, True), repeat=len(atoms))]
        for n in range(1, 5):
            for word in itertools.product(letters, repeat=n):
                ds, ss = d.initial, s.initial
                for letter in word:
                    ds, ss = d.step(ds, letter), s.step(ss, letter)
                    assert d.verdict(ds) == s.verdict(ss), (kind, word)


@pytest.mark.parametrize("kind", ["always", "eventually", "response", "until"])
def test_catalogue_matches_build_monitor(kind):
    """The generator's hand-written DFAs give the verdicts of monitors.build on every word
    of length ≤ 4 (so the lead may use either in differential tests)."""
    from btm_verify.monitors import build
    from randmodels import CATALOGUE, catalogue_monitor
    formula, atoms, _, _ = CATALOGUE[kind]
    decl = m.MonitorDecl(kind, formula, {p: m.Lit(True, m.BOOL) for p in atoms})
    built = build.build_monitor(decl, encoding="dfa", feasible=False)
    mine = catalogue_monitor(kind, kind, "dfa")
    letters = [dict(zip(atoms, bits)) for bits in itertools.product((False, True), repeat=len(atoms))]
    for n in range(1, 5):
        for word in itertools.product(letters, repeat=n):
            a, b = built.initial, mine.initial
            for letter in word:
                a, b = built.step(a, letter), mine.step(b, letter)
                assert built.verdict(a) == mine.verdict(b), (kind, word)


@pytest.mark.parametrize("seed", range(40))
def test_check_ltl_agrees_with_check_invariant_on_G(seed):
    """G a by the Büchi product = the invariant a by BFS (two independent algorithms);
    and the random LTL spec yields a lasso that really is a run."""
    from btm_verify.interp import check_ltl
    from btm_verify.ltl.formula import Atom, UnOp
    case = random_case(seed)
    it = Interpreter(case.model, case.dfa)
    g = explore(it)
    for spec in case.model.specs.values():
        if spec.kind == "invariant":
            assert (check_ltl(it, UnOp("G", Atom(spec.expr)), graph=g) is None) == \
                (check_invariant(it, spec.expr) is None)
    lasso = check_ltl(it, case.model.specs["ltl0"].formula, graph=g)
    if lasso is not None:
        run_ = lasso.prefix + lasso.loop
        assert run_[0][0] in set(it.initial_states())
        rs = replay(it, run_[0][0], [c for _, c, _ in run_])
        assert [r.next_state for r in rs[:-1]] == [s for s, _, _ in run_[1:]]
        assert rs[-1].next_state == lasso.loop[0][0]
