# BARN-style world 18 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_18.yaml
name: barn_r025_world_18
robot: {radius_m: 0.25}
