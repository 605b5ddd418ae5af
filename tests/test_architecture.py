"""The dependency rules of RULES.md / docs/architecture.md, asserted on the source.

Static: every import statement in src/btm_verify (also those inside functions),
relative imports resolved. At load time: importing a package in a fresh
interpreter must not load a package it may not depend on, even transitively.
"""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "btm_verify"

# (package, packages it never imports)
RULES = [
    ("engines", ("dsl", "ir")),
    ("smv", ("dsl",)),
    ("dsl", ("ir",)),
    ("interp", ("ir", "smv")),
    ("ltl", ("dsl",)),
]
# the same rules, checked transitively when the package is imported
LOAD_TIME = [("engines", ("dsl", "ir")), ("interp", ("ir", "smv")), ("ltl", ("dsl",)), ("dsl", ("ir",))]


def _module_name(path: Path, src: Path = SRC) -> str:
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(path: Path, src: Path = SRC) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in the file (`src`: the folder above the package)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    me = _module_name(path, src).split(".")
    package = me if path.name == "__init__.py" else me[:-1]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            found.append((node.lineno, mod))
            found += [(node.lineno, f"{mod}.{a.name}") for a in node.names]  # `from .. import dsl`
    return found


def _files(package: str, pkg: Path = PKG):
    return sorted((pkg / package).rglob("*.py"))


def _violations(package: str, forbidden: tuple, pkg: Path = PKG) -> list[str]:
    bad = []
    for f in _files(package, pkg):
        for line, mod in imports_of(f, pkg.parent):
            for other in forbidden:
                target = f"btm_verify.{other}"
                if mod == target or mod.startswith(target + "."):
                    bad.append(f"{f.relative_to(pkg.parent)}:{line}: imports {mod}")
    return sorted(set(bad))


@pytest.mark.parametrize("package,forbidden", RULES, ids=[f"{p}-never-{'+'.join(f)}" for p, f in RULES])
def test_static_dependency_rule(package, forbidden):
    assert _files(package), f"no package {package}"
    assert _violations(package, forbidden) == []


def test_the_scan_sees_relative_and_local_imports(tmp_path):
    """The checker itself: a relative import inside a function is resolved and caught."""
    pkg = tmp_path / "btm_verify"
    (pkg / "engines" / "sub").mkdir(parents=True)
    (pkg / "engines" / "probe.py").write_text("def f():\n    from ..dsl import load\n")
    (pkg / "engines" / "sub" / "__init__.py").write_text("from ... import ir\nimport btm_verify.smv\n")
    got = _violations("engines", ("dsl", "ir"), pkg)
    assert any("imports btm_verify.dsl" in v for v in got) and any("btm_verify.ir" in v for v in got)


@pytest.mark.parametrize("package,forbidden", LOAD_TIME, ids=[p for p, _ in LOAD_TIME])
def test_load_time_dependency_rule(package, forbidden):
    code = (
        "import importlib, pkgutil, sys\n"
        f"import btm_verify.{package} as p\n"
        "for m in pkgutil.walk_packages(p.__path__, p.__name__ + '.'):\n"
        "    importlib.import_module(m.name)\n"
        f"bad = sorted(n for n in sys.modules if any(n == 'btm_verify.' + o or n.startswith('btm_verify.' + o + '.')"
        f" for o in {forbidden!r}))\n"
        "print(' '.join(bad))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == ""


def _command_modules():
    return [f for f in (PKG / "commands").glob("*.py") if not f.name.startswith("_")]


def test_no_command_imports_another():
    commands = {f"btm_verify.commands.{f.stem}" for f in _command_modules()}
    bad = []
    for f in _command_modules():
        me = f"btm_verify.commands.{f.stem}"
        for line, mod in imports_of(f):
            if mod in commands - {me} or any(mod.startswith(c + ".") for c in commands - {me}):
                bad.append(f"{f.name}:{line}: imports {mod}")
    assert bad == []


def test_cli_imports_every_command_explicitly():
    cli = PKG / "cli.py"
    text = cli.read_text()
    assert "importlib" not in text
    imported = {mod for _, mod in imports_of(cli)}
    for f in _command_modules():
        assert f"btm_verify.commands.{f.stem}" in imported, f"cli.py does not import commands/{f.name}"


def test_pipeline_and_api_take_no_argparse_namespaces():
    for name in ("pipeline.py", "api.py"):
        text = (PKG / name).read_text()
        assert "argparse" not in text and "args." not in text, name


def test_only_the_cli_imports_the_command_layer():
    """The API and everything below it never reach up into commands/ or cli.py."""
    bad = []
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(PKG)
        if rel.parts[0] == "commands" or rel.name == "cli.py":
            continue
        for line, mod in imports_of(f):
            if mod.startswith(("btm_verify.commands", "btm_verify.cli")):
                bad.append(f"{rel}:{line}: imports {mod}")
    assert bad == []
