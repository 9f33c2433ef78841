# Training only: scenarios/train/dense.yaml with obstacles that wait while their next step would
# run into the robot (reaction: yield),
# for configs/train_yield.yaml (variant N in docs/experiments/neural_ofmpc_study.md). Never used for evaluation.
# Training scenario (never used for evaluation): dense mixed traffic, like S3 but on its own
# generated map.
base: dense.yaml
name: train_dense_yield
obstacles[0]:
  reaction: yield
obstacles[1]:
  reaction: yield
