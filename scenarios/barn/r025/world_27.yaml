# BARN-style world 27 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_27.yaml
name: barn_r025_world_27
robot: {radius_m: 0.25}
