# A site-sized warehouse: 39 m x 39 m at 0.03 m/cell (1300 x 1300 = 1.69 M cells, the size and
# resolution of Nav2's warehouse example map), blocks of shelving between 1.2 m aisles, six people
# walking at random. Used by the large-map benchmarks (docs/experiments/benchmarks.md).
name: site_warehouse
description: Generated 39 m x 39 m warehouse at 0.03 m/cell (1.69 M cells) with six walkers.
map:
  generator:
    kind: corridors
    width_m: 39
    height_m: 39
    resolution: 0.03
    seed: 5
    corridor_width_m: 1.6
    block_m: 3.0
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 20.0
obstacles:
  - name: walkers
    model: random_walk
    count: 6
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
