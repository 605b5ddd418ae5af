"""Shared pytest set-up: the `engine` marker and the real-NuSMV fixture.

Engine tests use the NuSMV that `btm-verify engine install` builds (scripts/test
and .ci/run build it on first use). There is no fake engine: if no NuSMV is
found the fixture fails the test, it does not skip it.
"""
from __future__ import annotations

from pathlib import Path

import pytest

SMV_DIR = Path(__file__).parent / "fixtures" / "smv"


def pytest_configure(config):
    config.addinivalue_line("markers", "engine: needs the real NuSMV (fixture `nusmv`)")


@pytest.fixture(scope="session")
def abc():
    """The ABC Engine (berkeley-abc, which the bootstrap installs); missing: the test fails."""
    from btm_verify.engines.abc import find_abc

    return find_abc()


@pytest.fixture(scope="session")
def nusmv():
    """The NuSMV Engine (btm_verify.engines.NuSMV), found like `find_engine('nusmv')`."""
    from btm_verify.engines import find_engine
    from btm_verify.errors import EngineError

    try:
        return find_engine("nusmv")
    except EngineError as exc:
        pytest.fail(f"NuSMV is needed for this test: {exc.one_line()} "
                    "(scripts/test builds it on first use)", pytrace=False)


@pytest.fixture(scope="session")
def smv_dir() -> Path:
    """tests/fixtures/smv: the hand-written .smv models of the engine tests."""
    return SMV_DIR
