"""nuXmv: the production engine, when the user has installed it.

nuXmv is not in any package registry (free for non-commercial use, downloaded by
the user); it is found through the `NUXMV` environment variable (a path) or on
PATH as `nuXmv`. On top of NuSMV's commands it has IC3 (check_invar_ic3,
check_ltlspec_ic3) and the SMT-based `go_msat`; which of these a given binary
has is probed with `help`, never assumed.
"""
from __future__ import annotations

from .base import Engine
from .results import Property


class NuXmv(Engine):
    name = "nuxmv"
    binary_names = ("nuXmv", "nuxmv")
    banner_word = "nuXmv"
    prompt = "nuXmv > "
    path_env = "NUXMV"

    def auto_method(self, kind: str) -> str:
        if kind == "invariant" and "ic3" in self.capabilities:
            return "ic3"
        return "bdd"

    def ic3_command(self, prop: Property, name: str, bound: int | None) -> str:
        # bit-level IC3 works on the boolean model (`go_bmc`, see build_commands);
        # -k bounds the number of frames, without it IC3 runs to a proof
        k = f" -k {int(bound)}" if bound is not None else ""
        if prop.kind == "invariant":
            return f"check_invar_ic3{k} -P {name}"
        return f"check_ltlspec_ic3{k} -P {name}"
