# BARN-style world 41 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_41.yaml
name: barn_r025_world_41
robot: {radius_m: 0.25}
