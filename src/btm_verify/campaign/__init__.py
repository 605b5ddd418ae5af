"""Verification campaigns: the check matrix (models × specs × monitor removals ×
encodings × engines × methods) run on Dask distributed, with a result cache.

    plan.py     PLAN.toml -> Plan -> [Job]
    jobs.py     a Job (plain data with its model files) and its cache key
    verify.py   the one call into the verification pipeline (check one spec)
    worker.py   what runs on a Dask worker: run_job, the engine probe, kill_engines
    execute.py  cache lookups, serial or Dask execution, cancellation
    cache.py    the content-addressed result cache
    progress.py live progress; summary.py table/JSON/JUnit cases; junit.py the XML

The command is `btm-verify matrix PLAN.toml` (commands/matrix.py); see
docs/campaigns.md.
"""
from .execute import run_campaign, scheduler_address
from .jobs import Job, ModelFiles
from .plan import Plan, expand, load_plan
from .results import JobResult, exit_code

__all__ = ["Job", "JobResult", "ModelFiles", "Plan", "exit_code", "expand", "load_plan",
           "run_campaign", "scheduler_address"]
