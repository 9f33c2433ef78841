# Variant O (docs/experiments/neural_ofmpc_study.md): configs/train.yaml on the training scenarios with OFMPC's
# ignore_receding option on (docs/simulation.md). `ofnav train --config configs/train_receding.yaml --seed 1 --out DIR`.
base: train.yaml
scenarios:                   # training scenarios only; evaluation scenarios are never used
  - ../scenarios/train/clutter_receding.yaml
  - ../scenarios/train/traffic_receding.yaml
  - ../scenarios/train/dense_receding.yaml
