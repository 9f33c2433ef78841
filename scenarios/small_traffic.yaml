# small_traffic — a small, quick scenario for the statistical test of the shipped Neural-OFMPC
# model (tests/eval: NeuralOfmpcClaim). Fixed before the model was evaluated on it; not used in
# training. A 16 m x 10 m generated map at 8 % clutter, 3 linear obstacles crossing the route
# and 3 random walkers at the paper's 0.2-0.5 m/s.
name: small_traffic
description: Small generated map with crossing and random-walk traffic.
map:
  generator:
    kind: random
    width_m: 16
    height_m: 10
    resolution: 0.2
    seed: 5
    density: 0.08
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 9.0
obstacles:
  - name: crossers
    model: linear
    count: 3
    heading: crossing
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      near_route_m: 2.0
      keep_out_m: 1.5
  - name: walkers
    model: random_walk
    count: 3
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 1.5
