# BARN-style world 34 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_34.yaml
name: barn_r025_world_34
robot: {radius_m: 0.25}
