# Training only: scenarios/train/dense.yaml with OFMPC's ignore_receding option on
# (docs/simulation.md), for configs/train_receding.yaml (variant O in docs/neural_ofmpc.md).
# Never used for evaluation.
# Training scenario (never used for evaluation): dense mixed traffic, like S3 but on its own
# generated map.
name: train_dense_receding
map:
  generator: {kind: random, width_m: 30, height_m: 20, resolution: 0.2, seed: 103, density: 0.08}
start_goal: {mode: sampled, min_clearance_m: 0.5, min_distance_m: 15.0}
obstacles:
  - {name: linear, model: linear, count: 8, speed_mps: [0.2, 0.5], radius_m: 0.25,
     spawn: {keep_out_m: 2.0}}
  - {name: walkers, model: random_walk, count: 8, speed_mps: [0.2, 0.5], radius_m: 0.25,
     spawn: {keep_out_m: 2.0}}

controller:
  ofmpc:
    ignore_receding: on
