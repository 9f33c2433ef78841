# BARN-style world 36 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_36.yaml
name: barn_r025_world_36
robot: {radius_m: 0.25}
