# BARN-style world 33 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_33.yaml
name: barn_r025_world_33
robot: {radius_m: 0.25}
