"""Run BehaVerify's own parser on a .tree file and read back its model as JSON.

BehaVerify (PyPI `behaverify` 1.0.0) is an optional dependency and pulls in
onnx, onnxruntime, pandas and matplotlib, so it is not imported into
btm-verify's process: `dump.py` (this package, stdlib + behaverify only) runs
as a subprocess in a Python that has it and prints the parsed, validated
model as JSON. The Python is, in order: $BTM_VERIFY_BEHAVERIFY_PYTHON; this
interpreter if `behaverify` is importable (`pip install 'btm-verify[behaverify]'`);
BehaVerify's private venv ${XDG_CACHE_HOME:-~/.cache}/btm-verify/behaverify-venv
(the one scripts/bench_behaverify.py and the tests create).
"""
from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

from ..errors import BtmError, Location
from .port_hints import older_syntax

DUMP = Path(__file__).with_name("dump.py")
HINT = ("pip install 'btm-verify[behaverify]', or set BTM_VERIFY_BEHAVERIFY_PYTHON to a Python "
        "that has behaverify 1.0.0")


def behaverify_venv() -> Path:
    """BehaVerify's private virtual environment (shared with scripts/bench_behaverify.py)."""
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "btm-verify" / "behaverify-venv"


def behaverify_python() -> str:
    """A Python interpreter that can import behaverify, or a BtmError saying how to get one."""
    given = os.environ.get("BTM_VERIFY_BEHAVERIFY_PYTHON")
    if given:
        return given
    spec = importlib.util.find_spec("behaverify")
    if spec is not None and spec.origin:  # a folder named behaverify on sys.path is no package
        return sys.executable
    venv = behaverify_venv() / "bin" / "python"
    if venv.exists():
        return str(venv)
    raise BtmError("reading a BehaVerify .tree file needs the behaverify package, which is not installed",
                   hint=HINT)


def parse_tree(path) -> dict:
    """BehaVerify's parse of the .tree file at `path`, as dump.py's JSON (a dict)."""
    path = Path(path)
    if not path.is_file():
        raise BtmError(f"{path}: no such file", hint="give the path of a BehaVerify .tree file")
    py = behaverify_python()
    try:  # no time limit: the paper's 10x10 drones take BehaVerify 7 s of CPU, minutes on a busy machine
        r = subprocess.run([py, str(DUMP), str(path)], capture_output=True, text=True)
    except OSError as exc:
        raise BtmError(f"could not run BehaVerify's parser with {py}: {exc.strerror}", hint=HINT) from None
    try:
        data = json.loads(r.stdout)
    except ValueError:
        last = (r.stderr.strip().splitlines() or ["no output"])[-1]
        raise BtmError(f"BehaVerify's parser failed ({py}): {last}", hint=HINT) from None
    if "error" in data:
        old = older_syntax(path.read_text(errors="replace"))
        if old is not None:  # an older BehaVerify's file: point at what to change, not at the symptom
            raise BtmError(f"older BehaVerify syntax, {old.what} (BehaVerify 1.0.0 rejects the model: "
                           f"{data['error']})", Location(str(path), old.line, old.col),
                           f"{old.fix}; docs/migrating-from-behaverify.md, Porting older models")
        at = data.get("_at")
        loc = Location(str(path), at[0], at[1]) if at else Location(str(path), 1, 1)
        raise BtmError(f"BehaVerify rejects the model: {data['error']}", loc,
                       "fix the .tree file; BehaVerify 1.0.0 would reject it too")
    return data
