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
# (p W q) restarted after every success, written in CTL as not E[not q U (not p
# and not q)] (= A[p W q]; these formulas are in the common fragment of LTL
# and CTL, and NuSMV checks CTL without a tableau: minutes -> seconds on the
# big trees). Each spec is one negated E-formula, not (E.. or EF ..): NuSMV
# explains a violated one by a path to the violation (a conjunction at the
# top, A & AG B, it explains by the initial state only). A tick is one state,
# so a failure and a recovery in the same tick count as "failure first" (the
# order inside a tick is the tree's).

# no recovery action runs unless a planner or controller has failed since the last success
# (restarted from the tick after a success: inside one tick a recovery that
# succeeds lets RecoveryNode tick its main child again, which may succeed)
#   LTL: (not recovery_running W nav_failure)
#        and G ((nav_success and not nav_failure) -> X (not recovery_running W nav_failure))
spec recovery_after_failure = ctl not (E[not nav_failure U (recovery_running and not nav_failure)]
    or EF (nav_success and not nav_failure and EX E[not nav_failure U (recovery_running and not nav_failure)]))

# the tree never returns FAILURE before the root RecoveryNode has used its retries
spec failure_after_retries = invariant tree_failure -> root_retries_used

# the RoundRobin tries every recovery before repeating one: once child i finished,
# child i is not ticked again before every other child j was ticked (in that tick or
# later), within one run of the tree (tree_done: the root returned SUCCESS or FAILURE)
#   LTL: G (rr_done_i -> (rr_active_j or tree_done or X (not rr_active_i W (rr_active_j or tree_done))))
#   CTL: not EF (some i != j: rr_done_i, not (rr_active_j or tree_done), and a next tick
#   from which rr_active_i comes before (rr_active_j or tree_done))
spec round_robin_fair = ctl not EF ((rr_done_1 and not (rr_active_2 or tree_done) and EX E[not (rr_active_2 or tree_done) U (rr_active_1 and not (rr_active_2 or tree_done))])
    or (rr_done_1 and not (rr_active_3 or tree_done) and EX E[not (rr_active_3 or tree_done) U (rr_active_1 and not (rr_active_3 or tree_done))])
    or (rr_done_1 and not (rr_active_4 or tree_done) and EX E[not (rr_active_4 or tree_done) U (rr_active_1 and not (rr_active_4 or tree_done))])
    or (rr_done_2 and not (rr_active_1 or tree_done) and EX E[not (rr_active_1 or tree_done) U (rr_active_2 and not (rr_active_1 or tree_done))])
    or (rr_done_2 and not (rr_active_3 or tree_done) and EX E[not (rr_active_3 or tree_done) U (rr_active_2 and not (rr_active_3 or tree_done))])
    or (rr_done_2 and not (rr_active_4 or tree_done) and EX E[not (rr_active_4 or tree_done) U (rr_active_2 and not (rr_active_4 or tree_done))])
    or (rr_done_3 and not (rr_active_1 or tree_done) and EX E[not (rr_active_1 or tree_done) U (rr_active_3 and not (rr_active_1 or tree_done))])
    or (rr_done_3 and not (rr_active_2 or tree_done) and EX E[not (rr_active_2 or tree_done) U (rr_active_3 and not (rr_active_2 or tree_done))])
    or (rr_done_3 and not (rr_active_4 or tree_done) and EX E[not (rr_active_4 or tree_done) U (rr_active_3 and not (rr_active_4 or tree_done))])
    or (rr_done_4 and not (rr_active_1 or tree_done) and EX E[not (rr_active_1 or tree_done) U (rr_active_4 and not (rr_active_1 or tree_done))])
    or (rr_done_4 and not (rr_active_2 or tree_done) and EX E[not (rr_active_2 or tree_done) U (rr_active_4 and not (rr_active_2 or tree_done))])
    or (rr_done_4 and not (rr_active_3 or tree_done) and EX E[not (rr_active_3 or tree_done) U (rr_active_4 and not (rr_active_3 or tree_done))]))
