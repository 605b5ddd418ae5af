# The drone specs, shared by every models/drone_*.bt: each model says
#   import specs "../specs/drone.spec"
# (scripts/gen_drone.py writes that line). The specs are checked against the
# model that imports them: they name its OBSTACLES constant, its x, y, goal_x,
# goal_y variables and its at_goal check.

# the drone never stands on an obstacle (before any tick)
spec safety   = invariant not ((x, y) in OBSTACLES)

# the drone reaches every destination it keeps (or finds out it is an obstacle) infinitely often
spec liveness = ltl G F (success(at_goal) or (goal_x, goal_y) in OBSTACLES)

# the same property in CTL (A G F p = AG AF p for a condition p); NuSMV checks it about 10x faster
spec liveness_ctl = ctl AG AF (success(at_goal) or (goal_x, goal_y) in OBSTACLES)
