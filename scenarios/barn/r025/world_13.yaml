# BARN-style world 13 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_13.yaml
name: barn_r025_world_13
robot: {radius_m: 0.25}
