# S1 with obstacles that react to the robot (reaction: reflect): everything else is
# s1.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
base: s1.yaml
name: s1_reflect
description: Cluttered static map with narrow passages and a few dynamic obstacles; the obstacles bounce off the robot as they bounce off the walls.
obstacles[0]:
  reaction: reflect
