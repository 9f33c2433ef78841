# BARN-style world 39 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_39.yaml
name: barn_r025_world_39
robot: {radius_m: 0.25}
