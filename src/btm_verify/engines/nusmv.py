"""NuSMV 2.5.x: the embedded default engine (built by `btm-verify engine install`)."""
from __future__ import annotations

from pathlib import Path

from .base import Engine
from .install import nusmv_binary


class NuSMV(Engine):
    """NuSMV: BDD (`go`, check_invar/check_ltlspec/check_ctlspec) and SAT-based BMC
    (`go_bmc`, check_ltlspec_bmc, check_invar_bmc -a een-sorensson). No IC3."""

    name = "nusmv"
    binary_names = ("NuSMV",)
    banner_word = "NuSMV"
    prompt = "NuSMV > "
    path_env = None

    @classmethod
    def default_paths(cls) -> list[Path]:
        paths = super().default_paths()  # PATH first, then the project's cache build
        cached = nusmv_binary()
        if cached.is_file() and cached not in paths:
            paths.append(cached)
        return paths
