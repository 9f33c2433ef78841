# BARN-style world 0 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_00.yaml
name: barn_r025_world_00
robot: {radius_m: 0.25}
