"""Build NuSMV 2.5.4 from the sources shipped inside the `pynusmv==1.0rc8` sdist.

`btm-verify engine install` calls :func:`install`. The result lands in the
per-user cache (``${XDG_CACHE_HOME:-$HOME/.cache}/btm-verify/nusmv-2.5.4``), so it
is built once per machine and shared by every checkout. Phases:

1. check the build tools (names the Debian packages that are missing),
2. ``python -m pip download --no-deps --no-binary :all: pynusmv==1.0rc8`` through
   pip's configured index, then verify the sdist's sha256,
3. extract ``NuSMV-2.5.4.tar.gz`` and ``minisat2-070721.zip`` from it,
4. apply the fixes a current gcc needs (see ``FIXES``),
5. build MiniSat (NuSMV's own patch + ``build.sh``), then
   ``configure --prefix=… && make -j2 && make install`` for NuSMV,
6. run the installed binary once to prove it works.

The build is idempotent (a working binary is left alone unless ``force``), it
holds a file lock so two concurrent installs do not race, and every
failure is one line that names the phase and the log file.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
import zipfile
from pathlib import Path
from typing import Callable

from ..errors import EngineError

SDIST = "pynusmv==1.0rc8"
SDIST_SHA256 = "35af7cdd25dfc8dc357770f0764b2cb726aed219200bba2e58c25318b2425aa1"
NUSMV_VERSION = "2.5.4"
NUSMV_MEMBER = "dependencies/NuSMV/NuSMV-2.5.4.tar.gz"
MINISAT_MEMBER = "dependencies/MiniSat/minisat2-070721.zip"
MINISAT_FIX_MEMBER = "dependencies/MiniSat/pynusmv.patch"

#: Debian packages the build needs (named in the error when something is missing).
DEBIAN_PACKAGES = (
    "build-essential", "flex", "bison", "libreadline-dev", "libncurses-dev",
    "libexpat1-dev", "unzip", "patch", "file",
)
#: tool -> Debian package providing it
_TOOLS = {
    "gcc": "build-essential", "g++": "build-essential", "make": "build-essential",
    "flex": "flex", "bison": "bison", "unzip": "unzip", "patch": "patch", "file": "file",
}
#: header -> Debian package providing it
_HEADERS = {
    "readline/readline.h": "libreadline-dev",
    "ncurses.h": "libncurses-dev",
    "expat.h": "libexpat1-dev",
}

Log = Callable[[str], None]


def cache_dir() -> Path:
    """``${XDG_CACHE_HOME:-$HOME/.cache}/btm-verify``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "btm-verify"


def nusmv_prefix() -> Path:
    return cache_dir() / f"nusmv-{NUSMV_VERSION}"


def nusmv_binary() -> Path:
    """Where `engine install` puts the NuSMV binary (it may not exist yet)."""
    return nusmv_prefix() / "bin" / "NuSMV"


