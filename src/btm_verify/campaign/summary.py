"""The campaign's outputs: the summary table, the totals line, the JSON document."""
from __future__ import annotations

import json
from collections import Counter

from rich.table import Table
from rich.text import Text

from .progress import STYLE

#: table columns shown only when the campaign varies them
OPTIONAL = ("encoding", "engine", "method")


def summary_table(jobs, results) -> Table:
    """One row per job: model, monitor setting, spec, (varying options), verdict, time."""
    varying = [c for c in OPTIONAL if len({j.dimensions()[c] for j in jobs}) > 1]
    table = Table(show_edge=False, pad_edge=False)
    for col in ["model", "monitors", "spec", *varying, "verdict", "method", "seconds", "trace", "ran"]:
        table.add_column(col, justify="right" if col == "seconds" else "left",
                         no_wrap=col in ("model", "spec"))
    for job, res in zip(jobs, results):
        dims = job.dimensions()
        ran = "cache" if res.cached else res.worker.removeprefix("tcp://")
        table.add_row(job.model_name, "all" if not job.without else job.variant, job.spec, *[str(dims[c]) for c in varying],
                      Text(res.shown_verdict, style=STYLE.get(res.verdict, "")), res.method or "—",
                      f"{res.seconds:.2f}" if res.method else "—", res.where or "—", ran)
    return table


def totals_line(results, wall: float) -> str:
    """'108 jobs: 60 holds, 40 violated, 8 timeout; 30 from the cache; 512.3 s'."""
    count = Counter(r.verdict for r in results)
    parts = [f"{count[v]} {v}" for v in ("holds", "violated", "unknown", "timeout", "error") if count[v]]
    cached = sum(r.cached for r in results)
    return (f"{len(results)} job{'s' if len(results) != 1 else ''}: {', '.join(parts) or 'none'}; "
            f"{cached} from the cache; {wall:.1f} s")


def campaign_json(plan_name: str, jobs, results, wall: float, where: str) -> str:
    data = {
        "generator": "btm-verify",
        "campaign": plan_name,
        "cluster": where,
        "wall_seconds": round(wall, 3),
        "verdicts": dict(Counter(r.verdict for r in results)),
        "jobs": [dict(res.to_dict(), label=job.label) for job, res in zip(jobs, results)],
    }
    return json.dumps(data, indent=2, default=str) + "\n"
