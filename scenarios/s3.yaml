# S3 — dense mixed traffic in clutter.
# Intent: the hardest setting: a generated 30 m x 20 m map at 10 % clutter (so the traffic has
# room to move) with 16 obstacles, half linear (reflecting) and half random walkers, at the
# paper's 0.2-0.5 m/s. Expect collisions and timeouts for every configuration: OFMPC only
# slows and stops, it never swerves (paper §IV), so this scenario measures how often stopping
# is enough.
name: s3
description: Cluttered generated map with dense linear and random-walk traffic.
map:
  generator:
    kind: random
    width_m: 30
    height_m: 20
    resolution: 0.2
    seed: 21
    density: 0.10
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: linear
    model: linear
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
  - name: walkers
    model: random_walk
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
