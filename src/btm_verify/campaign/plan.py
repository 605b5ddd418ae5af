"""A campaign plan (PLAN.toml) and its expansion into jobs.

A plan names models (globs relative to the plan file), specs, monitor
removals, encodings, engines, methods and timeouts; every combination is one
:class:`~btm_verify.campaign.jobs.Job`::

    models = ["../models/drone_*_dense.bt", "../models/drone_*_sparse.bt"]
    specs = ["safety", "liveness"]      # or "all" (every spec of each model)
    without_monitor = ["none", "each"]  # none: keep all; each: one run per monitor
                                        # removed; a list: remove those together
    encodings = ["dfa"]                 # dfa | subset
    engines = ["nusmv"]                 # what `check --engine` takes: nusmv, nuxmv, abc,
                                        # portfolio, or a binary path
    methods = ["auto"]                  # what `check --method` takes: auto | bdd | bmc | ic3
                                        # | ABC's pdr, int, bmc3, dprove, kind
    timeout = 600                       # seconds per engine step of a job
    bound = 20                          # BMC bound (optional)

    [spec.safety]                       # per-spec overrides of engines/methods/
    engines = ["abc"]                   # timeout/bound: the best engine per spec
    [spec.liveness]
    engines = ["portfolio"]
    timeout = 1800

Several products in one plan: each `[[matrix]]` table is one, with the
top-level keys as its defaults. Errors in a plan are one line
`PLAN:line:col: error: …` (the line of the TOML error, or of the key at fault),
exit 2.
"""
from __future__ import annotations

import glob
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..engines.abc import ABC_METHODS
from ..engines.results import METHODS as ENGINE_METHODS
from ..errors import BtmError, Location
from .jobs import Job, ModelFiles

ENCODINGS = ("dfa", "subset")
METHODS = ENGINE_METHODS + ABC_METHODS  # what `check --method` takes
TRANSLATORS = ("builtin", "ltl2ba", "spin")
LIST_KEYS = ("models", "specs", "without_monitor", "encodings", "engines", "methods")
OVERRIDE_KEYS = ("engines", "methods", "timeout", "bound")
KNOWN_KEYS = set(LIST_KEYS) | {"name", "description", "timeout", "bound", "translator", "spec"}


@dataclass
class Settings:
    """How one spec is checked: engines × methods, with a timeout and a BMC bound."""

    engines: list  # engine names or paths; None: discovery (BTM_VERIFY_ENGINE order)
    methods: list
    timeout: float | None = None
    bound: int | None = None


@dataclass
class Part:
    """One product of the plan; `models` are resolved paths, the rest as written."""

    models: list[Path]
    specs: list[str] | None  # None: every spec of each model
    without: list            # 'none' | 'each' | 'all' | tuple of monitor names
    encodings: list[str]
    settings: Settings
    overrides: dict = field(default_factory=dict)  # spec name -> Settings
    translator: str = "builtin"

    def settings_for(self, spec: str) -> Settings:
        return self.overrides.get(spec, self.settings)


@dataclass
class Plan:
    """A parsed plan: its jobs are those of each part, in order."""

    file: str
    name: str
    parts: list[Part]


