# BARN-style world 24 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_24.yaml
name: barn_r025_world_24
robot: {radius_m: 0.25}
