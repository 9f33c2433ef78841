# S3 with obstacles that react to the robot (reaction: yield): everything else is
# s3.yaml's, so the same run seed gives the same map, start, goal and initial obstacles.
# The paper does not say whether its obstacles can walk into a robot that stands still;
# every failure it reports is a timeout. docs/scenarios.md compares the three readings.
base: s3.yaml
name: s3_yield
description: Cluttered generated map with dense linear and random-walk traffic; the obstacles wait while their next step would run into the robot.
obstacles[0]:
  reaction: yield
obstacles[1]:
  reaction: yield
