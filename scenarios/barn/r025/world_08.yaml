# BARN-style world 8 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_08.yaml
name: barn_r025_world_08
robot: {radius_m: 0.25}
