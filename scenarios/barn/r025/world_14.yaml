# BARN-style world 14 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_14.yaml
name: barn_r025_world_14
robot: {radius_m: 0.25}
