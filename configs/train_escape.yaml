# The escape teacher (issue 18; docs/experiments/evasion.md#the-teacher): the shipped training
# configuration with the hybrid expert screening by ofnav-mpc's escape layer, a 4 s horizon that
# sees an obstacle walk into a stop, and its escapes when nothing else is clear.
# `ofnav train --config configs/train_escape.yaml --seed 1 --out models/escape_teacher` trains
# the model shipped beside the paper's.
base: train.yaml
expert:
  screening: escape
