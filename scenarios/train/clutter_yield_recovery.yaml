# Training only: scenarios/train/clutter_yield.yaml with the recovery and OFMPC's ignore_receding
# on (as scenarios/s*_yield_recovery.yaml), for configs/train_yield_recovery.yaml (variant P
# in docs/neural_ofmpc.md). Never used for evaluation.
name: train_clutter_yield_recovery
map:
  generator: {kind: random, width_m: 30, height_m: 20, resolution: 0.2, seed: 101, density: 0.18}
start_goal: {mode: sampled, min_clearance_m: 0.5, min_distance_m: 15.0}
obstacles:
  - {name: walkers, model: random_walk, reaction: yield, count: 4, speed_mps: [0.2, 0.5], radius_m: 0.25,
     spawn: {keep_out_m: 2.0}}
recovery:
  enabled: on
controller:
  ofmpc:
    ignore_receding: on
