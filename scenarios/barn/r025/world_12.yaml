# BARN-style world 12 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_12.yaml
name: barn_r025_world_12
robot: {radius_m: 0.25}
