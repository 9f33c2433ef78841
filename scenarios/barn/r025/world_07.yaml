# BARN-style world 7 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_07.yaml
name: barn_r025_world_07
robot: {radius_m: 0.25}
