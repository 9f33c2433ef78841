# BARN-style world 3 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_03.yaml
name: barn_r025_world_03
robot: {radius_m: 0.25}
