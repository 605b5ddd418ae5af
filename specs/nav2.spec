# Nav2 specs (issue 14) for any tree imported from BehaviorTree.CPP XML:
#   btm-verify check TREE.xml --specs specs/nav2.spec
# They read the names every imported model defines over node-status atoms
# (btcpp/spec_interface.py; docs/btcpp-import.md, "Spec interface"):
#   nav_success / nav_failure   a planner or controller leaf (ComputePathToPose,
#                               ComputePathThroughPoses, ComputeRoute,
#                               ComputeAndTrackRoute, FollowPath) succeeded / failed this tick
#   recovery_running            a recovery action (ClearEntireCostmap, ClearCostmap*,
#                               Spin, Wait, BackUp, DriveOnHeading, AssistedTeleop) was ticked
#   tree_failure / tree_done    the root returned FAILURE / SUCCESS or FAILURE
#   root_retries_used           the topmost RecoveryNode failed with its retries used up
#                               (it failed and its recovery branch did not fail or skip)
#   rr_active_K / rr_done_K     child K (1..4) of the first RoundRobin was ticked / finished
# History without past operators: "since the last success" is a weak until
# (p W q) restarted after every success. Every spec is syntactically safe LTL
# (only G, X, W under negation normal form), so btm-verify checks it as an
# invariant over its monitor automaton (docs/specs-safety.md): ABC and the
# portfolio race answer it, and a violation is the finite path to the tick
# that completes the bad prefix. A tick is one LTL position, so a failure and
# a recovery in the same tick count as "failure first" (the order inside a
# tick is the tree's).

# no recovery action runs unless a planner or controller has failed since the last success
# (restarted from the tick after a success: inside one tick a recovery that
# succeeds lets RecoveryNode tick its main child again, which may succeed)
spec recovery_after_failure = ltl (not recovery_running W nav_failure)
    and G ((nav_success and not nav_failure) -> X (not recovery_running W nav_failure))

# the tree never returns FAILURE before the root RecoveryNode has used its retries
spec failure_after_retries = invariant tree_failure -> root_retries_used

# the RoundRobin tries every recovery before repeating one: once child i finished,
# child i is not ticked again before every other child j was ticked (in that tick or
# later), within one run of the tree (tree_done: the root returned SUCCESS or FAILURE)
spec round_robin_fair = ltl G ((rr_done_1 -> (rr_active_2 or tree_done or X (not rr_active_1 W (rr_active_2 or tree_done))))
    and (rr_done_1 -> (rr_active_3 or tree_done or X (not rr_active_1 W (rr_active_3 or tree_done))))
    and (rr_done_1 -> (rr_active_4 or tree_done or X (not rr_active_1 W (rr_active_4 or tree_done))))
    and (rr_done_2 -> (rr_active_1 or tree_done or X (not rr_active_2 W (rr_active_1 or tree_done))))
    and (rr_done_2 -> (rr_active_3 or tree_done or X (not rr_active_2 W (rr_active_3 or tree_done))))
    and (rr_done_2 -> (rr_active_4 or tree_done or X (not rr_active_2 W (rr_active_4 or tree_done))))
    and (rr_done_3 -> (rr_active_1 or tree_done or X (not rr_active_3 W (rr_active_1 or tree_done))))
    and (rr_done_3 -> (rr_active_2 or tree_done or X (not rr_active_3 W (rr_active_2 or tree_done))))
    and (rr_done_3 -> (rr_active_4 or tree_done or X (not rr_active_3 W (rr_active_4 or tree_done))))
    and (rr_done_4 -> (rr_active_1 or tree_done or X (not rr_active_4 W (rr_active_1 or tree_done))))
    and (rr_done_4 -> (rr_active_2 or tree_done or X (not rr_active_4 W (rr_active_2 or tree_done))))
    and (rr_done_4 -> (rr_active_3 or tree_done or X (not rr_active_4 W (rr_active_3 or tree_done)))))
