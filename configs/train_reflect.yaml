# Variant M (docs/experiments/neural_ofmpc_study.md): configs/train.yaml on the training scenarios with obstacles
# that bounce off the robot. `ofnav train --config configs/train_reflect.yaml --seed 1 --out DIR`.
base: train.yaml
scenarios:                   # training scenarios only; evaluation scenarios are never used
  - ../scenarios/train/clutter_reflect.yaml
  - ../scenarios/train/traffic_reflect.yaml
  - ../scenarios/train/dense_reflect.yaml
