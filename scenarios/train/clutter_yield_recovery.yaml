# Training only: scenarios/train/clutter_yield.yaml with the recovery and OFMPC's ignore_receding
# on (as scenarios/s*_yield_recovery.yaml), for configs/train_yield_recovery.yaml (variant P
# in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
base: clutter_yield.yaml
name: train_clutter_yield_recovery
recovery:
  enabled: on
controller:
  ofmpc:
    ignore_receding: on
