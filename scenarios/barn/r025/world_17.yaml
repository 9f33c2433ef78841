# BARN-style world 17 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_17.yaml
name: barn_r025_world_17
robot: {radius_m: 0.25}
