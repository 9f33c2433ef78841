# BARN-style world 15 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_15.yaml
name: barn_r025_world_15
robot: {radius_m: 0.25}
