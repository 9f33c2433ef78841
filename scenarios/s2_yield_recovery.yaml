# S2 with yielding obstacles (s2_yield.yaml, unchanged) and two navigation-stack
# features beyond the paper switched on, so that a robot and an obstacle waiting for each
# other can get out (docs/simulation.md, "Recovery"):
#   - recovery: after standing 2 s next to standing obstacles, replan around them;
#   - controller.ofmpc.ignore_receding: OFMPC (and Neural-OFMPC's base and shield) does not
#     slow for, or veto, motion away from an obstacle, so the robot can leave it.
# The same run seed gives the same map, start, goal and initial obstacles as s2_yield.yaml.
base: s2_yield.yaml
name: s2_yield_recovery
description: Warehouse aisles with moderate traffic crossing the route; the obstacles wait while their next step would run into the robot; a robot blocked next to standing obstacles replans around them, and OFMPC does not slow for obstacles it drives away from.
recovery:
  enabled: on
controller:
  ofmpc:
    ignore_receding: on
