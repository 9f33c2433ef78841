# BARN-style world 4 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_04.yaml
name: barn_r025_world_04
robot: {radius_m: 0.25}
