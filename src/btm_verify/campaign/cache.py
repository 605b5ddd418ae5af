"""The content-addressed result cache: one JSON file per job key.

The key (jobs.Job.key) hashes the model text and its included files, the
spec, the options and the engine's name and version, so a rerun finds every
job whose inputs did not change, whatever the file times say. Only verdicts
(holds, violated, unknown) are stored; timeouts and errors are always rerun.
Default folder: ``${XDG_CACHE_HOME:-~/.cache}/btm-verify/campaign``.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from .results import CACHEABLE, JobResult, cacheable


def default_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "btm-verify" / "campaign"


class Cache:
    """Results by key under `root` (`root/ab/abcd….json`); `None` root: no cache."""

    def __init__(self, root: Path | None):
        self.root = Path(root) if root is not None else None

    def _path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> JobResult | None:
        if self.root is None:
            return None
        try:
            data = json.loads(self._path(key).read_text())
        except (OSError, ValueError):
            return None  # missing or damaged: the job runs again
        if data.get("key") != key or data.get("verdict") not in CACHEABLE:
            return None
        return JobResult.from_dict(data)

    def put(self, result: JobResult) -> None:
        """Store `result` if it is a verdict; an unwritable cache is not an error."""
        if self.root is None or not cacheable(result):
            return
        path = self._path(result.key)
        data = result.to_dict()
        data["cached"] = False
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile("w", dir=path.parent, suffix=".tmp", delete=False) as fh:
                json.dump(data, fh)
            os.replace(fh.name, path)
        except OSError:
            pass
