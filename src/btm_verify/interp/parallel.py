"""A parallel node's status from its children's, per policy (py_trees' ParallelPolicy)."""
from __future__ import annotations

from ..dsl import model as m
from ..errors import InternalError
from ..semantics import Status

SUCCESS, FAILURE, RUNNING = Status.SUCCESS.value, Status.FAILURE.value, Status.RUNNING.value


def parallel_status(node: m.Parallel, sts: list) -> str:
    """A parallel's status from its children's (a child skipped by memory counts as success).

    success_on_all / success_on_one / success_on_selected are py_trees'
    ParallelPolicy classes: failure as soon as any child fails; else success
    if all / at least one / all selected children succeeded; else running.
    success_on_one_or_all_fail: success if any succeeds, else running if any
    runs, else failure."""
    policy = node.policy
    if policy == "success_on_one_or_all_fail":
        return SUCCESS if SUCCESS in sts else RUNNING if RUNNING in sts else FAILURE
    if FAILURE in sts:
        return FAILURE
    if policy == "success_on_all":
        done = all(s == SUCCESS for s in sts)
    elif policy == "success_on_one":
        done = SUCCESS in sts
    elif policy == "success_on_selected":
        done = all(sts[i] == SUCCESS for i in node.selected)
    else:
        raise InternalError(f"interpreter: unknown parallel policy {policy!r}")
    return SUCCESS if done else RUNNING
