# Training only: scenarios/train/dense.yaml with OFMPC's ignore_receding option on
# (docs/simulation.md), for configs/train_receding.yaml (variant O in docs/experiments/neural_ofmpc_study.md).
# Never used for evaluation.
# Training scenario (never used for evaluation): dense mixed traffic, like S3 but on its own
# generated map.
base: dense.yaml
name: train_dense_receding
controller:
  ofmpc:
    ignore_receding: on
