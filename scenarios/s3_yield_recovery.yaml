# S3 with yielding obstacles (s3_yield.yaml, unchanged) and two navigation-stack
# features beyond the paper switched on, so that a robot and an obstacle waiting for each
# other can get out (docs/simulation.md, "Recovery"):
#   - recovery: after standing 2 s next to standing obstacles, replan around them;
#   - controller.ofmpc.ignore_receding: OFMPC (and Neural-OFMPC's base and shield) does not
#     slow for, or veto, motion away from an obstacle, so the robot can leave it.
# The same run seed gives the same map, start, goal and initial obstacles as s3_yield.yaml.
name: s3_yield_recovery
description: Cluttered generated map with dense linear and random-walk traffic; the obstacles wait while their next step would run into the robot; a robot blocked next to standing obstacles replans around them, and OFMPC does not slow for obstacles it drives away from.
map:
  generator:
    kind: random
    width_m: 30
    height_m: 20
    resolution: 0.2
    seed: 21
    density: 0.10
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: linear
    model: linear
    reaction: yield
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
  - name: walkers
    model: random_walk
    reaction: yield
    count: 8
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
recovery:
  enabled: on
controller:
  ofmpc:
    ignore_receding: on
