# Training only: scenarios/train/traffic.yaml with obstacles that bounce off the robot (reaction: reflect),
# for configs/train_reflect.yaml (variant M in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): traffic crossing the route in aisles, like S2
# but on its own generated warehouse.
base: traffic.yaml
name: train_traffic_reflect
obstacles[0]:
  reaction: reflect
obstacles[1]:
  reaction: reflect
