# BARN-style world 46 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_46.yaml
name: barn_r025_world_46
robot: {radius_m: 0.25}
