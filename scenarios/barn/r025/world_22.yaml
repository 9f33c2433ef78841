# BARN-style world 22 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_22.yaml
name: barn_r025_world_22
robot: {radius_m: 0.25}
