# BARN-style world 32 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_32.yaml
name: barn_r025_world_32
robot: {radius_m: 0.25}