def load_plan(path: str | Path) -> Plan:
    """Read and check PLAN.toml; model globs are resolved against its folder."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BtmError(f"no such plan file: {p}", hint="check the path") from None
    except OSError as exc:
        raise BtmError(f"cannot read {p}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise BtmError(f"{p} is not UTF-8 text", Location(str(p), 1, 1)) from None
    except tomllib.TOMLDecodeError as exc:
        line, col = _toml_position(str(exc))
        raise BtmError(f"not valid TOML: {str(exc).split(' (at')[0]}", Location(str(p), line, col),
                       "see docs/campaigns.md for the plan format") from None
    return plan_from_dict(data, str(p), p.parent)


def plan_from_dict(data: dict, file: str, base: Path) -> Plan:
    """A plan from parsed TOML (`base`: the folder model globs are relative to).

    Without `[[matrix]]` tables the top level is the one part; with them, each
    `[[matrix]]` is a part and the top-level keys are their defaults (also the
    top-level `[spec.NAME]` tables: a part's `[matrix.spec.NAME]` replaces one)."""
    unknown = sorted(set(data) - KNOWN_KEYS - {"matrix"})
    if unknown:
        raise _bad(file, f"unknown key {unknown[0]!r}", "known keys: " + ", ".join(sorted(KNOWN_KEYS | {"matrix"})),
                   key=unknown[0])
    top = {k: v for k, v in data.items() if k not in ("name", "description", "matrix")}
    tables = data.get("matrix", [None])
    if not isinstance(tables, list) or not tables:
        raise _bad(file, "matrix must be an array of tables: [[matrix]]")
    parts = []
    for i, table in enumerate(tables, start=1):
        where = "" if table is None else f"[[matrix]] {i}: "
        if table is not None:
            if not isinstance(table, dict):
                raise _bad(file, "matrix must be an array of tables: [[matrix]]")
            bad = sorted(set(table) - KNOWN_KEYS)
            if bad:
                raise _bad(file, f"{where}unknown key {bad[0]!r}", key=bad[0])
        merged = {**top, **(table or {})}
        if table is not None and isinstance(top.get("spec"), dict) and isinstance(table.get("spec"), dict):
            merged["spec"] = {**top["spec"], **table["spec"]}  # [spec.X] of the top level stay defaults
        parts.append(_part(file, base, merged, where))
    return Plan(file, str(data.get("name") or Path(file).stem), parts)


def _part(file, base: Path, data: dict, where: str) -> Part:
    models = _resolve_models(file, base, _strings(file, data, "models", required=True, where=where), where)
    specs = data.get("specs", "all")
    specs = None if specs == "all" else _strings(file, data, "specs", where=where)
    without = [_removal(file, w, where) for w in _as_list(data.get("without_monitor", ["none"]))]
    encodings = _choices(file, data, "encodings", ENCODINGS, ["dfa"], where)
    translator = data.get("translator", "builtin")
    if translator not in TRANSLATORS:
        raise _bad(file, f"{where}translator {translator!r} is not one of {', '.join(TRANSLATORS)}")
    settings = _settings(file, data, Settings([None], ["auto"]), where)
    overrides = {}
    for spec_name, table in (data.get("spec") or {}).items():
        if not isinstance(table, dict):
            raise _bad(file, f"{where}[spec.{spec_name}] must be a table")
        bad = sorted(set(table) - set(OVERRIDE_KEYS))
        if bad:
            raise _bad(file, f"{where}[spec.{spec_name}]: unknown key {bad[0]!r}",
                       "a spec table may set " + ", ".join(OVERRIDE_KEYS), key=bad[0])
        overrides[spec_name] = _settings(file, table, settings, f"{where}[spec.{spec_name}] ")
    return Part(models, specs, without, encodings, settings, overrides, translator)


def expand(plan: Plan, read=None) -> list[Job]:
    """Every job of the plan, in order: part, model, monitor removal, spec, encoding,
    engine, method."""
    read = read or ModelFiles.read
    jobs: list[Job] = []
    for part in plan.parts:
        for model_path in part.models:
            files = read(model_path)
            decl = declarations(files.all_text())
            specs = decl["spec"] if part.specs is None else part.specs
            if not specs:
                raise BtmError("the model has no spec", Location(str(model_path), 1, 1),
                               "add e.g. `spec safe = invariant …`")
            for without in _removals(part.without, decl["monitor"], model_path):
                for spec in specs:
                    s = part.settings_for(spec)
                    for encoding in part.encodings:
                        for engine in s.engines:
                            for method in s.methods:
                                jobs.append(Job(
                                    index=len(jobs), model=str(model_path), files=files, spec=spec,
                                    without=without, encoding=encoding, engine=engine,
                                    method=method, bound=s.bound, timeout=s.timeout,
                                    translator=part.translator))
    return jobs


_DECL = re.compile(r"^[ \t]*(spec|monitor)[ \t]+([A-Za-z_][A-Za-z0-9_]*)[ \t]*=", re.M)


def declarations(text: str) -> dict:
    """The spec and monitor names declared in `text` (a model and the spec files it
    imports), in order, read from the top-level `spec NAME =` / `monitor NAME =`
    lines: a quick scan, as loading a big model takes seconds; the worker loads
    the model fully and reports a name that is not there."""
    out = {"spec": [], "monitor": []}
    for kind, name in _DECL.findall(text):
        if name not in out[kind]:
            out[kind].append(name)
    return out


def _removals(settings: list, monitors: list, model_path) -> list[tuple]:
    out: list[tuple] = []
    for w in settings:
        if w == "none":
            cand = [()]
        elif w == "each":
            cand = [(m,) for m in monitors]
        elif w == "all":
            cand = [tuple(monitors)] if monitors else []
        else:
            cand = [w]
        out += [c for c in cand if c not in out]
    if not out:
        raise BtmError(f"{model_path}: the model has no monitor to remove",
                       hint="use without_monitor = [\"none\"] for models without monitors")
    return out


def _settings(file, data, default: Settings, where: str) -> Settings:
    engines = _strings(file, data, "engines", where=where) or default.engines
    methods = _choices(file, data, "methods", METHODS, default.methods, where)
    timeout = data.get("timeout", default.timeout)
    if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or timeout <= 0):
        raise _bad(file, f"{where}timeout must be a positive number of seconds, not {timeout!r}")
    bound = data.get("bound", default.bound)
    if bound is not None and (isinstance(bound, bool) or not isinstance(bound, int) or bound < 0):
        raise _bad(file, f"{where}bound must be a non-negative integer, not {bound!r}")
    return Settings(list(engines), list(methods), timeout, bound)


