"""The JSON report of `btm-verify check --json`, and reading it back for `replay`.

    {"generator": "btm-verify", "version": "0.1.0", "model": NAME, "file": PATH,
     "model_sha256": HEX,            # of the model's files: .bt, CSV tables, never claims, spec files
     "spec_files": [PATH, ...],      # spec files the specs came from (imported or `check --specs`)
     "engine": {...}, "without_monitors": [...],
     "results": [{"spec", "kind", "verdict", "method", "seconds", "bound", "message",
                  "trace": TickTrace.to_dict() | null,
                  "assumes": [LEMMA, ...],   # only if it was checked assuming proved lemmas
                  "assumed": BOOL}, ...]}    # only on a lemma's row (kind "lemma"): proved and assumed

`load_report` accepts that, or a single trace (`{"format": "btm-verify/tick-trace/1", ...}`),
and checks its shape field by field: anything else is a one-line `BtmError`
naming the file and the field, never a traceback.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import BtmError, Location
from .ticktrace import FORMAT, MonitorUse, NodeRun, Tick, TickTrace, Write

_HINT = "give the JSON file written by `check --json`"


def model_digest(model) -> str:
    """sha256 over the bytes of every file the model was read from, in load order."""
    from ..outputs import model_inputs

    h = hashlib.sha256()
    for f in model_inputs(model):
        try:
            h.update(Path(f).read_bytes())
        except OSError:
            h.update(b"<unreadable>")
        h.update(b"\0")
    return h.hexdigest()


def report_dict(result, file: str) -> dict:
    """The report of an `api.check` result (`file`: the model path as the user gave it)."""
    from .. import __version__

    model, engine = result.model, result.engine
    return {
        "generator": "btm-verify",
        "version": __version__,
        "model": model.name,
        "file": str(file),
        "model_sha256": model_digest(model),
        "spec_files": model.spec_files(),
        "engine": {"name": engine.name, "version": engine.version, "path": str(engine.path)},
        "without_monitors": list(result.lowered.without_monitors),
        "results": [
            {
                "spec": r.result.name, "kind": r.result.kind, "verdict": r.result.verdict,
                "method": r.result.method, "seconds": r.result.seconds, "bound": r.result.bound,
                "message": r.result.message,
                "trace": r.trace.to_dict() if r.trace is not None else None,
                **_lemma_keys(r),
            }
            for r in result.reports
        ],
    }


def _lemma_keys(r) -> dict:
    """`assumes`: the proved lemmas a spec was checked under (when any); `assumed`: on
    a lemma's row, whether it was proved and so assumed by the specs after it."""
    keys = {"assumes": list(r.assumes)} if getattr(r, "assumes", ()) else {}
    if r.result.kind == "lemma":
        keys["assumed"] = bool(getattr(r, "assumed", False))
    return keys


def report_text(result, file: str) -> str:
    return json.dumps(report_dict(result, file), indent=2, default=str)


@dataclass
class Report:
    path: str
    traces: list           # [TickTrace]
    model_sha256: str | None
    spec_files: list = field(default_factory=list)  # to load the model with, as `check` did


def load_report(path: str) -> Report:
    """The tick traces in a report (or a single saved trace), shape-checked."""
    try:
        return _load_report(path)
    except RecursionError:
        raise BtmError(f"{path}: JSON nested too deeply to be a report", hint=_HINT) from None


def _load_report(path: str) -> Report:
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise BtmError(f"cannot read {path}: {exc.strerror}", hint=_HINT) from None
    try:
        data = json.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError as exc:
        raise BtmError(f"{path}: not UTF-8 text (byte {exc.start})", hint=_HINT) from None
    except json.JSONDecodeError as exc:
        raise BtmError(f"not JSON: {exc.msg}", Location(path, exc.lineno, exc.colno)) from None
    if not isinstance(data, dict):
        raise BtmError(f"{path}: not a btm-verify report (a JSON {_kind(data)}, not an object)", hint=_HINT)
    if data.get("format") == FORMAT:
        return Report(path, [_trace(data, path, "the trace")], None)
    results = data.get("results")
    if not isinstance(results, list):
        raise BtmError(f"{path}: not a btm-verify report (no \"results\" list)", hint=_HINT)
    traces = []
    for i, r in enumerate(results):
        where = f"results[{i}]"
        if not isinstance(r, dict):
            raise BtmError(f"{path}: {where} is a {_kind(r)}, not an object", hint=_HINT)
        if r.get("trace") is not None:
            traces.append(_trace(r["trace"], path, f"{where}.trace"))
    digest = data.get("model_sha256")
    files = data.get("spec_files")
    files = [f for f in files if isinstance(f, str)] if isinstance(files, list) else []
    return Report(path, traces, digest if isinstance(digest, str) else None, files)


