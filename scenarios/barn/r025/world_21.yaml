# BARN-style world 21 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_21.yaml
name: barn_r025_world_21
robot: {radius_m: 0.25}