def _resolve_models(file, base: Path, patterns: list[str], where: str = "") -> list[Path]:
    found: list[Path] = []
    for pat in patterns:
        full = pat if Path(pat).is_absolute() else str(base / pat)
        hits = sorted((Path(h) for h in glob.glob(full, recursive=True)), key=_natural)
        if not hits:
            raise _bad(file, f"{where}models: {pat!r} matches no file", f"globs are relative to {base}")
        found += [h for h in hits if h not in found]
    return found


def _natural(path: Path):
    """Sort key: drone_9x9 before drone_10x10."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(path))]


def _removal(file, w, where=""):
    if isinstance(w, str) and w in ("none", "each", "all"):
        return w
    if isinstance(w, list) and w and all(isinstance(x, str) for x in w):
        return tuple(dict.fromkeys(w))
    raise _bad(file, f"{where}without_monitor: {w!r} is not \"none\", \"each\", \"all\" or a list of monitor names")


def _as_list(v):
    return v if isinstance(v, list) else [v]


def _strings(file, data, key, required=False, where="") -> list[str]:
    if key not in data:
        if required:
            raise _bad(file, f"{where}the plan needs {key!r}", "e.g. models = [\"models/*.bt\"]")
        return []
    v = _as_list(data[key])
    if not v or not all(isinstance(x, str) and x for x in v):
        raise _bad(file, f"{where}{key} must be a string or a list of strings")
    return list(dict.fromkeys(v))


def _choices(file, data, key, allowed, default, where=""):
    if key not in data:
        return default
    v = _strings(file, data, key, where=where)
    bad = [x for x in v if x not in allowed]
    if bad:
        raise _bad(file, f"{where}{key}: {bad[0]!r} is not one of {', '.join(allowed)}")
    return v


def _bad(file, message, hint=None, key=None) -> BtmError:
    """A plan error located at the line of `key` (default: the first word of the message)."""
    key = re.match(r"([A-Za-z_]+)", key) if key else \
        re.match(r"(?:\[\[matrix\]\] \d+: )?(?:\[spec\.)?([A-Za-z_]+)", message)
    line = 1
    if key:
        try:
            text = Path(file).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            text = ""
        word = re.escape(key.group(1))
        m = re.search(rf"^[ \t]*(?:{word}[ \t]*=|\[spec\.{word}\])", text, re.M)
        if m:
            line = text.count("\n", 0, m.start()) + 1
    return BtmError(message, Location(file, line, 1), hint)


def _toml_position(message: str) -> tuple[int, int]:
    m = re.search(r"at line (\d+), column (\d+)", message)
    return (int(m.group(1)), int(m.group(2))) if m else (1, 1)
