"""The public Python API: load, lower, check and simulate a model with plain parameters.

    import btm_verify
    model = btm_verify.load("models/examples/counter.bt")
    result = btm_verify.check(model, specs=["never_max"])
    result.reports[0].result.verdict, result.reports[0].trace, result.exit_code

`model` is a path to a .bt file or a loaded `Model` everywhere (`check` also
takes the `Lowered` that `lower` returns). The commands in `commands/` are
thin argument parsers over these functions. Errors in the input are
`errors.BtmError`; every counterexample `check` returns has been replayed by
the interpreter (a disagreement raises `errors.InternalError`).
"""
from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Iterable

from .errors import BtmError, EngineError, Location
from .lemmas import check_with_lemmas, plan as lemma_plan, with_restated
from .pipeline import Lowered, MonitorOptions, build_monitors, load_model, lower_model
from .simulation import SimResult, run_simulation

__all__ = ["load", "lower", "check", "simulate", "select_specs", "CheckResult", "SpecReport",
           "Lowered", "SimResult"]


def load(path, without_monitors: Iterable[str] = (), spec_files: Iterable[str] = (),
         nodes: Iterable[str] = (), leaves: str | None = None):
    """Parse and check the .bt file at `path` with the specs of `spec_files`
    added; drop the named monitors' statements. A `.xml` file is BT.CPP XML,
    imported with the node libraries `nodes` and the leaves file `leaves`."""
    return load_model(path, without_monitors, spec_files, nodes, leaves)


def _model(model, without_monitors=()):
    if isinstance(model, (str, Path)):
        return load_model(model, without_monitors)
    return model.without_monitors(list(without_monitors)) if without_monitors else model


def lower(model, without_monitors: Iterable[str] = (), encoding: str = "dfa",
          translator: str = "builtin", translator_path: str | None = None,
          gf_as_ctl: bool = False) -> Lowered:
    """The model's automata, transition system (ir/ts.py) and .smv text.

    `gf_as_ctl`: write `G F p` specs as `AG AF p` (right for the BDD methods)."""
    from .ir.lower import LowerOptions

    without = list(without_monitors)
    return lower_model(_model(model, without), MonitorOptions(encoding, translator, translator_path),
                       LowerOptions(gf_as_ctl=gf_as_ctl), without)


@dataclass
class SpecReport:
    """One spec's engine result (named as in the model) and its confirmed tick trace."""

    result: object           # engines.results.PropertyResult
    trace: object = None     # traces.ticktrace.TickTrace, for a violated spec
    assumes: tuple = ()      # the proved lemmas assumed while checking it (lemmas.py)
    assumed: bool = False    # a lemma that was proved, so assumed by the specs after it


@dataclass
class CheckResult:
    """What `check` found: one report per spec checked, the engine, and its fault if any."""

    lowered: Lowered
    engine: object
    reports: list = field(default_factory=list)
    fault: EngineError | None = None  # the engine failed after `reports` were obtained
    build_seconds: float = 0.0

    @property
    def model(self):
        return self.lowered.model

    @property
    def exit_code(self) -> int:
        """0 every spec holds, 1 one is violated, 2 an engine fault, or (no violation
        found) an unknown verdict or a spec that timed out."""
        verdicts = {r.result.verdict for r in self.reports}
        if self.fault is not None:
            return 2
        if "violated" in verdicts:
            return 1
        return 2 if {"unknown", "timeout"} & verdicts else 0


def select_specs(model, names: Iterable[str] | None = None) -> list:
    """The model's specs named by `names` (all of them if none), in the given order."""
    names = list(names or [])
    if not model.specs:
        raise BtmError(f"the model {model.name} has no spec", Location(model.file, 1, 1),
                       hint="add e.g. `spec safe = invariant …`")
    if not names:
        return list(model.specs.values())
    unknown = [n for n in names if n not in model.specs]
    if unknown:
        raise BtmError(f"no spec named {unknown[0]!r}", hint=f"the model's specs: {', '.join(model.specs)}")
    return [model.specs[n] for n in dict.fromkeys(names)]


