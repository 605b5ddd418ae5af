"""The closed sets of words the tool speaks: node statuses and monitor verdicts.

Both are `StrEnum`s, so a member *is* its word: ``Status.SUCCESS == "success"``,
``str(Status.RUNNING) == "running"``, and a dict keyed by the plain word finds
the member (the checked model, the IR and generated code keep the words).
Where a value must be a plain ``str`` (IR constants compare by type), use
``Status.SUCCESS.value``.
"""
from __future__ import annotations

from enum import StrEnum


class Status(StrEnum):
    """What a Behavior Tree node returns when ticked.

    SUCCESS, FAILURE and RUNNING are the statuses of a tick (`TICK_STATUSES`);
    SKIPPED is BehaviorTree.CPP 4's fourth one (RunOnce after its run; only
    BT.CPP node kinds return it, see docs/btcpp-semantics.md); INVALID is
    py_trees' "not ticked yet", used only by runtime/pytrees_*."""

    SUCCESS = "success"
    FAILURE = "failure"
    RUNNING = "running"
    SKIPPED = "skipped"
    INVALID = "invalid"


TICK_STATUSES: tuple[Status, ...] = (Status.SUCCESS, Status.FAILURE, Status.RUNNING)
"""The statuses an action can return, in the model's order."""

NODE_STATUSES: tuple[Status, ...] = TICK_STATUSES + (Status.SKIPPED,)
"""Every status a ticked node can return (SKIPPED: BT.CPP kinds only)."""

INVERTED = {"success": "failure", "failure": "success", "running": "running"}
"""What an Inverter makes of its child's status (plain words: IR constants keep
plain strs; a `Status` member finds its entry, as members equal their words)."""

PENDING = "pending"
"""The state of a OneShot whose child has not completed yet."""

ACTIVE = "active"
"""The spec function `active(n)`: n was ticked (not a status)."""


class Verdict(StrEnum):
    """A runtime monitor's verdict after a prefix (see monitors/base.py)."""

    SAFE = "safe"
    UNSAFE = "unsafe"
    UNKNOWN = "unknown"


VERDICTS: tuple[Verdict, ...] = tuple(Verdict)
