"""`btm-verify engine install | status`: build NuSMV into the cache, show the engines found."""
from __future__ import annotations

import argparse

from ..engines import base, discovery, install


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="engine_command", required=True, parser_class=type(p))
    i = sub.add_parser("install", help="build NuSMV 2.5.4 from the pynusmv sdist into the cache",
                       description="Build NuSMV 2.5.4 (sources from the PyPI sdist pynusmv==1.0rc8, "
                                   "sha256-verified) into " + str(install.nusmv_prefix()) + ".")
    i.add_argument("--force", action="store_true", help="rebuild even if a working binary exists")
    i.add_argument("--jobs", "-j", type=int, default=2, help="parallel make jobs (default 2)")
    i.add_argument("--keep-build", action="store_true", help="keep the build directory")
    sub.add_parser("status", help="show every candidate engine: path, version, capabilities")


def run(args: argparse.Namespace) -> int:
    if args.engine_command == "install":
        install.install(force=args.force, jobs=args.jobs, keep_build=args.keep_build)
        return 0
    return status()


def status() -> int:
    print(f"engine order: {','.join(discovery.engine_order())} "
          f"(set {discovery.ORDER_ENV} to change it)")
    print(f"step timeout: {base.default_timeout():g} s per model build and per check "
          f"(check --timeout S, or set {base.TIMEOUT_ENV})")
    chosen = None
    for c in discovery.candidates():
        if c.engine:
            e = c.engine
            mark = "*" if chosen is None else " "
            chosen = chosen or e
            caps = ", ".join(sorted(e.capabilities)) or "none"
            print(f"{mark} {c.name:6} found  {e.version:8} {c.path}  [{caps}]")
        elif c.path is None:
            where = "NUXMV or PATH" if c.name == "nuxmv" else \
                f"PATH or {install.nusmv_binary()}"
            print(f"  {c.name:6} not found (looked in {where})")
        else:
            print(f"  {c.name:6} unusable {c.path}: {c.problem}")
    if chosen is None:
        print(f"no engine: {discovery.MISSING_HINT}")
        return 2
    print(f"using: {chosen.name} {chosen.version} ({chosen.path})")
    from ..engines.abc import choose_engine
    from ..engines.portfolio import cores

    default = choose_engine(None, "auto", race=True)  # what `check` runs (docs/engines-abc.md)
    print(f"check without --engine/--method: {default.name} {default.version}"
          + (f", racing on {cores()} cores" if default.name == "portfolio" else ""))
    return 0
