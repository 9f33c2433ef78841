# Training only: scenarios/train/traffic.yaml with obstacles that wait while their next step would
# run into the robot (reaction: yield),
# for configs/train_yield.yaml (variant N in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): traffic crossing the route in aisles, like S2
# but on its own generated warehouse.
base: traffic.yaml
name: train_traffic_yield
obstacles[0]:
  reaction: yield
obstacles[1]:
  reaction: yield
