# BARN-style world 23 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_23.yaml
name: barn_r025_world_23
robot: {radius_m: 0.25}
