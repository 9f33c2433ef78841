# S1 with obstacles that react to the robot (reaction: yield): everything else is
# s1.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
name: s1_yield
description: Cluttered static map with narrow passages and a few dynamic obstacles; the obstacles wait while their next step would run into the robot.
map:
  generator:
    kind: random
    width_m: 30
    height_m: 20
    resolution: 0.2   # paper §VIII
    seed: 3
    density: 0.22
dt: 0.05
max_steps: 12000
goal_tolerance_m: 0.2
robot:
  radius_m: 0.12
  v_max: 1.0
  omega_max: 0.3490658503988659   # 20 deg/s
start_goal:
  mode: sampled
  min_clearance_m: 0.5
  min_distance_m: 15.0
obstacles:
  - name: walkers
    model: random_walk
    reaction: yield
    count: 3
    speed_mps: [0.2, 0.5]
    radius_m: 0.25
    spawn:
      keep_out_m: 2.0
