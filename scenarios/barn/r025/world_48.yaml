# BARN-style world 48 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_48.yaml
name: barn_r025_world_48
robot: {radius_m: 0.25}
