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

    def fixpoint_commands(self, plan, smv: Path | None = None) -> list[str]:
        """Commands before `go` for a batch `plan` ([(property, method, bound)]): when every
        property is a CTL/LTL one checked with BDDs and the model has an order file (smv/order.py,
        `order_argv`), ``unset forward_search`` (NuSMV's ``-df``):
        the fixpoints then range over all states the INVARs allow instead of first computing the
        reachable states and intersecting every iterate with them. Exact either way (CTL
        semantics from the initial states; reachability only prunes); with an order file it is
        2-3x less CPU on the drone's AG AF liveness (docs/engines-abc.md, Liveness). Invariants
        (forward reachability) and bmc/ic3 runs keep the default."""
        if smv is None or not self.order_argv(smv):  # measured only with an order
            return []
        if plan and all(m == "bdd" and p.kind in ("ctl", "ltl") for p, m, _ in plan):
            return ["unset forward_search"]
        return []
