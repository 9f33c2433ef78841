# BARN-style world 49 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_49.yaml
name: barn_r025_world_49
robot: {radius_m: 0.25}
