# BARN-style world 1 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_01.yaml
name: barn_r025_world_01
robot: {radius_m: 0.25}
