# BARN-style world 10 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_10.yaml
name: barn_r025_world_10
robot: {radius_m: 0.25}
