"""The shared base of the engine proxies (one subclass per model checker).

In the style of Amaranth's toolchain proxies: an :class:`Engine` subclass knows
its binary names, its banner, its prompt and which shell command implements
which method. Everything that differs between NuSMV and nuXmv lives in the
subclasses (nusmv.py, nuxmv.py); the runners (batch.py, interactive.py) only
ask the engine object for command lines.
"""
from __future__ import annotations

import copy
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Callable, ClassVar, Iterable, Sequence

from ..errors import BtmError, EngineError
from . import processes
from .results import KINDS, METHODS, Property, PropertyResult
from .timeouts import (  # noqa: F401  (re-exported: abc.py and the commands use them from here)
    DEFAULT_TIMEOUT,
    START_TIMEOUT,
    TIMEOUT_ENV,
    default_timeout,
    parse_timeout,
    resolve_timeout,
    start_timeout,
    timeout_arg,
    timeout_help,
)

#: default BMC bound (NuSMV's own `bmc_length` default)
DEFAULT_BOUND = 10

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_$#\-]*$")

Progress = Callable[[PropertyResult], None]


class Engine:
    """A model checker binary with its version and probed capabilities.

    Subclasses set `name`, `binary_names`, `banner_word`, `prompt` and may
    override the command builders. Capabilities are a subset of
    {'bdd', 'bmc', 'ic3', 'msat', 'ltl_ic3'} found by running `help`.
    """

    name: ClassVar[str] = "?"
    binary_names: ClassVar[tuple[str, ...]] = ()
    banner_word: ClassVar[str] = "?"   # "This is <banner_word> 2.5.4"
    prompt: ClassVar[str] = "? > "
    #: env var holding an explicit path of this engine's binary (nuXmv: NUXMV)
    path_env: ClassVar[str | None] = None

    def __init__(self, path: Path, version: str, capabilities: frozenset[str],
                 commands: frozenset[str] = frozenset()):
        self.path = Path(path)
        self.version = version
        self.capabilities = capabilities
        self.commands = commands

    def __repr__(self) -> str:
        caps = ",".join(sorted(self.capabilities))
        return f"<{type(self).__name__} {self.version} at {self.path} [{caps}]>"

    # --- discovery ----------------------------------------------------------------------------

    @classmethod
    def default_paths(cls) -> list[Path]:
        """Where to look when no explicit path is given, in order (existing files only)."""
        out: list[Path] = []
        if cls.path_env and os.environ.get(cls.path_env):
            out.append(Path(os.environ[cls.path_env]).expanduser())
        for b in cls.binary_names:
            found = shutil.which(b)
            if found:
                out.append(Path(found))
        return out

    @classmethod
    def probe(cls, path: Path, timeout: float | None = None) -> "Engine":
        """Run the binary once (`help`, `quit`) to read its banner and command list
        (at most `start_timeout(timeout)` seconds)."""
        banner, commands = probe_binary(str(Path(path).resolve()), start_timeout(timeout))
        engine = cls.from_banner(path, banner, commands)
        if engine is None:
            raise EngineError(f"{path} does not look like {cls.banner_word} (no banner)")
        return engine

    @classmethod
    def from_banner(cls, path, banner: str, commands: frozenset[str]) -> "Engine | None":
        """This engine, if `banner` (what the probe printed) names it; else None."""
        m = re.search(rf"This is {re.escape(cls.banner_word)} (\S+)", banner)
        if not m:
            return None
        return cls(Path(path), m.group(1), cls.capabilities_from(commands), commands)

    @classmethod
    def capabilities_from(cls, commands: Iterable[str]) -> frozenset[str]:
        c = set(commands)
        caps = set()
        if {"go", "check_invar", "check_ltlspec", "check_ctlspec"} <= c:
            caps.add("bdd")
        if {"go_bmc", "check_ltlspec_bmc", "check_invar_bmc"} <= c:
            caps.add("bmc")
        if "check_invar_ic3" in c:
            caps.add("ic3")
        if "check_ltlspec_ic3" in c:
            caps.add("ltl_ic3")
        if "go_msat" in c:
            caps.add("msat")
        return frozenset(caps)

    # --- methods and commands -----------------------------------------------------------------

    def resolve_method(self, method: str, kind: str) -> str:
        """The concrete method ('bdd' | 'bmc' | 'ic3') used for a property of `kind`."""
        if method not in METHODS:
            raise BtmError(f"unknown method {method!r}", hint=f"use one of {', '.join(METHODS)}")
        if kind not in KINDS:
            raise BtmError(f"unknown property kind {kind!r}")
        if method == "auto":
            return self.auto_method(kind)
        if method == "bdd":
            self._need("bdd")
            return "bdd"
        if kind == "ctl":
            raise BtmError(f"method {method} cannot check CTL properties", hint="use --method bdd or auto")
        if method == "bmc":
            self._need("bmc")
            return "bmc"
        # ic3
        self._need("ltl_ic3" if kind == "ltl" else "ic3", method="ic3")
        return "ic3"

    def auto_method(self, kind: str) -> str:
        return "bdd"

    def _need(self, cap: str, method: str | None = None) -> None:
        if cap not in self.capabilities:
            raise BtmError(f"{self.name} {self.version} at {self.path} cannot use method "
                           f"{method or cap}", hint="see `btm-verify engine status`")

    def build_commands(self, methods: Iterable[str]) -> list[str]:
        """Commands that build what the given methods need, once per session."""
        ms = set(methods)
        cmds: list[str] = []
        if "bdd" in ms or not ms:
            cmds.append("go")
        if ms & {"bmc", "ic3"}:
            cmds.append("go_bmc")  # after `go` it only adds the boolean model
        return cmds

    def fixpoint_commands(self, plan, smv: Path | None = None) -> list[str]:
        """Commands before `go` for a batch `plan` ([(property, method, bound)]) on the model
        `smv`; none by default (NuSMV: engines/nusmv.py)."""
        return []

    def check_command(self, prop: Property, method: str, bound: int | None) -> str:
        """The shell command that checks one property by name."""
        name = self.quote_name(prop.name)
        if method == "bdd":
            return {"invariant": f"check_invar -P {name}",
                    "ltl": f"check_ltlspec -P {name}",
                    "ctl": f"check_ctlspec -P {name}"}[prop.kind]
        k = DEFAULT_BOUND if bound is None else int(bound)
        if method == "bmc":
            if prop.kind == "invariant":
                # een-sorensson: a real counterexample of minimal length, or a proof by
                # k-induction; "classic" gives 1-step induction "cannot prove" traces
                return f"check_invar_bmc -a een-sorensson -k {k} -P {name}"
            return f"check_ltlspec_bmc -k {k} -P {name}"
        return self.ic3_command(prop, name, bound)

    def ic3_command(self, prop: Property, name: str, bound: int | None) -> str:
        raise BtmError(f"{self.name} has no IC3 engine")

    @staticmethod
    def quote_name(name: str) -> str:
        if not _IDENT.match(name):
            raise BtmError(f"property name {name!r} is not an SMV identifier")
        return name

    def effective_bound(self, method: str, bound: int | None) -> int | None:
        if method == "bmc":
            return DEFAULT_BOUND if bound is None else int(bound)
        if method == "ic3":
            return None if bound is None else int(bound)
        return None

    # --- running ------------------------------------------------------------------------------

    @staticmethod
    def order_argv(smv: Path) -> list[str]:
        """``-i model.ord`` when a variable order file sits next to the model (btm-verify
        writes one for models with comparator groups, smv/order.py), else nothing."""
        order = Path(smv).with_suffix(".ord")
        return ["-i", str(order)] if order.is_file() else []

    def batch_argv(self, script: Path, smv: Path) -> list[str]:
        return [str(self.path), *self.order_argv(smv), "-source", str(script), str(smv)]

    def interactive_argv(self, smv: Path) -> list[str]:
        return [str(self.path), *self.order_argv(smv), "-int", str(smv)]

    def check(self, smv_path, properties: Sequence[Property], method: str = "auto",
              bound: int | None = None, timeout: float | None = None,
              interactive: bool = False, on_progress: Progress | None = None,
              memory_limit: int | None = None) -> list[PropertyResult]:
        """Check `properties` (named in the .smv) and return one result per property, in order.

        `timeout` (seconds, positive and finite) applies to each step separately: the
        model build and every single check; None means `default_timeout()` (one hour,
        or `$BTM_VERIFY_TIMEOUT`). The engine's start-up gets at most START_TIMEOUT of
        it. `memory_limit` (MiB) caps the engine's address space. On a timeout, crash
        or unreadable output an :class:`EngineError` is raised whose `partial` holds
        the results so far.
        """
        timeout = resolve_timeout(timeout)
        props = [p if isinstance(p, Property) else Property(*p) for p in properties]
        # NuSMV never re-checks a property whose status it knows (it prints nothing):
        # check each name once and repeat its result for duplicates
        unique = list(dict.fromkeys(props))
        if len({p.name for p in unique}) != len(unique):
            raise BtmError("the same property name is given with two different kinds")
        if interactive:
            from .interactive import run_interactive
            got = run_interactive(self, Path(smv_path), unique, method, bound, timeout,
                                  on_progress, memory_limit)
        else:
            from .batch import run_batch
            got = run_batch(self, Path(smv_path), unique, method, bound, timeout, on_progress,
                            memory_limit)
        by_name = {r.name: r for r in got}
        out, seen = [], set()
        for p in props:
            out.append(copy.copy(by_name[p.name]) if p.name in seen else by_name[p.name])
            seen.add(p.name)
        return out

    def session(self, smv_path, method: str = "auto", kinds: Iterable[str] = KINDS,
                timeout: float | None = None, memory_limit: int | None = None):
        """An interactive session (context manager) that builds the model once."""
        from .interactive import InteractiveSession
        timeout = resolve_timeout(timeout)
        methods, refused = set(), None
        for k in kinds:
            try:
                methods.add(self.resolve_method(method, k))
            except BtmError as exc:  # e.g. bmc for CTL: only checks of other kinds then
                refused = exc
        if not methods:
            raise refused
        return InteractiveSession(self, Path(smv_path), methods, timeout=timeout, method=method,
                                  memory_limit=memory_limit)


