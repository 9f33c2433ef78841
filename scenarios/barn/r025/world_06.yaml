# BARN-style world 6 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_06.yaml
name: barn_r025_world_06
robot: {radius_m: 0.25}
