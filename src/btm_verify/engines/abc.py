"""ABC (Berkeley's `berkeley-abc`): SAT-based model checking of AIGER circuits.

ABC does not read .smv. It is given an *AIGER problem*: an object with
``write(name, path)`` (the .aig of one property, a single `bad` output) and
``decode(name, witness_text, frames)`` (ABC's counterexample back to an
engine :class:`Trace`), which btm_verify.aiger.AigerProblem provides. This
module only runs ABC on such files and reads what it prints::

    berkeley-abc -c "read_aiger p.aig; pdr; print_status; write_cex p.cex"

``print_status`` says ``Status = 1`` (proved), ``Status = 0 ... Frame = N``
(a counterexample of N+1 frames, written by ``write_cex``) or ``Status = -1``
(undecided). One ABC process per property, in its own process group, killed
at the timeout.

Methods: ``pdr`` (IC3/PDR, the default), ``int`` (interpolation), ``bmc3``
(bounded, `--bound` frames), ``dprove`` (ABC's combined prover), ``kind``
(k-induction, `ind`, up to `--bound` frames, default 3; `pdr` when it is
undecided), ``bmc-pdr`` (`bmc3` for at most `LASSO_SLICE` seconds, then `pdr`:
the default for liveness, whose short lassos bounded search finds at once and
pdr only after minutes). ``ic3`` means ``pdr`` here, ``bmc`` means ``bmc3``.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import tempfile
import time
from pathlib import Path
from typing import ClassVar, Sequence

from ..errors import BtmError, EngineError
from . import processes
from .base import Engine, resolve_timeout, start_timeout
from .output import memory_limiter
from .results import Property, PropertyResult

ABC_METHODS = ("pdr", "int", "bmc3", "dprove", "kind", "bmc-pdr")
#: the ABC commands a method needs (its own name if not listed)
NEEDS = {"kind": ("bmc3", "ind", "pdr"), "bmc-pdr": ("bmc3", "pdr")}
KIND_DEPTH = 3  # `--method kind` without --bound: k-induction up to 3 frames
#: `bmc-pdr`: seconds of bounded search before pdr (at most a third of the limit).
#: Dense 50x50 without the loop monitor: 0.46 s against 253 s of pdr alone
#: (docs/engines-abc.md, scripts/bench_design_time.py).
LASSO_SLICE = 10.0
#: what the generic method names mean for ABC (`auto`: see ABC.auto_method)
ALIASES = {"auto": "pdr", "ic3": "pdr", "bmc": "bmc3"}
_BANNER = re.compile(r"UC Berkeley, ABC (\S+)")
_STATUS = re.compile(r"^Status = (-?\d+)\s+Frames = (-?\d+)\s+(.*)$", re.M)
_CEX = re.compile(r"Frame =\s*(\d+)\s+FF =\s*(\d+)\s+PI =\s*(\d+)")


class ABC(Engine):
    name = "abc"
    binary_names = ("berkeley-abc", "abc")
    banner_word = "ABC"
    prompt = "abc 01> "
    input_format: ClassVar[str] = "aiger"

    @classmethod
    def probe(cls, path: Path, timeout: float | None = None) -> "ABC":
        """Run ``abc -c "version; help"`` once: the banner names ABC and its version."""
        limit = start_timeout(timeout)
        try:
            proc = subprocess.Popen([str(path), "-c", "version; help"], stdin=subprocess.DEVNULL,
                                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    start_new_session=True)
        except OSError as exc:
            raise EngineError(f"cannot run {path}: {exc.strerror}") from None
        processes.started(proc.pid, "probe")
        try:
            out, _ = proc.communicate(timeout=limit)
        except subprocess.TimeoutExpired:
            raise EngineError(f"{path} did not answer `version` within {limit:g} s; probe killed") from None
        finally:
            processes.kill_group(proc.pid)
            proc.wait()
            processes.ended(proc.pid)
        text = out.decode("utf-8", "replace")
        engine = cls.from_banner(path, text, frozenset(re.findall(r"(?<![\w&])[a-z][a-z0-9_]*\b", text)))
        if engine is None:
            raise EngineError(f"{path} does not look like ABC (no `UC Berkeley, ABC` banner)")
        return engine

    @classmethod
    def from_banner(cls, path, banner: str, commands: frozenset[str]) -> "ABC | None":
        m = _BANNER.search(banner)
        if not m or not commands & set(ABC_METHODS):  # e.g. the usage text of a NuSMV-style probe
            return None
        have = frozenset(c for c in ABC_METHODS if set(NEEDS.get(c, (c,))) <= commands)
        return cls(Path(path), m.group(1), have, commands)

    @staticmethod
    def looks_like(banner: str) -> bool:
        """True for what ABC prints when started the NuSMV way (``-int``: its usage text)."""
        return bool(_BANNER.search(banner) or re.search(r"usage: \S+ \[-c cmd\] \[-q cmd\]", banner))

    # --- methods ------------------------------------------------------------------------------
    def resolve_method(self, method: str, kind: str) -> str:
        if method == "auto":
            return self.auto_method(kind)
        m = ALIASES.get(method, method)
        if m not in ABC_METHODS:
            raise BtmError(f"ABC has no method {method!r}",
                           hint="use pdr, int, bmc3, dprove, kind, bmc-pdr (or auto / ic3 / bmc), or --engine nusmv for BDDs")
        if m not in self.capabilities:
            raise BtmError(f"ABC {self.version} at {self.path} has no `{m}` command")
        return m

    def auto_method(self, kind: str) -> str:
        """`kind` for invariants (k-induction settles inductive ones, such as the drone's
        safety, in one SAT call per frame; else pdr), `bmc-pdr` for liveness (l2s)."""
        want = "kind" if kind == "invariant" else "bmc-pdr"
        return want if want in self.capabilities else "pdr"

    def abc_command(self, method: str, bound: int | None) -> str:
        """ABC's commands for a method. `dc2` (AIG rewriting; inputs and latches stay as
        they are, so the witness still fits the file) first made pdr 3.4x faster on dense
        30x30 (docs/engines-abc.md)."""
        if method == "bmc3":
            return f"bmc3 -F {int(bound)}" if bound is not None else "bmc3"
        if method in ("pdr", "int"):
            return f"dc2; {method}"
        return method

    def effective_bound(self, method: str, bound: int | None) -> int | None:
        if method == "kind":
            return KIND_DEPTH if bound is None else max(int(bound), 1)
        return (20 if bound is None else int(bound)) if method == "bmc3" else None

    # --- running ------------------------------------------------------------------------------
    def check(self, problem, properties: Sequence[Property], method: str = "auto",
              bound: int | None = None, timeout: float | None = None,
              interactive: bool = False, on_progress=None,
              memory_limit: int | None = None) -> list[PropertyResult]:
        """Check each property of `problem` (an AIGER problem, see the module docstring)."""
        if not hasattr(problem, "write") or not hasattr(problem, "decode"):
            raise BtmError("ABC checks AIGER problems built from the IR, not .smv files",
                           hint="use `btm-verify check --engine abc`, or --engine nusmv for a .smv")
        results: list[PropertyResult] = []
        limit = resolve_timeout(timeout)
        for prop in dict.fromkeys(Property(*p) if isinstance(p, tuple) else p for p in properties):
            m = self.resolve_method(method, prop.kind)
            if not problem.supports(prop.name):
                raise EngineError(f"ABC cannot check {prop.kind} property {prop.name} "
                                  f"(invariants, G F p and syntactically safe LTL only)", partial=results,
                                  hint="use --engine nusmv for this spec")
            try:
                r = self.check_one(problem, prop, m, self.effective_bound(m, bound), limit, memory_limit)
            except EngineError as exc:
                raise EngineError(exc.message, partial=results, hint=exc.hint) from None
            results.append(r)
            if on_progress:
                on_progress(r)
        by_name = {r.name: r for r in results}
        return [by_name[(p if isinstance(p, Property) else Property(*p)).name] for p in properties]

    def check_one(self, problem, prop: Property, method: str, bound: int | None, timeout: float,
                  memory_limit: int | None = None) -> PropertyResult:
        t0 = time.monotonic()
        with tempfile.TemporaryDirectory(prefix="btmv-abc-") as tmp:
            aig, cex = Path(tmp) / "p.aig", Path(tmp) / "p.cex"
            size = problem.write(prop.name, aig)
            if method == "kind":
                out, verdict, frames, message = self._k_induction(aig, cex, prop, bound, timeout, t0, memory_limit)
            elif method == "bmc-pdr":
                out, verdict, frames, message = self._lasso_first(aig, cex, prop, timeout, t0, memory_limit)
            else:
                script = f"read_aiger {aig}; {self.abc_command(method, bound)}; print_status; write_cex {cex}"
                out = self.run_script(script, timeout - (time.monotonic() - t0), prop.name, memory_limit,
                                      nominal=timeout)
                verdict, frames = parse_status(out, self.name)
                message = f"{method}: " + _summary(out)
            trace = None
            if verdict == "violated":
                if not cex.is_file():
                    raise EngineError(f"ABC reported a counterexample for {prop.name} but wrote none")
                c = _CEX.search(out)
                if c and (int(c.group(2)), int(c.group(3))) != (size["latches"], size["inputs"]):
                    raise EngineError(f"ABC's counterexample for {prop.name} is over {c.group(2)} latches "
                                      f"and {c.group(3)} inputs, the file has {size['latches']} and "
                                      f"{size['inputs']}")
                trace = problem.decode(prop.name, cex.read_text(), frames)
        # AG AF p is checked as the LTL G F p it is equivalent to (liveness to safety)
        kind = "ltl" if prop.kind == "ctl" else prop.kind
        return PropertyResult(name=prop.name, kind=kind, verdict=verdict, engine=self.name,
                              method=method, seconds=round(time.monotonic() - t0, 4),
                              bound=bound if verdict == "unknown" and method not in ("kind", "bmc-pdr") else None, trace=trace,
                              message=f"{message} ({size['ands']} ands, {size['latches']} latches)")

    def _k_induction(self, aig, cex, prop, depth, timeout, t0, memory_limit):
        """`kind`: the base case (`bmc3 -F k`: no counterexample of up to k frames) and
        the inductive step (`ind -F k`: k frames without `bad` are never followed by
        `bad`, tried for 1..k-1 frames) in one ABC run; `dc2; pdr` when they decide
        nothing. (out, verdict, frames, message)."""
        script = (f"read_aiger {aig}; bmc3 -F {depth}; print_status; write_cex {cex}; "
                  f"ind -v -F {depth}; print_status")
        out = self.run_script(script, timeout - (time.monotonic() - t0), prop.name, memory_limit, nominal=timeout)
        statuses = [int(m.group(1)) for m in _STATUS.finditer(out)]
        verdict, frames = parse_status(out, self.name)  # the first status: the base case's
        if verdict == "violated":
            return out, verdict, frames, f"kind: base case failed ({_summary(out)})"
        if len(statuses) >= 2 and statuses[1] == 1:
            it = re.search(r"Completed (\d+) iterations", out)
            k = f"{int(it.group(1)) - 1}-induction" if it else f"k-induction, k < {depth}"
            k = "0-induction: no state allowed violates it" if k == "0-induction" else k
            return out, "holds", None, f"kind: proved by {k} (ind)"
        script = f"read_aiger {aig}; dc2; pdr; print_status; write_cex {cex}"
        out = self.run_script(script, timeout - (time.monotonic() - t0), prop.name, memory_limit, nominal=timeout)
        verdict, frames = parse_status(out, self.name)
        return out, verdict, frames, f"kind: {depth}-induction undecided, pdr: " + _summary(out)

    def _lasso_first(self, aig, cex, prop, timeout, t0, memory_limit):
        """`bmc-pdr`: `bmc3` for `LASSO_SLICE` seconds (at most a third of the limit), then
        `dc2; pdr` if it found no counterexample. (out, verdict, frames, message)."""
        slice_ = max(1, int(min(LASSO_SLICE, timeout / 3)))
        out = self.run_script(f"read_aiger {aig}; bmc3 -T {slice_}; print_status; write_cex {cex}",
                              timeout - (time.monotonic() - t0), prop.name, memory_limit, nominal=timeout)
        verdict, frames = parse_status(out, self.name)
        if verdict == "violated":
            return out, verdict, frames, f"bmc-pdr: bmc3 found it ({_summary(out)})"
        out = self.run_script(f"read_aiger {aig}; dc2; pdr; print_status; write_cex {cex}",
                              timeout - (time.monotonic() - t0), prop.name, memory_limit, nominal=timeout)
        verdict, frames = parse_status(out, self.name)
        return out, verdict, frames, f"bmc-pdr: none in {slice_} s of bmc3, pdr: " + _summary(out)

    def run_script(self, script: str, timeout: float, what: str, memory_limit: int | None = None,
                   nominal: float | None = None) -> str:
        """ABC's output for `script`; EngineError on a timeout (`nominal`: the limit to name
        in the message) or a crash."""
        try:
            proc = subprocess.Popen([str(self.path), "-c", script], stdin=subprocess.DEVNULL,
                                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    start_new_session=True, preexec_fn=memory_limiter(memory_limit))
        except OSError as exc:
            raise EngineError(f"cannot run {self.path}: {exc.strerror}") from None
        processes.started(proc.pid, "abc")
        try:
            out, _ = proc.communicate(timeout=max(timeout, 0.01))
        except subprocess.TimeoutExpired:
            raise EngineError(f"timeout: abc took longer than {nominal or timeout:g} s checking property "
                              f"{what}; process killed") from None
        finally:
            processes.kill_group(proc.pid)
            proc.wait()
            processes.ended(proc.pid)
        text = out.decode("utf-8", "replace")
        if proc.returncode and proc.returncode < 0:
            sig = -proc.returncode
            name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
            raise EngineError(f"abc crashed with signal {name} checking property {what}")
        if not _STATUS.search(text):
            last = next((ln.strip() for ln in reversed(text.splitlines()) if ln.strip()), "")
            raise EngineError(f"abc gave no verdict checking property {what} (exit {proc.returncode}"
                              + (f"; last output: {last[:120]!r})" if last else ", printing nothing)"))
        return text


def parse_status(text: str, engine: str = "abc") -> tuple[str, int | None]:
    """(verdict, counterexample frames) from ABC's ``print_status`` line."""
    m = _STATUS.search(text)
    if not m:
        raise EngineError(f"{engine} printed no status line")
    status = int(m.group(1))
    if status == 1:
        return "holds", None
    if status == -1:
        return "unknown", None
    if status != 0:
        raise EngineError(f"{engine} printed an unknown status {status}")
    c = _CEX.search(m.group(3))
    if not c:
        raise EngineError(f"{engine} reported a failure without a counterexample: {m.group(0)!r}")
    return "violated", int(c.group(1)) + 1


