# A 100 m x 100 m floor at 0.05 m/cell (2000 x 2000 = 4 M cells): rooms joined by doors, six
# people walking at random. Used by the large-map benchmarks (docs/experiments/benchmarks.md).
name: rooms_100m
description: Generated 100 m x 100 m floor of rooms at 0.05 m/cell (4 M cells) with six walkers.
map:
  generator:
    kind: rooms
    width_m: 100
    height_m: 100
    resolution: 0.05
    seed: 3
    room_min_m: 6.0
    door_width_m: 1.2
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 30.0
obstacles:
  - name: walkers
    model: random_walk
    count: 6
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
