"""The names an imported Nav2 tree offers to specs/nav2.spec (docs/btcpp-import.md).

Every imported model defines them, over node-status atoms, so one spec file
fits every tree:

* `nav_success` / `nav_failure`: a planner or controller leaf (NAV_IDS)
  succeeded / failed in this tick;
* `recovery_running`: a recovery action (RECOVERY_IDS) was ticked;
* `tree_failure`: the root returned FAILURE; `tree_done`: SUCCESS or FAILURE
  (the run for one goal ended; the model then ticks the tree again, a new goal);
* `root_retries_used`: the topmost RecoveryNode failed without its recovery
  branch failing (or being skipped), i.e. with its retries used up (`true`
  when the tree has no RecoveryNode);
* `rr_active_K` / `rr_done_K` (K = 1..ROBIN_SLOTS): child K of the first
  RoundRobin was ticked / finished (success or failure) in this tick; a
  missing child is always "active" and never "done", so the fairness spec
  holds for it trivially.
"""
from __future__ import annotations

NAV_IDS = ("ComputePathToPose", "ComputePathThroughPoses", "ComputeRoute", "ComputeAndTrackRoute",
           "FollowPath")
RECOVERY_IDS = ("ClearEntireCostmap", "ClearCostmapExceptRegion", "ClearCostmapAroundRobot",
                "ClearCostmapAroundPose", "Spin", "Wait", "BackUp", "DriveOnHeading", "AssistedTeleop")
ROBIN_SLOTS = 4
NAMES = ("nav_success", "nav_failure", "recovery_running", "tree_failure", "tree_done", "root_retries_used") + tuple(
    f"rr_{w}_{k}" for k in range(1, ROBIN_SLOTS + 1) for w in ("active", "done"))


def _any(atoms) -> str:
    atoms = list(atoms)
    return " or ".join(atoms) if atoms else "false"


def interface_defines(model, leaf_ids: dict) -> list[str]:
    """The `define` lines for the checked `model` (dsl.model.Model) whose leaf
    actions/checks named N came from the XML IDs `leaf_ids[N]`."""
    from ..dsl import model as m

    nodes = list(m.walk(model.root))
    leaves = [n for n in nodes if isinstance(n, (m.Action, m.Check))]
    nav = [n.id for n in leaves if leaf_ids.get(n.name) in NAV_IDS]
    rec = [n.id for n in leaves if leaf_ids.get(n.name) in RECOVERY_IDS]
    out = [f"define nav_success = {_any(f'success({i})' for i in nav)}",
           f"define nav_failure = {_any(f'failure({i})' for i in nav)}",
           f"define recovery_running = {_any(f'active({i})' for i in rec)}",
           f"define tree_failure = failure({model.root.id})",
           f"define tree_done = success({model.root.id}) or failure({model.root.id})"]
    recs = [n for n in nodes if isinstance(n, m.BtNode) and n.bt == "RecoveryNode"]
    if recs:
        r, b = recs[0].id, recs[0].children[1].id
        out.append(f"define root_retries_used = failure({r}) and not failure({b}) and not skipped({b})")
    else:
        out.append("define root_retries_used = true  # the tree has no RecoveryNode")
    robins = [n for n in nodes if isinstance(n, m.BtNode) and n.bt == "RoundRobin"]
    kids = robins[0].children if robins else ()
    for k in range(ROBIN_SLOTS):
        c = kids[k].id if k < len(kids) else None
        out.append(f"define rr_active_{k + 1} = {f'active({c})' if c else 'true'}")
        out.append(f"define rr_done_{k + 1} = {f'success({c}) or failure({c})' if c else 'false'}")
    return out
