"""External LTL → Büchi translators: LTL2BA (`ltl2ba -f`) and Spin (`spin -f`).

Each is run as a subprocess on the formula in its own syntax and its never
claim is read back with never_claim.parse_never_claim. LTL2BA is not packaged
anywhere we can install from; it is used when the user has it on PATH or
names it with `path`. Debian's Spin has no X operator: formulas with X are
refused with a clear error before Spin runs.
"""
from __future__ import annotations

import shutil
import subprocess

from ..errors import BtmError, EngineError
from .buchi import Buchi
from .formula import Formula, UnOp
from .never_claim import parse_never_claim
from .syntax import to_ltl2ba, to_spin

TRANSLATORS = ("builtin", "ltl2ba", "spin")


def _has_next(f: Formula) -> bool:
    if isinstance(f, UnOp) and f.op == "X":
        return True
    return any(_has_next(c) for c in f.children())


def find_translator(name: str, path: str | None = None) -> str:
    """The executable for `name` ('ltl2ba' or 'spin'), or BtmError saying how to get it."""
    exe = path or shutil.which(name)
    if not exe or not shutil.which(exe):
        hints = {"ltl2ba": "install LTL2BA and put it on PATH, or pass --translator-path; "
                           "or use --translator builtin",
                 "spin": "install Spin (Debian package 'spin'), or use --translator builtin"}
        raise BtmError(f"translator {name!r} not found" + (f" at {path}" if path else ""),
                       hint=hints.get(name))
    return exe


def _atoms_of(formula: Formula, atoms):
    from .translate import _atom_order
    return _atom_order(formula, atoms)


def run_ltl2ba(formula: Formula, path: str | None = None, atoms=None, timeout: float = 60) -> Buchi:
    exe = find_translator("ltl2ba", path)
    return _run([exe, "-f", to_ltl2ba(formula)], formula, atoms, timeout, "ltl2ba")


def run_spin(formula: Formula, path: str | None = None, atoms=None, timeout: float = 60) -> Buchi:
    if _has_next(formula):
        raise BtmError("spin -f cannot translate formulas with X (next)",
                       hint="use --translator builtin (or ltl2ba)")
    exe = find_translator("spin", path)
    return _run([exe, "-f", to_spin(formula)], formula, atoms, timeout, "spin")


def _run(cmd, formula, atoms, timeout, name) -> Buchi:
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise EngineError(f"{name} did not finish within {timeout:g} s") from None
    except OSError as exc:
        raise EngineError(f"cannot run {name}: {exc}") from None
    out = proc.stdout
    start = out.find("never")
    if proc.returncode != 0 or start < 0:
        msg = (proc.stderr.strip() or out.strip() or f"exit code {proc.returncode}").splitlines()[0]
        raise EngineError(f"{name} failed on {to_ltl2ba(formula)!r}: {msg}")
    return parse_never_claim(out[start:], atoms=_atoms_of(formula, atoms), file=f"<{name} output>")


def translate_with(formula: Formula, translator: str = "builtin", path: str | None = None,
                   atoms=None) -> Buchi:
    """Formula → Büchi automaton with the chosen translator."""
    if translator == "builtin":
        from .translate import translate
        return translate(formula, atoms=atoms)
    if translator == "ltl2ba":
        return run_ltl2ba(formula, path, atoms)
    if translator == "spin":
        return run_spin(formula, path, atoms)
    raise BtmError(f"unknown translator {translator!r}", hint="builtin, ltl2ba or spin")
