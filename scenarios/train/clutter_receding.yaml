# Training only: scenarios/train/clutter.yaml with OFMPC's ignore_receding option on
# (docs/simulation.md), for configs/train_receding.yaml (variant O in docs/experiments/neural_ofmpc_study.md).
# Never used for evaluation.
# Training scenario (never used for evaluation): narrow passages and a few walkers, like S1 but
# on its own generated map.
base: clutter.yaml
name: train_clutter_receding
controller:
  ofmpc:
    ignore_receding: on
