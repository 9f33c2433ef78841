# BARN-style world 26 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_26.yaml
name: barn_r025_world_26
robot: {radius_m: 0.25}
