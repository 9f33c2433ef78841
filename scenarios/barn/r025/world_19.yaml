# BARN-style world 19 at robot radius 0.25 m (scripts/make-barn-set.sh).
base: ../world_19.yaml
name: barn_r025_world_19
robot: {radius_m: 0.25}