_probes: dict[tuple[str, float], tuple[str, frozenset[str]]] = {}  # (path, mtime) -> probe


def _run_probe(path: str, timeout: float) -> tuple[str, frozenset[str]]:
    env = dict(os.environ, TERM="dumb")
    with processes.starting():
        try:
            proc = subprocess.Popen([path, "-int"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, env=env, start_new_session=True)
        except OSError as exc:
            raise EngineError(f"cannot run {path}: {exc.strerror}") from None
        processes.started(proc.pid, "probe")
    try:
        out, err = proc.communicate(b"help\nquit\n", timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        said = (exc.stdout or b"").decode("utf-8", "replace")
        raise EngineError(probe_timeout_message(path, said, timeout)) from None
    finally:
        processes.kill_group(proc.pid)  # a wrapper script's children too
        proc.wait()
        processes.ended(proc.pid)
    stdout = out.decode("utf-8", "replace")
    text = stdout + "\n" + err.decode("utf-8", "replace")
    commands = set()
    for line in stdout.splitlines():
        line = re.sub(r"^\s*\S+ > ", "", line)  # the prompt glued to the first line
        for word in line.split():
            if re.match(r"^[a-z][a-z0-9_]*$", word):
                commands.add(word)
    return text, frozenset(commands)


def probe_timeout_message(path: str, said: str, timeout: float) -> str:
    """The probe did not finish: say so, and what the binary printed before it hung."""
    m = re.search(r"This is (\S+) (\S+)", said)
    printed = (f"it printed a {m.group(1)} {m.group(2)} banner and then hung" if m else
               "it printed nothing" if not said.strip() else "it printed no banner")
    return f"{path} did not answer `help` within {timeout:g} s ({printed}); probe killed"


def probe_binary(path: str, timeout: float) -> tuple[str, frozenset[str]]:
    """(everything the binary printed, the words of its `help`), cached per binary."""
    try:
        mtime = os.stat(path).st_mtime
    except OSError as exc:
        raise EngineError(f"cannot run {path}: {exc.strerror}") from None
    key = (path, mtime)
    if key not in _probes:  # failures are not kept: the next call probes again
        _probes[key] = _run_probe(path, timeout)
    return _probes[key]
