# BARN-style world 29 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_29.yaml
name: barn_r025_world_29
robot: {radius_m: 0.25}