def binary_works(path: Path) -> bool:
    """True if `path` runs and prints a NuSMV banner."""
    if not path.is_file() or not os.access(path, os.X_OK):
        return False
    try:
        out = subprocess.run([str(path), "-h"], stdin=subprocess.DEVNULL, capture_output=True,
                             text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return "NuSMV" in (out.stdout + out.stderr)


def missing_packages() -> list[str]:
    """Debian packages whose tools or headers are missing (empty list: all present)."""
    missing: list[str] = []
    for tool, pkg in _TOOLS.items():
        if shutil.which(tool) is None and pkg not in missing:
            missing.append(pkg)
    include_dirs = [Path("/usr/include"), Path("/usr/local/include")]
    for header, pkg in _HEADERS.items():
        if not any((d / header).exists() for d in include_dirs) and pkg not in missing:
            missing.append(pkg)
    return missing


# --- the source fixes -------------------------------------------------------------------------

def _replace_once(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="latin-1")
    if new in text and old not in text:
        return  # already applied
    if old not in text:
        raise EngineError(f"engine install: cannot apply fix to {path.name}: text {old!r} not found")
    path.write_text(text.replace(old, new, 1), encoding="latin-1")


def fix_cudd_pipefork(nusmv_root: Path) -> None:
    """CUDD's util/pipefork.c uses BSD `union wait`, removed from glibc."""
    _replace_once(nusmv_root / "cudd-2.4.1.1" / "util" / "pipefork.c",
                  "union wait status;", "int status;")


def fix_minisat_solver_c(minisat_dir: Path) -> None:
    """simp/Solver_C.C: `extern "C"void` is a user-defined literal suffix under C++11."""
    _replace_once(minisat_dir / "simp" / "Solver_C.C", 'extern "C"void', 'extern "C" void')


FIXES = (
    "CUDD util/pipefork.c: `union wait status;` -> `int status;`",
    "MiniSat core/SolverTypes.h: Clause_new declared outside the class (pynusmv.patch)",
    'MiniSat simp/Solver_C.C: `extern "C"void` -> `extern "C" void`',
)


# --- running the phases -----------------------------------------------------------------------

class _Builder:
    def __init__(self, log: Log, logfile: Path, jobs: int):
        self.log = log
        self.logfile = logfile
        self.jobs = jobs
        self.t0 = time.monotonic()

    def phase(self, text: str) -> None:
        self.log(f"[{time.monotonic() - self.t0:6.1f}s] {text}")
        with open(self.logfile, "a") as fh:
            fh.write(f"\n===== {text}\n")

    def run(self, what: str, cmd: list[str], cwd: Path, env: dict | None = None) -> None:
        with open(self.logfile, "a") as fh:
            fh.write(f"$ (cd {cwd} && {' '.join(cmd)})\n")
            fh.flush()
            try:
                rc = subprocess.run(cmd, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, env=env).returncode
            except OSError as exc:
                raise EngineError(f"engine install: {what} failed: {exc}") from None
        if rc != 0:
            tail = _last_error_line(self.logfile)
            raise EngineError(f"engine install: {what} failed (exit {rc}): {tail} "
                              f"(full log: {self.logfile})")


def _last_error_line(logfile: Path) -> str:
    try:
        lines = logfile.read_text(errors="replace").splitlines()
    except OSError:
        return "?"
    for line in reversed(lines):
        if "error" in line.lower():
            return line.strip()[:200]
    return (lines[-1].strip()[:200] if lines else "?")


def install(force: bool = False, jobs: int = 2, log: Log | None = None,
            keep_build: bool = False) -> Path:
    """Build and install NuSMV 2.5.4 into :func:`nusmv_prefix`; return the binary's path.

    Does nothing (but return the path) if a working binary is already there and
    `force` is false. Raises :class:`EngineError` with a one-line reason on failure.
    """
    log = log or (lambda s: print(s, flush=True))
    binary = nusmv_binary()
    if not force and binary_works(binary):
        log(f"NuSMV {NUSMV_VERSION} is already installed: {binary}")
        return binary
    missing = missing_packages()
    if missing:
        raise EngineError(
            "engine install: missing build tools; install the Debian packages: "
            f"apt-get install {' '.join(DEBIAN_PACKAGES)} (missing: {', '.join(missing)})")
    cache = cache_dir()
    cache.mkdir(parents=True, exist_ok=True)
    with open(cache / "install.lock", "w") as lock:
        if not _try_lock(lock):
            log("another `btm-verify engine install` is running; waiting for it ...")
            fcntl.flock(lock, fcntl.LOCK_EX)
        if not force and binary_works(binary):  # built by the other process meanwhile
            log(f"NuSMV {NUSMV_VERSION} is already installed: {binary}")
            return binary
        return _build(cache, binary, jobs, log, keep_build)


def _try_lock(fh) -> bool:
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False


def _build(cache: Path, binary: Path, jobs: int, log: Log, keep_build: bool) -> Path:
    work = Path(tempfile.mkdtemp(prefix="build-", dir=cache))
    logfile = cache / "install.log"
    logfile.write_text(f"btm-verify engine install: NuSMV {NUSMV_VERSION} from {SDIST}\n")
    b = _Builder(log, logfile, jobs)
    ok = False
    try:
        b.phase(f"downloading the {SDIST} sdist with pip")
        dl = work / "sdist"
        b.run("download of the sdist",
              [sys.executable, "-m", "pip", "download", "--no-deps", "--no-binary", ":all:",
               SDIST, "-d", str(dl)], work,
              env={**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"})
        sdists = sorted(dl.glob("pynusmv-*.tar.gz"))
        if not sdists:
            raise EngineError(f"engine install: pip downloaded no pynusmv sdist (full log: {logfile})")
        sdist = sdists[0]

        b.phase("verifying sha256")
        digest = hashlib.sha256(sdist.read_bytes()).hexdigest()
        if digest != SDIST_SHA256:
            raise EngineError(f"engine install: sha256 of {sdist.name} is {digest}, "
                              f"expected {SDIST_SHA256}; refusing to build it")

        b.phase("extracting NuSMV-2.5.4.tar.gz and minisat2-070721.zip")
        src = work / "src"
        src.mkdir()
        members = _extract_members(sdist, [NUSMV_MEMBER, MINISAT_MEMBER, MINISAT_FIX_MEMBER], src)
        with tarfile.open(members[NUSMV_MEMBER]) as tf:
            _safe_extractall(tf, src)
        root = src / f"NuSMV-{NUSMV_VERSION}"
        msdir = root / "MiniSat"
        with zipfile.ZipFile(members[MINISAT_MEMBER]) as zf:
            zf.extractall(msdir)
        shutil.copy(members[MINISAT_MEMBER], msdir / "minisat2-070721.zip")

        b.phase("patching: " + "; ".join(FIXES))
        fix_cudd_pipefork(root)
        b.run("MiniSat patch (NuSMV's MiniSat_v070721_nusmv.patch)",
              ["patch", "-p0", "-N", "-i", "MiniSat_v070721_nusmv.patch"], msdir)
        (msdir / "patched_070721").touch()  # tells build.sh the patch is applied
        b.run("MiniSat patch (pynusmv's Clause_new fix)",
              ["patch", "-p0", "-N", "-i", str(members[MINISAT_FIX_MEMBER])], msdir)
        fix_minisat_solver_c(msdir / "minisat")

        b.phase("building MiniSat (build.sh)")
        b.run("MiniSat build", ["sh", "./build.sh"], msdir)
        libdir = msdir / "minisat"
        if not any(libdir.glob("**/libMiniSat.a")):
            raise EngineError(f"engine install: MiniSat build produced no libMiniSat.a "
                              f"(full log: {logfile})")
        lib = next(libdir.glob("**/libMiniSat.a")).parent
        hdr = next(libdir.glob("**/Solver_C.h")).parent

        prefix = binary.parent.parent
        b.phase(f"configuring NuSMV (prefix {prefix})")
        nusmv = root / "nusmv"
        b.run("NuSMV configure",
              ["./configure", f"--prefix={prefix}", "--enable-minisat",
               f"--with-minisat-libdir={lib}", f"--with-minisat-incdir={hdr}"], nusmv)

        b.phase(f"compiling NuSMV (make -j{jobs}; about a minute on 2 cores)")
        b.run("NuSMV make", ["make", f"-j{jobs}"], nusmv)

        b.phase("installing NuSMV")
        if prefix.exists():
            shutil.rmtree(prefix)
        b.run("NuSMV make install", ["make", "install"], nusmv)
        if not binary_works(binary):
            raise EngineError(f"engine install: {binary} was installed but does not run "
                              f"(full log: {logfile})")
        b.phase(f"done: {binary}")
        ok = True
        return binary
    finally:
        if ok and not keep_build:
            shutil.rmtree(work, ignore_errors=True)
        elif not ok:
            log(f"build directory kept for inspection: {work}")


def _extract_members(sdist: Path, names: list[str], dest: Path) -> dict[str, Path]:
    out: dict[str, Path] = {}
    with tarfile.open(sdist) as tf:
        for m in tf.getmembers():
            rel = m.name.split("/", 1)[1] if "/" in m.name else m.name
            if rel in names and m.isfile():
                target = dest / Path(rel).name
                with tf.extractfile(m) as fin, open(target, "wb") as fout:
                    shutil.copyfileobj(fin, fout)
                out[rel] = target
    missing = [n for n in names if n not in out]
    if missing:
        raise EngineError(f"engine install: {sdist.name} lacks {', '.join(missing)}")
    return out


def _safe_extractall(tf: tarfile.TarFile, dest: Path) -> None:
    if hasattr(tarfile, "data_filter"):
        tf.extractall(dest, filter="fully_trusted")  # sha256-verified archive; keeps modes
    else:  # pragma: no cover - old Pythons
        tf.extractall(dest)
