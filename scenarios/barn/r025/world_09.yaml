# BARN-style world 9 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_09.yaml
name: barn_r025_world_09
robot: {radius_m: 0.25}
