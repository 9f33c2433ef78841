# BARN-style world 16 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_16.yaml
name: barn_r025_world_16
robot: {radius_m: 0.25}
