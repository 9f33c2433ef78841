# Variant N (docs/experiments/neural_ofmpc_study.md): configs/train.yaml on the training scenarios with obstacles
# that wait for the robot (reaction: yield). `ofnav train --config configs/train_yield.yaml --seed 1 --out DIR`.
base: train.yaml
scenarios:                   # training scenarios only; evaluation scenarios are never used
  - ../scenarios/train/clutter_yield.yaml
  - ../scenarios/train/traffic_yield.yaml
  - ../scenarios/train/dense_yield.yaml
