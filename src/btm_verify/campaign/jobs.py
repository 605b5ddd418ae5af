"""One job of a campaign: check one spec of one model variant, and its cache key.

A :class:`Job` is plain data that travels to a Dask worker: the model text and
the files it includes (CSV tables, never claims) go with it in a
:class:`ModelFiles`, so a worker needs only the package and an engine, not the
client's file system.
"""
from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import BtmError

# `table t(x) -> T from "file.csv"`, `monitor m = never "file.never"`, `import specs "f.spec"`
_INCLUDE = re.compile(r'\b(?:from|never|import\s+[A-Za-z_]\w*)\s+"([^"\n]+)"')


@dataclass(frozen=True)
class ModelFiles:
    """A model file's bytes and the files it includes (CSV tables, never claims,
    spec files), keyed by the path the model names them with. `digest` covers all."""

    name: str                               # the .bt file's name
    data: bytes
    includes: tuple[tuple[str, bytes], ...] = ()

    @property
    def text(self) -> str:
        return self.data.decode("utf-8", "replace")

    def all_text(self) -> str:
        """The model's text and its included files' (spec names are read from it)."""
        return "\n".join(d.decode("utf-8", "replace") for d in [self.data, *(d for _, d in self.includes)])

    @property
    def digest(self) -> str:
        h = hashlib.sha256()
        for name, data in ((self.name, self.data),) + self.includes:
            h.update(f"{name}\0{len(data)}\0".encode())
            h.update(data)
        return h.hexdigest()

    @classmethod
    def read(cls, path: str | Path) -> "ModelFiles":
        """Read a .bt file and every existing file it includes by a quoted path."""
        p = Path(path)
        try:
            data = p.read_bytes()
        except OSError as exc:
            raise BtmError(f"cannot read {p}: {exc.strerror}") from None
        includes = []
        for ref in dict.fromkeys(_INCLUDE.findall(data.decode("utf-8", "replace"))):
            target = p.parent / ref
            if target.is_file():  # a missing file is reported by the worker's load
                includes.append((ref, target.read_bytes()))
        return cls(p.name, data, tuple(includes))

    def write(self, folder: Path) -> Path:
        """Write the model and its includes under `folder` (relative layout kept,
        `../` included); return the model's path there."""
        up = max([_ups(ref) for ref, _ in self.includes] or [0])
        home = folder.joinpath(*["m"] * up) if up else folder
        home.mkdir(parents=True, exist_ok=True)
        for ref, data in self.includes:
            if Path(ref).is_absolute():
                continue  # read from the worker's own file system
            target = home / ref
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        model = home / self.name
        model.write_bytes(self.data)
        return model


def _ups(ref: str) -> int:
    depth = low = 0
    for part in Path(ref).parts[:-1]:
        depth += -1 if part == ".." else (0 if part == "." else 1)
        low = min(low, depth)
    return -low


@dataclass(frozen=True)
class Job:
    """Check `spec` of `model` with the monitors `without` removed.

    `engine`: a name (nusmv, nuxmv) or binary path as the worker sees it, None for
    discovery; `timeout` applies to each engine step (model build, the check).
    """

    index: int
    model: str                 # the model path as the plan resolved it (for display)
    files: ModelFiles
    spec: str
    without: tuple[str, ...] = ()
    encoding: str = "dfa"
    engine: str | None = None
    method: str = "auto"
    bound: int | None = None
    timeout: float | None = None
    translator: str = "builtin"

    @property
    def model_name(self) -> str:
        return Path(self.model).stem

    @property
    def variant(self) -> str:
        """The monitor setting as shown: 'all monitors' or '-collision' ('-a -b')."""
        return " ".join(f"-{m}" for m in self.without) if self.without else "all monitors"

    @property
    def label(self) -> str:
        return f"{self.model_name} {self.spec} [{self.variant}]"

    def dimensions(self) -> dict:
        """The job's coordinates in the matrix (for tables, JSON and JUnit)."""
        return {"model": self.model, "spec": self.spec, "without": list(self.without),
                "encoding": self.encoding, "engine": self.engine or "auto", "method": self.method,
                "bound": self.bound, "timeout": self.timeout}

    def key(self, engine_id: str, package_version: str) -> str:
        """The content address of this job's result: model and included files,
        spec, options and engine identity (name + version). The timeout is not part
        of it (timeouts are never cached)."""
        payload = {
            "files": self.files.digest, "spec": self.spec, "without": sorted(self.without),
            "encoding": self.encoding, "method": self.method, "bound": self.bound,
            "translator": self.translator, "engine": engine_id, "btm_verify": package_version,
        }
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()
