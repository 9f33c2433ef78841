# BARN-style world 20 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_20.yaml
name: barn_r025_world_20
robot: {radius_m: 0.25}
