"""Engine discovery, status, install helpers (real NuSMV, no fakes)."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from btm_verify.cli import main
from btm_verify.engines import NuSMV, find_engine, install
from btm_verify.engines.discovery import engine_order
from btm_verify.errors import EngineError

pytestmark = pytest.mark.engine


def test_probe_reads_version_and_capabilities(nusmv):
    assert isinstance(nusmv, NuSMV)
    assert nusmv.name == "nusmv"
    assert nusmv.version == "2.5.4"
    assert {"bdd", "bmc"} <= nusmv.capabilities
    assert "ic3" not in nusmv.capabilities  # NuSMV has no check_invar_ic3
    assert "check_ltlspec_bmc" in nusmv.commands


def test_explicit_path_wins(nusmv, monkeypatch, tmp_path):
    monkeypatch.setenv("BTM_VERIFY_ENGINE", "nuxmv")  # would find nothing
    monkeypatch.setenv("PATH", str(tmp_path))
    eng = find_engine(str(nusmv.path))
    assert eng.name == "nusmv" and eng.path == nusmv.path
    # a directory holding the binary works too
    assert find_engine(str(nusmv.path.parent)).path == nusmv.path


def test_engine_order_env(monkeypatch):
    monkeypatch.setenv("BTM_VERIFY_ENGINE", "nusmv, nuxmv")
    assert engine_order() == ["nusmv", "nuxmv"]
    monkeypatch.delenv("BTM_VERIFY_ENGINE")
    assert engine_order() == ["nuxmv", "nusmv", "abc"]  # ABC only when neither SMV engine is found
    monkeypatch.setenv("BTM_VERIFY_ENGINE", "spin")
    with pytest.raises(EngineError, match="unknown engine"):
        engine_order()


def test_nusmv_found_on_path_before_cache(nusmv, monkeypatch, tmp_path):
    link = tmp_path / "NuSMV"
    link.symlink_to(nusmv.path)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setenv("BTM_VERIFY_ENGINE", "nusmv")
    assert find_engine().path == link


def test_missing_engine_message(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("NUXMV", raising=False)
    monkeypatch.delenv("BTM_VERIFY_ENGINE", raising=False)
    with pytest.raises(EngineError) as info:
        find_engine()
    line = info.value.one_line()
    assert "\n" not in line
    assert "btm-verify engine install" in line and "NUXMV" in line and "BTM_VERIFY_ENGINE" in line
    with pytest.raises(EngineError, match="does not exist"):
        find_engine(str(tmp_path / "no-such-nuXmv"))


def test_not_an_engine(tmp_path):
    fake = tmp_path / "nuXmv"
    fake.write_text("#!/bin/sh\necho hello\n")
    fake.chmod(0o755)
    with pytest.raises(EngineError, match="neither NuSMV nor nuXmv"):
        find_engine(str(fake))


def test_status_command(nusmv, capsys, monkeypatch):
    monkeypatch.delenv("NUXMV", raising=False)
    monkeypatch.setenv("BTM_VERIFY_ENGINE", "nuxmv,nusmv")
    assert main(["engine", "status"]) == 0
    out = capsys.readouterr().out
    assert "nuxmv" in out and "not found" in out
    assert "2.5.4" in out and str(nusmv.path) in out and "bmc" in out


def test_status_without_engine(capsys, monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("NUXMV", raising=False)
    assert main(["engine", "status"]) == 2
    assert "btm-verify engine install" in capsys.readouterr().out


def test_install_is_idempotent(nusmv):
    if nusmv.path != install.nusmv_binary():
        # a NuSMV on PATH or BTM_VERIFY_ENGINE wins over the cache build; the install
        # under test is then not the engine in use (CI always uses the cache build)
        pytest.skip("NuSMV does not come from the cache build here")
    lines = []
    assert install.install(log=lines.append) == install.nusmv_binary()
    assert lines == [f"NuSMV 2.5.4 is already installed: {install.nusmv_binary()}"]


def test_cache_dir_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert install.nusmv_binary() == tmp_path / "btm-verify" / "nusmv-2.5.4" / "bin" / "NuSMV"


def test_source_fixes(tmp_path):
    util = tmp_path / "cudd-2.4.1.1" / "util"
    util.mkdir(parents=True)
    (util / "pipefork.c").write_text("int f() {\n    union wait status;\n}\n")
    install.fix_cudd_pipefork(tmp_path)
    install.fix_cudd_pipefork(tmp_path)  # twice: idempotent
    assert "int status;" in (util / "pipefork.c").read_text()
    simp = tmp_path / "simp"
    simp.mkdir()
    (simp / "Solver_C.C").write_text('extern "C"void MiniSat_Delete();\n')
    install.fix_minisat_solver_c(tmp_path)
    assert (simp / "Solver_C.C").read_text() == 'extern "C" void MiniSat_Delete();\n'
    (simp / "Solver_C.C").write_text("nothing to fix\n")
    with pytest.raises(EngineError, match="cannot apply fix"):
        install.fix_minisat_solver_c(tmp_path)


def test_missing_build_tools_are_named(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("PATH", str(tmp_path))  # no gcc, flex, bison ...
    with pytest.raises(EngineError) as info:
        install.install(log=lambda s: None)
    msg = info.value.one_line()
    assert "build-essential" in msg and "libreadline-dev" in msg and "\n" not in msg


def test_engine_install_cli_when_installed(nusmv):
    if nusmv.path != install.nusmv_binary():
        # a NuSMV on PATH or BTM_VERIFY_ENGINE wins over the cache build; the install
        # under test is then not the engine in use (CI always uses the cache build)
        pytest.skip("NuSMV does not come from the cache build here")
    out = subprocess.run([sys.executable, "-m", "btm_verify.cli", "engine", "install"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and "already installed" in out.stdout
