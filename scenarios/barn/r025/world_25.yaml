# BARN-style world 25 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_25.yaml
name: barn_r025_world_25
robot: {radius_m: 0.25}
