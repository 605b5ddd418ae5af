"""`btm-verify matrix PLAN.toml`: run a verification campaign on Dask.

Every combination of the plan's models, specs, monitor removals, encodings,
engines and methods is one job (docs/campaigns.md). Jobs run on an embedded
LocalCluster (one worker per core), on an existing Dask cluster (--scheduler
or DASK_SCHEDULER_ADDRESS), or one after another here (--serial); results in
the cache are not run again. Exit code 0 if every job's spec holds, 1 if some
spec is violated, 2 otherwise (a timeout, an error or an unknown verdict with
no violation; also bad input).
"""
from __future__ import annotations

from dataclasses import replace

from ..campaign.session import add_execution_arguments, run_jobs
from ..engines.base import timeout_arg


def add_arguments(p):
    p.add_argument("plan", help="the campaign plan (.toml), e.g. specs/fmas2024.toml")
    add_execution_arguments(p)
    p.add_argument("--json", metavar="PATH", help="write every job's result as JSON")
    p.add_argument("--junit", metavar="PATH", help="write a JUnit XML report (one suite per model)")
    p.add_argument("--force", action="store_true", help="replace output files btm-verify did not write")
    p.add_argument("--timeout", type=timeout_arg, metavar="S",
                   help="seconds per engine step of every job, instead of the plan's timeouts")


def run(args) -> int:
    from ..campaign import expand, load_plan

    plan = load_plan(args.plan)
    jobs = expand(plan)
    if args.timeout is not None:
        jobs = [replace(j, timeout=args.timeout) for j in jobs]
    return run_jobs(plan.name, jobs, args, inputs=[plan.file])