def _summary(text: str) -> str:
    """ABC's own one-line conclusion, e.g. 'Property proved.' or '... asserted in frame 3.'"""
    for pat in (r"Property proved\.", r"was asserted in frame \d+", r"Networks are (?:not )?equivalent",
                r"No output failed in \d+ frames", r"Explored all reachable states"):
        m = re.search(pat, text)
        if m:
            return m.group(0)
    return "no conclusion printed"


def find_abc(explicit: str | os.PathLike | None = None, timeout: float | None = None) -> ABC:
    """ABC at `explicit` (a path) or the first of `berkeley-abc` / `abc` on PATH."""
    paths = [Path(explicit)] if explicit else ABC.default_paths()
    problems = []
    for p in paths:
        try:
            return ABC.probe(p, timeout)
        except EngineError as exc:
            problems.append(exc.message)
    raise EngineError("no ABC engine found" + (f" ({problems[0]})" if problems else ""),
                      hint="install the Debian package berkeley-abc, or pass --engine /path/to/abc")


def choose_engine(explicit, method: str, timeout: float | None = None, race: bool = False) -> Engine:
    """The engine for `--engine`/`--method`: ``portfolio`` races the first BDD engine found
    against ABC (engines/portfolio.py); any other explicit engine wins; ABC's own methods
    mean ABC; `ic3` means nuXmv's IC3 when nuXmv is found, else ABC's pdr. `race`
    (`check`'s default, `auto`): the portfolio when 2+ cores and both engines are there
    and `BTM_VERIFY_ENGINE` names no engine order (`portfolio.auto_engine`), else the
    one engine found."""
    from .discovery import ORDER_ENV, find_engine
    if explicit and str(explicit).lower() == "portfolio":
        from .portfolio import Portfolio
        return Portfolio(find_engine(None, timeout=timeout), find_abc(None, timeout))
    if explicit:
        return find_engine(explicit, timeout=timeout)
    if method in ABC_METHODS:
        return find_abc(None, timeout)
    if race and method == "auto" and not os.environ.get(ORDER_ENV):
        from .portfolio import auto_engine
        return auto_engine(timeout)
    engine = find_engine(None, timeout=timeout)
    if method == "ic3" and "ic3" not in engine.capabilities:
        return find_abc(None, timeout)
    return engine
