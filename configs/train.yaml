# Neural-OFMPC training (paper §VI; docs/neural_ofmpc.md). `ofnav train --config
# configs/train.yaml --seed 1 --out models/` trains the shipped model.
episodes: 50                 # learning episodes (paper §VI-B)
max_steps: 3000              # per learning episode (150 s at 20 Hz)
seed: 1                      # --seed overrides it
planner: improved-astar      # reference paths from Improved A* (paper §VI-B)
scenarios:                   # training scenarios only; evaluation scenarios are never used
  - ../scenarios/train/clutter.yaml
  - ../scenarios/train/traffic.yaml
  - ../scenarios/train/dense.yaml
expert:                      # the hybrid expert (paper §VI-A, eq. 15-16)
  alphas: [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
  omega_candidates: 11       # delta_omega evenly across [-omega_max, omega_max]
  horizon_steps: 20          # 1 s at 20 Hz
  screening: contact         # multi-step collision check (contact | dsafe)
  contact_margin_m: 0.1
  dwell_steps: 0             # stand-still check after the stop; measured no gain
                             # (docs/experiments/neural_ofmpc_study.md)
  lateral_scale_m: 0.5
  w_tracking: 1.0
  w_clearance: 1.0
  w_smoothness: 0.1
  w_progress: 3.0            # chosen on the training scenarios
                             # (docs/experiments/neural_ofmpc_study.md)
weights:                     # per-sample weights of the Huber loss (eq. 17)
  critical: 2.0
  manoeuvre: 1.0
  manoeuvre_beta: 0.25
  manoeuvre_omega_fraction: 0.25
trainer:                     # paper §VI-B
  epochs: 20
  batch_size: 64
  learning_rate: 0.001
  validation_fraction: 0.2
  huber_delta: 0.2
neural:                      # the policy's controller (docs/neural_ofmpc.md)
  shield:
    horizon_steps: 3
  features:
    set: lookahead           # entries 0 and 11: stop and go gaps (docs/neural_ofmpc.md)