def check(model, specs: Iterable[str] | None = None, without_monitors: Iterable[str] = (),
          encoding: str = "dfa", translator: str = "builtin", translator_path: str | None = None,
          engine=None, method: str = "auto", bound: int | None = None, timeout: float | None = None,
          interactive: bool = False,
          on_progress: Callable[[str, list], None] | None = None) -> CheckResult:
    """Check `specs` (default: all) of `model` with the engine (a path, "nusmv", "nuxmv",
    an `engines` Engine, or None for the first one found).

    `method`: auto | bdd | bmc | ic3; `bound`: the BMC bound (20 with bmc by default);
    `timeout`: seconds per spec. `on_progress(spec_done, specs_left)` is called as
    each verdict arrives. An engine fault does not raise: the results obtained
    before it are kept and the fault is in `CheckResult.fault`. The model's lemmas
    are always checked first (even when `specs` names none of them) and the proved
    ones are assumed by the specs after them (lemmas.py); reports come in that order.
    """
    from .engines import find_engine

    started = time.monotonic()
    if isinstance(model, Lowered):
        lowered = model
    else:
        lowered = lower(model, without_monitors, encoding, translator, translator_path,
                        gf_as_ctl=method in ("auto", "bdd"))
    chosen = select_specs(lowered.model, specs)
    if engine is None or isinstance(engine, (str, Path)):
        engine = find_engine(str(engine) if engine is not None else None)
    smv_props = {p.spec: p for p in lowered.ts.specs}  # the SMV property of each spec (names may differ)
    if bound is None and method == "bmc":
        bound = 20
    out = CheckResult(lowered, engine, build_seconds=time.monotonic() - started)
    order = lemma_plan(lowered.model, chosen, condition=lambda s: smv_props[s.name].expr)
    spec_of = {smv_props[n].name: lowered.model.specs[n] for n in order.asked}
    runner = _Runner(lowered, engine, smv_props, spec_of, out, dict(method=method, bound=bound, timeout=timeout,
                     interactive=interactive), on_progress, [smv_props[s.name].name for s in order.order])
    with tempfile.TemporaryDirectory(prefix="btm-verify-") as tmp:
        runner.tmp = Path(tmp)
        results = check_with_lemmas(order, runner.run, lambda: out.fault is not None,
                                    bdd=_bdd_invariants(engine, method))
    for res in with_restated(order, results, lambda n: smv_props[n].name):
        spec = spec_of[res.name]
        try:
            out.reports.append(_report(lowered, spec, res, order.assumed.get(spec.name, ()),
                                       spec.name in order.proved))
        except EngineError as exc:  # this spec's trace is broken: keep the other specs' results
            out.fault = out.fault or exc
    return out


def _bdd_invariants(engine, method: str) -> bool:
    """Whether `engine` checks invariants with BDDs under `method` (lemmas.py then
    checks lemmas and invariants in one run)."""
    if getattr(engine, "input_format", "smv") != "smv":
        return False
    try:
        return engine.resolve_method(method, "invariant") == "bdd"
    except BtmError:
        return False


