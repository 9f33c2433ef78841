# BARN-style world 35 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_35.yaml
name: barn_r025_world_35
robot: {radius_m: 0.25}
