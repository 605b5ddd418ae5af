"""`btm-verify matrix PLAN.toml`: run a verification campaign on Dask.

Every combination of the plan's models, specs, monitor removals, encodings,
engines and methods is one job (see docs/campaigns.md). Jobs run on an
embedded LocalCluster (one worker per core), on an existing Dask cluster
(--scheduler or DASK_SCHEDULER_ADDRESS), or one after another here (--serial);
results already in the cache are not run again. Exit code 0 if every job's
spec holds, 1 if some spec is violated, 2 otherwise (a timeout, an error or an
unknown verdict, with no violation; also bad input).
"""
from __future__ import annotations

import time
from pathlib import Path

from .. import terminal
from ..errors import BtmError


def add_arguments(p):
    p.add_argument("plan", help="the campaign plan (.toml), e.g. specs/fmas2024.toml")
    add_execution_arguments(p)
    p.add_argument("--json", metavar="PATH", help="write every job's result as JSON")
    p.add_argument("--junit", metavar="PATH", help="write a JUnit XML report (one suite per model)")
    p.add_argument("--force", action="store_true", help="replace output files btm-verify did not write")


def add_execution_arguments(p):
    """Where and how jobs run (shared with `check A.bt B.bt …`)."""
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="an existing Dask scheduler (default: $DASK_SCHEDULER_ADDRESS, else an "
                        "embedded LocalCluster)")
    p.add_argument("--workers", type=int, metavar="N", help="workers of the embedded cluster (default: one per core)")
    p.add_argument("--serial", action="store_true", help="run the jobs one after another in this process")
    p.add_argument("--cache-dir", metavar="DIR", help="the result cache (default ~/.cache/btm-verify/campaign)")
    p.add_argument("--no-cache", action="store_true", help="run every job; do not read or write the cache")


def run(args) -> int:
    from ..campaign import expand, load_plan

    plan = load_plan(args.plan)
    jobs = expand(plan)
    return run_jobs(plan.name, jobs, args, inputs=[plan.file])


def run_jobs(name: str, jobs, args, inputs=()) -> int:
    """Run `jobs` as `args` says; print progress and the summary; write --json/--junit."""
    from ..campaign import exit_code, run_campaign, scheduler_address
    from ..campaign.cache import Cache, default_dir
    from ..campaign.progress import Progress
    from ..campaign.summary import summary_table, totals_line

    if getattr(args, "workers", None) is not None and args.workers < 1:
        raise BtmError("--workers must be at least 1")
    outputs = _claim_outputs(jobs, args, inputs)
    cache = Cache(None if args.no_cache else (args.cache_dir or default_dir()))
    scheduler = None if args.serial else scheduler_address(args.scheduler)
    where = "serial" if args.serial else (scheduler or "LocalCluster")
    console, err = terminal.console(), terminal.console(stderr=True)
    started = time.monotonic()
    with Progress(jobs, err) as progress:
        results = run_campaign(jobs, cache, progress, scheduler=scheduler,
                               workers=args.workers, serial=args.serial)
    wall = time.monotonic() - started
    console.print(summary_table(jobs, results))
    console.print(f"{name}: {totals_line(results, wall)} ({where})")
    _write_outputs(outputs, name, jobs, results, wall, where)
    return exit_code(results)


def _claim_outputs(jobs, args, inputs):
    """Check --json/--junit against the inputs before any job runs."""
    from ..outputs import Outputs

    files = list(inputs)
    for j in jobs:
        files += [j.model] + [str(Path(j.model).parent / ref) for ref, _ in j.files.includes]
    out = Outputs(dict.fromkeys(files), force=getattr(args, "force", False))
    claimed = {}
    for option in ("json", "junit"):
        path = getattr(args, option, None)
        if path:
            claimed[option] = out.file(path, f"--{option}")
    return out, claimed


def _write_outputs(outputs, name, jobs, results, wall, where):
    from ..campaign.junit import junit_xml
    from ..campaign.summary import campaign_json, junit_cases

    out, claimed = outputs
    if "json" in claimed:
        out.write_text(claimed["json"], campaign_json(name, jobs, results, wall, where))
    if "junit" in claimed:
        out.write_text(claimed["junit"], junit_xml(junit_cases(name, jobs, results)))
