# BARN-style world 31 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_31.yaml
name: barn_r025_world_31
robot: {radius_m: 0.25}
