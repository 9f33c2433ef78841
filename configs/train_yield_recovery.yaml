# Variant P (docs/experiments/neural_ofmpc_study.md): configs/train_yield.yaml (variant N) on training scenarios
# with the recovery and OFMPC's ignore_receding on, as scenarios/s*_yield_recovery.yaml.
# `ofnav train --config configs/train_yield_recovery.yaml --seed 1 --out DIR`.
base: train.yaml
scenarios:                   # training scenarios only; evaluation scenarios are never used
  - ../scenarios/train/clutter_yield_recovery.yaml
  - ../scenarios/train/traffic_yield_recovery.yaml
  - ../scenarios/train/dense_yield_recovery.yaml
