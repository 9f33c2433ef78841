# S3 with obstacles that react to the robot (reaction: reflect): everything else is
# s3.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
name: s3_reflect
description: Cluttered generated map with dense linear and random-walk traffic; the obstacles bounce off the robot as they bounce off the walls.
map:
  generator:
    kind: random
    width_m: 30
    height_m: 20
    resolution: 0.2
    seed: 21
    density: 0.10
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: linear
    model: linear
    reaction: reflect
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
  - name: walkers
    model: random_walk
    reaction: reflect
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
