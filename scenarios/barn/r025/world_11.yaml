# BARN-style world 11 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_11.yaml
name: barn_r025_world_11
robot: {radius_m: 0.25}
