# BARN-style world 30 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_30.yaml
name: barn_r025_world_30
robot: {radius_m: 0.25}
