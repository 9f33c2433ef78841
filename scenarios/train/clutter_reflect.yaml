# Training only: scenarios/train/clutter.yaml with obstacles that bounce off the robot (reaction: reflect),
# for configs/train_reflect.yaml (variant M in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): narrow passages and a few walkers, like S1 but
# on its own generated map.
base: clutter.yaml
name: train_clutter_reflect
obstacles[0]:
  reaction: reflect
