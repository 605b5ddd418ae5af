"""Lowering of spec stages (`model.Stage`: after(x), after(x, n)).

A stage costs nothing new: it is the IR expression the lowering already
built for the variable at that point of the tick (a stage define
``<var>_s<k>``, the state variable, or a constant). `node` records the
stages after every node (in tree order, as statements run), `specs` the
stages at the end of the tick (after the environment update); specs are
lowered last, so every node's stages exist when a spec reads them.

A node that a BT.CPP loop ticks several times in one tick (Repeat, Retry,
RecoveryNode) has one stage per run, in tick order; after(x, n) is x after
n's last run in the tick (the last run whose activity holds), and, when no
run happened, after the last run's place (what the nodes before it wrote).
Refused (a located error): after(x, n) with n below one child of a
RecoveryNode numbered by occurrence (interp/btcpp_runs.apart: its children write
no common variable) and x written by the other child, when the recovery
can return running: a tick that resumes it runs it before main, which that
numbering does not order.
"""
from __future__ import annotations

from ...dsl import model as M
from ...errors import BtmError, InternalError
from ...interp.btcpp_runs import apart, writes
from ..ts import TRUE
from .nodes import case


class Stages:
    """Mixin of the lowering; sits before `Nodes` and `Specs` in the MRO."""

    def node(self, n, act, env, alive=TRUE) -> dict:
        env = super().node(n, act, env, alive)
        act_name = self.ts.nodes[n.id][1]  # this run's activity
        self.__dict__.setdefault("stage_envs", {}).setdefault(n.id, []).append((act_name, env))
        return env

    def specs(self, env_final):
        self.__dict__.setdefault("stage_envs", {})[None] = env_final
        return super().specs(env_final)

    def visit_Stage(self, e, env, spec):
        if not spec:
            raise InternalError(f"after({e.name}) outside a spec")
        envs = self.__dict__.get("stage_envs", {})
        if e.at is None:
            return envs[None][e.name]
        if e.at not in envs:
            raise InternalError(f"after({e.name}, {e.at}): node {e.at} has not been lowered")
        self._stage_order_check(e)
        runs = envs[e.at]
        if len(runs) == 1:
            return runs[0][1][e.name]
        last = runs[-1][1][e.name]  # no run: at the last run's place
        return case([(self._sref(a), stages[e.name]) for a, stages in reversed(runs)], last)

    def _stage_order_check(self, e):
        """Refuse after(x, n) whose value the occurrence numbering of a
        RecoveryNode above n would get wrong (see the module docstring)."""
        def visit(x, path):
            if x.id == e.at:
                return path
            for c in M.children(x):
                found = visit(c, path + [(x, c)])
                if found is not None:
                    return found
            return None
        for parent, child in visit(self.model.root, []) or []:
            if isinstance(parent, M.BtNode) and parent.bt == "RecoveryNode" and not apart(parent) \
                    and "running" in self.poss[parent.children[1].id]:  # else no tick resumes the recovery
                other = parent.children[1] if child is parent.children[0] else parent.children[0]
                if e.name in writes(other):
                    raise BtmError(f"after({e.name}, {e.at}): {e.name} is written by {other.name}, the other child "
                                   f"of RecoveryNode '{parent.name}', whose runs this spec would see out of "
                                   "order when a tick resumes the recovery", e.loc,
                                   "read after(x) or a node outside that RecoveryNode instead")
