# Training only: scenarios/train/traffic.yaml with OFMPC's ignore_receding option on
# (docs/simulation.md), for configs/train_receding.yaml (variant O in docs/neural_ofmpc.md).
# Never used for evaluation.
# Training scenario (never used for evaluation): traffic crossing the route in aisles, like S2
# but on its own generated warehouse.
name: train_traffic_receding
map:
  generator: {kind: corridors, width_m: 30, height_m: 20, resolution: 0.2, seed: 102}
start_goal: {mode: sampled, min_clearance_m: 0.5, min_distance_m: 15.0}
obstacles:
  - {name: crossers, model: linear, count: 6, speed_mps: [0.2, 0.5], radius_m: 0.25,
     heading: crossing, spawn: {near_route_m: 3.0, keep_out_m: 2.0}}
  - {name: walkers, model: random_walk, count: 3, speed_mps: [0.2, 0.5], radius_m: 0.25,
     spawn: {keep_out_m: 2.0}}

controller:
  ofmpc:
    ignore_receding: on
