"""Same-tick runs of the BT.CPP loops (Repeat, RetryUntilSuccessful, RecoveryNode):
how often a node ticks a child within one tick, the run numbers k (1: the first,
"@<node>.<k>" for k >= 2), and the runs' order in the tick. The interpreter
(btcpp.py), the lowering (ir/lower/btcpp.py, order.py, stages.py) and the traces
(traces/build.py) all number runs here.
"""
from __future__ import annotations

from ..dsl import model as m
from ..semantics import Status

S = Status.SUCCESS.value


def max_runs(n: m.BtNode, i: int) -> int:
    """How often n can tick its child i in one tick (BT.CPP's loops): Repeat /
    Retry twice; RecoveryNode's main N+1 times, its recovery N times
    (retry_count_ goes 0..N in recovery_node.cpp's while loop; at least 1)."""
    if n.bt in ("Repeat", "RetryUntilSuccessful"):
        c = n.port("num_cycles" if n.bt == "Repeat" else "num_attempts")
        return 2 if c == -1 or c >= 2 else 1
    if n.bt == "RecoveryNode":
        retries = n.port("number_of_retries")
        return max(1, retries + (1 if i == 0 else 0))
    return 1


def writes(node: m.Node) -> set:
    """The variables the actions of node's subtree write."""
    out = set()
    for x in m.walk(node):
        if isinstance(x, m.Action):
            out |= {st.var for st in m.statements(x.body) if getattr(st, "var", None)}
    return out


def apart(n: m.BtNode) -> bool:
    """A RecoveryNode whose two children write a common variable: its
    recovery's runs are numbered by their place in the tick (`run_slots`), so
    that the writes follow the tick order also when a tick resumes a running
    recovery (recovery, main, recovery, ...; else main, recovery, main, ...).
    Otherwise the order of the two children's runs changes no variable's
    value (neither reads what the other writes: ir/lower/btcpp.py refuses
    that), and the cheaper numbering (k-th run) is kept."""
    return n.bt == "RecoveryNode" and bool(writes(n.children[0]) & writes(n.children[1]))


def run_slots(n: m.BtNode, i: int) -> range:
    """The run numbers k of child i in one tick (1: the first, named ""; k >= 2:
    `run_name(n, k)`). By default the k-th run of the child in the tick. For an
    `apart` RecoveryNode the recovery's run k is the one after main's (k-1)-th
    run (k = 1: a running recovery resumed before main), so k goes to N+1."""
    if apart(n) and i == 1:
        return range(1, n.port("number_of_retries") + 2)
    return range(1, max_runs(n, i) + 1)


def position(n: m.BtNode, i: int, k: int) -> tuple:
    """Sort key of run k of child i in tick order (an `apart` recovery's run k
    comes right before main's run k)."""
    return (k, -1) if i == 1 and apart(n) else (k, i)


def tick_runs(n, count: int, ran=None) -> list[tuple]:
    """[(k, i)] of n's `count` children (n any node), every run, in tick order.
    `ran(i, k)`: the status run k of child i returned in one tick (None: no
    such run); with it, the order is that tick's, also for a RecoveryNode
    numbered by occurrence (not `apart`) whose tick resumed its recovery."""
    if not isinstance(n, m.BtNode):
        return [(1, i) for i in range(count)]
    key = (lambda x: (x[0], -x[1])) if ran is not None and _resumed(n, ran) else (lambda x: position(n, x[1], x[0]))
    return sorted(((k, i) for i in range(count) for k in run_slots(n, i)), key=key)


def _resumed(n: m.BtNode, ran) -> bool:
    """A RecoveryNode (not `apart`) whose tick began with its running recovery:
    more recovery runs than main runs, or as many and the recovery's last one
    succeeded (after a success main always runs again; from main first, as
    many runs end with the recovery's failure, running or skip)."""
    if n.bt != "RecoveryNode" or apart(n):
        return False
    mains, recs = ([ran(i, k) for k in run_slots(n, i) if ran(i, k) is not None] for i in (0, 1))
    return len(recs) > len(mains) or (bool(recs) and len(recs) == len(mains) and recs[-1] == S)


def step_slots(n: m.BtNode, steps) -> tuple:
    """Per step (child index, status) of one tick of n: the run number k of
    its child (run_slots; what `_recovery` numbers its runs)."""
    seen, out = {}, []
    for i, _ in steps:
        seen[i] = seen.get(i, 0) + 1
        out.append(seen.get(0, 0) + 1 if i == 1 and apart(n) else seen[i])
    return tuple(out)


def run_name(n: m.BtNode, k: int) -> str:
    """The name of run k (k >= 2) of a child of n in one tick."""
    return f"@{n.id}.{k}"


def run_suffixes(root) -> dict:
    """node id -> the runs it can have in one tick ("" first, then the
    re-runs of enclosing Repeat/Retry/RecoveryNode children, outermost first)."""
    out = {}

    def visit(x, runs):
        out[x.id] = runs
        for i, c in enumerate(m.children(x)):
            ks = run_slots(x, i) if isinstance(x, m.BtNode) else range(1, 2)
            visit(c, [r + s for r in runs for s in [run_name(x, k) if k > 1 else "" for k in ks]])
    visit(root, [""])
    return out
