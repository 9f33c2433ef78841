# BARN-style world 2 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_02.yaml
name: barn_r025_world_02
robot: {radius_m: 0.25}
