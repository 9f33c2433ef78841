# BARN-style world 5 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_05.yaml
name: barn_r025_world_05
robot: {radius_m: 0.25}
