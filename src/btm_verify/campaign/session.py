"""A campaign run as the command line does it: progress on stderr, the summary
table on stdout, --json/--junit through the output-path policy, the exit code.

Shared by `btm-verify matrix PLAN.toml` and the short form
`btm-verify check A.bt B.bt … [--without-monitor each]` (commands never import
each other, so both import this).
"""
from __future__ import annotations

import time
from pathlib import Path

from .. import terminal
from ..errors import BtmError

#: --without-monitor values that are monitor settings, not monitor names
SETTINGS = ("none", "each", "all")


def add_execution_arguments(p, where: str = "") -> None:
    """Where and how the jobs run: --scheduler, --workers, --serial, --cache-dir, --no-cache."""
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help=f"{where}an existing Dask scheduler (default: $DASK_SCHEDULER_ADDRESS, else "
                        "an embedded LocalCluster, one worker per core)")
    p.add_argument("--workers", type=int, metavar="N", help=f"{where}workers of the embedded cluster")
    p.add_argument("--serial", action="store_true", help=f"{where}run the jobs one after another here")
    p.add_argument("--cache-dir", metavar="DIR",
                   help=f"{where}the result cache (default ~/.cache/btm-verify/campaign)")
    p.add_argument("--no-cache", action="store_true", help=f"{where}run every job; no cache read or write")


def wants_campaign(args) -> bool:
    """`check` with several models or a monitor setting (each/none/all) runs as a campaign."""
    return bool(getattr(args, "more_files", None)) or any(w in SETTINGS for w in args.without_monitor)


def check_campaign(args) -> int:
    """`check A.bt B.bt … [--spec …] [--without-monitor each|none|all|NAME …]` as a campaign."""
    from .plan import Part, Plan, Settings, expand

    for option in ("emit_smv", "html", "nodes", "leaves", "interactive"):
        if getattr(args, option, None):
            raise BtmError(f"--{option.replace('_', '-')} takes a single model without monitor settings",
                           hint="check the models one at a time; a campaign writes --json and --junit")
    if getattr(args, "translator_path", None):
        raise BtmError("--translator-path takes a single model", hint="put the binary on PATH instead")
    # each/none/all are settings of their own; monitor names are removed together
    without: list = [w for w in dict.fromkeys(args.without_monitor) if w in SETTINGS]
    names = tuple(dict.fromkeys(w for w in args.without_monitor if w not in SETTINGS))
    if names:
        without.append(names)
    models = [Path(f) for f in [args.file, *args.more_files]]
    settings = Settings([args.engine], [args.method], args.timeout, args.bound)
    part = Part(models, args.spec or None, without or ["none"], [args.encoding], settings,
                translator=args.translator)
    plan = Plan("check", "check", [part])
    return run_jobs("check", expand(plan), args)


def run_jobs(name: str, jobs, args, inputs=()) -> int:
    """Run `jobs` as `args` says; print progress and the summary; write --json/--junit."""
    from .cache import Cache, default_dir
    from .execute import run_campaign, scheduler_address
    from .progress import Progress
    from .results import exit_code
    from .summary import summary_table, totals_line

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
    """Check --json/--junit against every input before any job runs."""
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
    from .junit import campaign_junit
    from .summary import campaign_json

    out, claimed = outputs
    if "json" in claimed:
        out.write_text(claimed["json"], campaign_json(name, jobs, results, wall, where))
    if "junit" in claimed:
        out.write_text(claimed["junit"], campaign_junit(name, jobs, results))
