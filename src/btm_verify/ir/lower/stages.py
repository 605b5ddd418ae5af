"""Lowering of spec stages (`model.Stage`: after(x), after(x, n)).

A stage costs nothing new: it is the IR expression the lowering already
built for the variable at that point of the tick (a stage define
``<var>_s<k>``, the state variable, or a constant). `node` records the
stages after every node (in tree order, as statements run), `specs` the
stages at the end of the tick (after the environment update); specs are
lowered last, so every node's stages exist when a spec reads them.
"""
from __future__ import annotations

from ...errors import InternalError
from ..ts import TRUE


class Stages:
    """Mixin of the lowering; sits before `Nodes` and `Specs` in the MRO."""

    def node(self, n, act, env, alive=TRUE) -> dict:
        env = super().node(n, act, env, alive)
        self.__dict__.setdefault("stage_envs", {}).setdefault(n.id, env)  # a BT.CPP re-run: after the first
        return env

    def specs(self, env_final):
        self.__dict__.setdefault("stage_envs", {})[None] = env_final
        return super().specs(env_final)

    def visit_Stage(self, e, env, spec):
        if not spec:
            raise InternalError(f"after({e.name}) outside a spec")
        envs = self.__dict__.get("stage_envs", {})
        if e.at not in envs:
            raise InternalError(f"after({e.name}, {e.at}): node {e.at} has not been lowered")
        return envs[e.at][e.name]