class _Runner:
    """Runs the engine on one phase of specs (lemmas.py) with some lemmas assumed:
    the .smv plus their INVARs, or the AIGER problem with them as constraints."""

    def __init__(self, lowered, engine, smv_props, spec_of, out, options, on_progress, all_props):
        self.lowered, self.engine, self.smv_props, self.spec_of = lowered, engine, smv_props, spec_of
        self.out, self.options, self.on_progress = out, options, on_progress
        self.left = list(all_props)  # SMV names not answered yet, in checking order
        self.tmp: Path | None = None
        self.problem = None  # the AIGER problem, built once (ABC and the portfolio)

    def progress(self, result):
        if result.name in self.left:
            self.left.remove(result.name)
        if self.on_progress is not None:
            self.on_progress(self.spec_of[result.name].name, [self.spec_of[n].name for n in self.left])

    def run(self, specs, assumed: tuple) -> list:
        from .engines import Property

        props = [self.smv_props[s.name] for s in specs]
        lemma_props = tuple(self.smv_props[n].name for n in assumed)
        smv_path = self.tmp / (f"{self.lowered.model.name}.smv" if not assumed
                               else f"{self.lowered.model.name}_assume{len(assumed)}.smv")
        if not smv_path.exists():
            from .smv.emit import assumptions

            smv_path.write_text(self.lowered.smv + assumptions(self.lowered.ts, lemma_props))
            from .smv.order import order_text

            order = order_text(self.lowered.ts)  # NuSMV's BDD order, passed as -i (smv/order.py)
            if order is not None:
                smv_path.with_suffix(".ord").write_text(order)
        source = smv_path
        from .aiger.problem import refusal

        if getattr(self.engine, "bdd", None) and refusal(self.lowered.ts):  # the portfolio's BDD side alone
            self.engine = self.engine.bdd
        if getattr(self.engine, "input_format", "smv") == "aiger":  # ABC and the portfolio
            if self.problem is None:
                from .aiger import AigerProblem
                self.problem = AigerProblem(self.lowered.ts, smv_path)
            self.problem.smv_path = smv_path
            for p in props:
                self.problem.assumptions[p.name] = lemma_props
            source = self.problem
        try:
            return self.engine.check(source, [Property(p.name, p.kind) for p in props],
                                     on_progress=self.progress, **self.options)
        except EngineError as exc:
            if len(props) == 1 and specs[0].lemma and exc.message.startswith("timeout") and not exc.partial:
                return [self._timed_out(props[0], exc)]  # not assumed; the check goes on
            self.out.fault = exc
            return exc.partial

    def _timed_out(self, prop, exc):
        """The result of a lemma whose engine (ABC: a timeout is a fault) took too long."""
        from .engines.base import resolve_timeout
        from .engines.results import PropertyResult

        result = PropertyResult(prop.name, prop.kind, "timeout", self.engine.name, self.options["method"],
                                resolve_timeout(self.options["timeout"]), message=exc.message)
        self.progress(result)
        return result


def _report(lowered, spec, res, assumes: tuple = (), proved: bool = False) -> SpecReport:
    """The engine result under the spec's own name and kind (`lemma` for a lemma), with
    its confirmed trace and the lemmas it assumed."""
    from .traces.build import tick_trace
    from .traces.confirm import confirm

    how = f"{res.method}, as {res.kind.upper() if res.kind != 'invariant' else res.kind}" if res.kind != spec.kind else res.method
    res = replace(res, name=spec.name, kind="lemma" if spec.lemma else spec.kind, method=how)
    trace = None
    if res.verdict == "violated" and res.trace is not None:
        # a run of the model itself, lemmas or not: the interpreter needs no assumption
        trace = tick_trace(lowered.model, lowered.ts, replace(res, kind=spec.kind),
                           without_monitors=lowered.without_monitors)
        confirm(lowered.model, lowered.monitors, trace)  # raises InternalError on a mismatch
    return SpecReport(res, trace, tuple(assumes), spec.lemma and proved)


def simulate(model, ticks: int = 20, seed: int = 0, without_monitors: Iterable[str] = (),
             encoding: str = "dfa", translator: str = "builtin", translator_path: str | None = None,
             on_tick=None) -> SimResult:
    """One random run of `ticks` ticks on the interpreter (seeded by `seed`).

    ``on_tick(index, state, result, violated_specs, unsafe_count)`` is called after each tick."""
    if ticks < 0:
        raise BtmError("--ticks must be at least 0")
    m = _model(model, list(without_monitors))
    monitors = build_monitors(m, MonitorOptions(encoding, translator, translator_path), m.monitors_used())
    return run_simulation(m, monitors, ticks, seed, on_tick)
