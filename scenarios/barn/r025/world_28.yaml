# BARN-style world 28 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_28.yaml
name: barn_r025_world_28
robot: {radius_m: 0.25}
