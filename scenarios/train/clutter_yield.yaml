# Training only: scenarios/train/clutter.yaml with obstacles that wait while their next step would
# run into the robot (reaction: yield),
# for configs/train_yield.yaml (variant N in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): narrow passages and a few walkers, like S1 but
# on its own generated map.
base: clutter.yaml
name: train_clutter_yield
obstacles[0]:
  reaction: yield
