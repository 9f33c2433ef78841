# S2 with obstacles that react to the robot (reaction: reflect): everything else is
# s2.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
base: s2.yaml
name: s2_reflect
description: Warehouse aisles with moderate traffic crossing the route; the obstacles bounce off the robot as they bounce off the walls.
obstacles[0]:
  reaction: reflect
obstacles[1]:
  reaction: reflect
