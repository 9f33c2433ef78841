# Training only: scenarios/train/dense.yaml with obstacles that bounce off the robot (reaction: reflect),
# for configs/train_reflect.yaml (variant M in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): dense mixed traffic, like S3 but on its own
# generated map.
base: dense.yaml
name: train_dense_reflect
obstacles[0]:
  reaction: reflect
obstacles[1]:
  reaction: reflect
