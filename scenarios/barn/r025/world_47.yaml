# BARN-style world 47 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_47.yaml
name: barn_r025_world_47
robot: {radius_m: 0.25}
