# BARN-style world 38 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_38.yaml
name: barn_r025_world_38
robot: {radius_m: 0.25}
