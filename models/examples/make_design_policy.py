"""Write design_drone.policy.csv: a shortest-path policy (BFS, 1-cell moves) for design_drone.bt.

A destination on an obstacle is unreachable: the policy stays."""
from collections import deque

N = 10
OBST = {(0, 1), (0, 3), (1, 1), (2, 4), (3, 0), (3, 3), (4, 1), (4, 3)}
MOVES = {"left": (-1, 0), "right": (1, 0), "up": (0, 1), "down": (0, -1)}

rows = ["x,y,goal_x,goal_y,move"]
for gx in range(N):
    for gy in range(N):
        dist = {(gx, gy): 0}
        q = deque([(gx, gy)])
        while q:
            c = q.popleft()
            for dx, dy in MOVES.values():
                n = (c[0] + dx, c[1] + dy)
                if 0 <= n[0] < N and 0 <= n[1] < N and n not in OBST and n not in dist:
                    dist[n] = dist[c] + 1
                    q.append(n)
        for x in range(N):
            for y in range(N):
                best = "stay"
                if (gx, gy) not in OBST and (x, y) in dist and dist[(x, y)] > 0:
                    for name, (dx, dy) in MOVES.items():
                        n = (x + dx, y + dy)
                        if dist.get(n, 10**9) == dist[(x, y)] - 1:
                            best = name
                            break
                rows.append(f"{x},{y},{gx},{gy},{best}")
open(__file__.replace("make_design_policy.py", "design_drone.policy.csv"), "w").write("\n".join(rows) + "\n")
