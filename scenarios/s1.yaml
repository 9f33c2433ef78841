# S1 — narrow passages, light traffic (paper §VIII, the Table I setting).
# Intent: the static map dominates. A generated 30 m x 20 m map with 22 % random blocks leaves
# many gaps barely wider than the robot. Plain A* hugs block corners through them; the robot
# (omega_max 20 deg/s) cannot turn that tightly, so it clips corners (collision_static) or
# stalls. Improved A*'s safety term and key turning nodes keep the route off the corners. A few
# random walkers at the paper's 0.2-0.5 m/s make the episodes dynamic without dominating them.
name: s1
description: Cluttered static map with narrow passages and a few dynamic obstacles.
map:
  generator:
    kind: random
    width_m: 30
    height_m: 20
    resolution: 0.2   # paper §VIII
    seed: 3
    density: 0.22
dt: 0.05
max_steps: 12000
goal_tolerance_m: 0.2
robot:
  radius_m: 0.12
  v_max: 1.0
  omega_max: 0.3490658503988659   # 20 deg/s
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: walkers
    model: random_walk
    count: 3
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
