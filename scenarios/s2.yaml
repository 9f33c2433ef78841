# S2 — moderate traffic across the route.
# Intent: the dynamic obstacles, not the walls, decide the outcome. The warehouse map has wide
# aisles (1.2 m) between storage blocks; linear obstacles start near the straight start->goal
# line and move across it (perpendicular, +- 30 deg), reflecting off the racks, so the robot
# meets several crossings per run. Random walkers add traffic that does not follow the aisles.
name: s2
description: Warehouse aisles with moderate traffic crossing the route.
map:
  file: ../maps/warehouse.yaml
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: crossers
    model: linear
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
    count: 3
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
