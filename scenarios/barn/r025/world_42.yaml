# BARN-style world 42 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_42.yaml
name: barn_r025_world_42
robot: {radius_m: 0.25}
