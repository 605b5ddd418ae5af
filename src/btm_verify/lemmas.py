"""Lemmas: invariants proved first, then assumed by the other specs (`lemma NAME = …`).

Order (`check_with_lemmas`): every lemma of the model, in declaration order, each
assuming the lemmas before it that were proved; then the specs asked for,
assuming every proved lemma. A lemma that is violated, unknown or timed out is
not assumed. `--spec X` still checks every lemma (X may need them).

Why this is sound: a proved lemma holds in every reachable state (with every
choice of that state's tick), so restricting the system to the states where it
holds (an ``INVAR`` in the .smv, a constraint in the AIGER circuit) removes only
unreachable states: the reachable states and the paths through them, hence
every invariant, LTL and CTL verdict from the initial states, are unchanged. A
counterexample found under assumed lemmas is a run of the model itself, which
the interpreter confirms without them.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable


@dataclass
class Plan:
    """The lemmas to prove first and the other specs to check after them."""

    lemmas: list
    others: list
    restates: dict = field(default_factory=dict)  # spec name -> the lemma with its condition
    asked: list = field(default_factory=list)    # every spec name, in the order of the reports
    assumed: dict = field(default_factory=dict)  # spec name -> the lemma names it assumed
    proved: list = field(default_factory=list)   # lemma names proved (so assumed after)

    @property
    def order(self) -> list:
        return self.lemmas + self.others


def plan(model, chosen, condition: Callable | None = None) -> Plan:
    """Every lemma of `model` (declaration order), then the `chosen` specs that are
    not lemmas. With `condition(spec)` (its lowered property), a chosen invariant whose
    condition is a lemma's is not checked again: it `restates` that lemma and takes
    its verdict (the drone models' `safety` and `drone_free`)."""
    lemmas = [s for s in model.specs.values() if getattr(s, "lemma", False)]
    p = Plan(lemmas, [s for s in chosen if not getattr(s, "lemma", False)])
    p.asked = [s.name for s in p.order]
    if condition is not None:
        stated = {condition(lem): lem.name for lem in lemmas}
        p.restates = {s.name: stated[condition(s)] for s in p.others
                      if s.kind == "invariant" and condition(s) in stated}
        p.others = [s for s in p.others if s.name not in p.restates]
    return p


def with_restated(p: Plan, results: list, smv_name: Callable[[str], str]) -> list:
    """`results` (engine results named `smv_name(spec)`) plus, for each spec that restates
    a lemma, the lemma's result under the spec's name (method ``= lemma NAME``, assuming
    what the lemma assumed), in the order of `p.asked`."""
    by_name = {r.name: r for r in results}
    out = list(results)
    for spec, lemma in p.restates.items():
        if smv_name(lemma) in by_name:
            out.append(replace(by_name[smv_name(lemma)], name=smv_name(spec), method=f"= lemma {lemma}",
                               seconds=0.0))
            p.assumed[spec] = p.assumed.get(lemma, ())
    rank = {smv_name(n): i for i, n in enumerate(p.asked)}
    return sorted(out, key=lambda r: rank[r.name])


def check_with_lemmas(p: Plan, run: Callable[[list, tuple], list], failed: Callable[[], bool],
                      bdd: bool = False) -> list:
    """The results of all specs of `p`, checked in phases: one phase per lemma, then
    one for the others. `run(specs, assumed_lemma_names)` checks specs with those
    lemmas assumed and returns their results (engine `PropertyResult`s in the order
    of `specs`; fewer after an engine fault, when `failed()` becomes true and no
    further phase runs).

    `bdd`: invariants are checked by BDD reachability, which computes the same
    reachable states with or without an assumed lemma. Then the lemmas and the
    invariant specs are checked together in one run (one reachability, no
    assumption), and only the LTL/CTL specs after them assume the proved lemmas
    (their fixpoints range over all states the INVARs allow)."""
    if bdd and p.lemmas:
        return _bdd_phases(p, run, failed)
    results: list = []
    for lem in p.lemmas:
        p.assumed[lem.name] = tuple(p.proved)
        got = run([lem], tuple(p.proved))
        results += got
        if failed():
            return results
        if got and got[0].verdict == "holds":
            p.proved.append(lem.name)
    if p.others:
        assume = tuple(p.proved)
        for s in p.others:
            p.assumed[s.name] = assume
        results += run(p.others, assume)
    return results


def _bdd_phases(p: Plan, run, failed) -> list:
    first = p.lemmas + [s for s in p.others if s.kind == "invariant"]
    for s in first:
        p.assumed[s.name] = ()
    results = run(first, ())
    p.proved += [r_spec.name for r_spec, r in zip(first, results)
                 if r_spec.lemma and r.verdict == "holds"]
    temporal = [s for s in p.others if s.kind != "invariant"]
    if temporal and not failed():
        for s in temporal:
            p.assumed[s.name] = tuple(p.proved)
        results += run(temporal, tuple(p.proved))
    return results
