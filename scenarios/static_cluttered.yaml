# static_cluttered — the planner comparison in isolation (used by the statistical test).
# Intent: no dynamic obstacles, so any difference between A*-OFMPC and Improved A*-OFMPC comes
# from the reference path alone: on the bundled cluttered map (30 m x 20 m, 16 % random
# blocks) plain A*'s corner-hugging staircase against Improved A*'s safety-weighted,
# key-turning-node path. Dynamic obstacles would add collisions that do not depend on the
# planner and blur the comparison (S1-S3 have them).
name: static_cluttered
description: Bundled cluttered map, sampled 15 m routes, no dynamic obstacles.
map:
  file: ../maps/cluttered.yaml
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
