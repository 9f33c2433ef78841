# BARN-style world 44 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_44.yaml
name: barn_r025_world_44
robot: {radius_m: 0.25}
