# BARN-style world 45 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_45.yaml
name: barn_r025_world_45
robot: {radius_m: 0.25}
