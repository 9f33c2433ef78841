# S1 with yielding obstacles (s1_yield.yaml, unchanged) and a navigation-stack feature
# beyond the paper switched on, so that a robot and an obstacle waiting for each other can
# get out (docs/simulation.md, "Recovery"): after standing 2 s next to standing obstacles,
# the robot replans around them.
# The same run seed gives the same map, start, goal and initial obstacles as s1_yield.yaml.
base: s1_yield.yaml
name: s1_yield_recovery
description: Cluttered static map with narrow passages and a few dynamic obstacles; the obstacles wait while their next step would run into the robot; a robot blocked next to standing obstacles replans around them.
recovery:
  enabled: on
