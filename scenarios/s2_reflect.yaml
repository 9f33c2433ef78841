# S2 with obstacles that react to the robot (reaction: reflect): everything else is
# s2.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
name: s2_reflect
description: Warehouse aisles with moderate traffic crossing the route; the obstacles bounce off the robot as they bounce off the walls.
map:
  file: ../maps/warehouse.yaml
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: crossers
    model: linear
    reaction: reflect
    count: 5
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    heading: crossing
    crossing_spread_deg: 30
    spawn:
      near_route_m: 3.0
      keep_out_m: 2.0
  - name: walkers
    model: random_walk
    reaction: reflect
    count: 3
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
