# BARN-style world 37 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_37.yaml
name: barn_r025_world_37
robot: {radius_m: 0.25}
