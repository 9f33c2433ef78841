# plaza — a stand-in for recorded pedestrians in an open area (issue 18's held-out traffic).
# Intent: what the ETH/UCY recordings look like to a robot, built from their published
# statistics rather than from any recording: an open 15 m x 13 m area, about 30 people in view
# at once, walking at 0.5-1.5 m/s (up to half again the robot's top speed of 1 m/s), none of
# them reacting to the robot. Most walk straight across (linear, any heading; at the edge of
# the area they turn back, which keeps the count constant where real people leave and others
# arrive); the others wander and change direction (random walk, the default turning process).
# Fixed before any evaluation on it (one run was drawn to check the picture), and not tuned to
# any controller.
name: plaza
description: Open 15 x 13 m area with 30 non-reacting pedestrians at 0.5-1.5 m/s.
map:
  generator:
    kind: random
    width_m: 15
    height_m: 13
    resolution: 0.1
    seed: 1
    density: 0
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 10.0
obstacles:
  - name: walkers
    model: linear
    count: 20
    heading: uniform
    speed_mps: [0.5, 1.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 1.5
  - name: wanderers
    model: random_walk
    count: 10
    speed_mps: [0.5, 1.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 1.5
