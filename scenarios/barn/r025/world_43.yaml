# BARN-style world 43 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_43.yaml
name: barn_r025_world_43
robot: {radius_m: 0.25}
