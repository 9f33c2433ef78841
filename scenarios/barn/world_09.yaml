# BARN-style world 9 of 50 (scripts/make-barn-set.sh; docs/scenarios.md#barn-style-worlds).
name: barn_world_09
description: BARN-style world 9, fill 0.2220, smoothing 2; no moving obstacles.
map:
  generator: {kind: barn, seed: 10, resolution: 0.05, fill_fraction: 0.2220, smoothing_iterations: 2, path_radius_m: 0.25}
start_goal: {mode: fixed, start: [2.25, 1.0, 90], goal: [2.25, 11.0]}
goal_tolerance_m: 1.0   # BARN's success radius
max_steps: 2000         # 100 s at 20 Hz