def _kind(v) -> str:
    return {dict: "object", list: "list", str: "string", bool: "boolean", type(None): "null",
            float: "fractional number"}.get(type(v), "number")


_SCALAR = (int, str, bool)
MAX_DEPTH = 4096  # deeper than any tree the checker accepts


class _Shape:
    """Field-by-field checks of one JSON object, with the path of the field in errors."""

    def __init__(self, data, file: str, where: str):
        if not isinstance(data, dict):
            raise BtmError(f"{file}: {where} is a {_kind(data)}, not an object", hint=_HINT)
        self.data, self.file, self.where = data, file, where

    def get(self, key, types, default=...):
        if key not in self.data:
            if default is ...:
                raise BtmError(f"{self.file}: {self.where} has no \"{key}\"", hint=_HINT)
            return default
        v = self.data[key]
        ok = isinstance(v, types) and not (isinstance(v, bool) and int in _tuple(types) and bool not in _tuple(types))
        if not ok:
            raise BtmError(f"{self.file}: {self.where}.{key} is a {_kind(v)}, which is not allowed here", hint=_HINT)
        return v

    def mapping(self, key, default=...):
        v = self.get(key, dict, default)
        for name, value in v.items():
            if not isinstance(value, _SCALAR) and not _scalar_list(value):
                raise BtmError(f"{self.file}: {self.where}.{key}.{name} is a {_kind(value)}, not a value",
                               hint=_HINT)
        return v

    def objects(self, key):
        return [_Shape(x, self.file, f"{self.where}.{key}[{i}]") for i, x in enumerate(self.get(key, list))]


def _tuple(t):
    return t if isinstance(t, tuple) else (t,)


def _scalar_list(v) -> bool:
    return isinstance(v, list) and all(isinstance(x, _SCALAR) or _scalar_list(x) for x in v)


def _value(s: _Shape, key):
    v = s.get(key, (int, str, bool, list, type(None)))
    if isinstance(v, list) and not _scalar_list(v):
        raise BtmError(f"{s.file}: {s.where}.{key} is not a value", hint=_HINT)
    return v


def _trace(data, file: str, where: str) -> TickTrace:
    s = _Shape(data, file, where)
    ticks = [_tick(t) for t in s.objects("ticks")]
    loop = s.get("loop_start", (int, type(None)), None)
    if loop is not None and not 0 <= loop < max(len(ticks), 1):
        raise BtmError(f"{file}: {where}.loop_start {loop} is not a tick of the trace", hint=_HINT)
    return TickTrace(
        model=s.get("model", str), file=s.get("file", str), spec=s.get("spec", str),
        kind=s.get("kind", str), verdict=s.get("verdict", str), ticks=ticks,
        final_state=s.mapping("final_state"), final_choices=s.mapping("final_choices", {}),
        loop_start=loop, without_monitors=_strings(s, "without_monitors"),
        derived=_strings(s, "derived"), confirmed=s.get("confirmed", (bool, type(None)), None),
        note=s.get("note", str, ""),
    )


def _strings(s: _Shape, key) -> list:
    v = s.get(key, list, [])
    if not all(isinstance(x, str) for x in v):
        raise BtmError(f"{s.file}: {s.where}.{key} must be a list of names", hint=_HINT)
    return v


def _depth(n: _Shape) -> int:
    depth = n.get("depth", int)
    if not 0 <= depth <= MAX_DEPTH:
        raise BtmError(f"{n.file}: {n.where}.depth {depth} is not a tree depth (0..{MAX_DEPTH})", hint=_HINT)
    return depth


def _tick(t: _Shape) -> Tick:
    return Tick(
        index=t.get("index", int), state=t.mapping("state"), choices=t.mapping("choices"),
        ticked=t.get("ticked", bool, True),
        nodes=[NodeRun(id=n.get("id", str), name=n.get("name", str), kind=n.get("kind", str),
                       depth=_depth(n), status=n.get("status", str), run=n.get("run", str, ""))
               for n in t.objects("nodes")],
        writes=[Write(var=w.get("var", str), old=_value(w, "old"), new=_value(w, "new"),
                      node=w.get("node", (str, type(None))), stmt=w.get("stmt", str),
                      order=w.get("order", int, 0), run=w.get("run", str, "")) for w in t.objects("writes")],
        monitors=[MonitorUse(monitor=m.get("monitor", str), mode=m.get("mode", str),
                             node=m.get("node", (str, type(None))), stmt=m.get("stmt", str),
                             before=_value(m, "before"), after=_value(m, "after"),
                             verdict=m.get("verdict", str), order=m.get("order", int, 0))
                  for m in t.objects("monitors")],
    )
