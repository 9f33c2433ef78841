# Training only: scenarios/train/traffic.yaml with OFMPC's ignore_receding option on
# (docs/simulation.md), for configs/train_receding.yaml (variant O in docs/experiments/neural_ofmpc_study.md).
# Never used for evaluation.
# Training scenario (never used for evaluation): traffic crossing the route in aisles, like S2
# but on its own generated warehouse.
base: traffic.yaml
name: train_traffic_receding
controller:
  ofmpc:
    ignore_receding: on
