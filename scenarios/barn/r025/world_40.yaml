# BARN-style world 40 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_40.yaml
name: barn_r025_world_40
robot: {radius_m: 0.25}
