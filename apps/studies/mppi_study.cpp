// The measurements behind MPPI's documented departures from Nav2
// (docs/experiments/controller_studies.md, "MPPI: the departures from Nav2"):
//   1. cruise speed on an empty straight path at Nav2's defaults, with gamma = 0 and with a
//      path-follow weight of 20 (the gamma term's drag);
//   2. how far from the goal MPPI stalls on paths that end in a turn, with the path-angle
//      critic's threshold_to_consider at Nav2's 0.5 m and at ofnav's 0.
// Deterministic (seed 1); prints plain text. Run: build/ofnav_mppi_study
#include <cstdio>
#include <initializer_list>

#include "ofnav/control/mppi.hpp"

namespace {

using namespace ofnav;

// Mean commanded speed over 10-20 s on an 36 m straight path in an empty 40 m x 12 m plane.
double cruiseSpeed(const MppiParams& p) {
  const OccupancyGrid g(200, 60, 0.2);
  const DistanceField f(g, {UnknownCells::Occupied, false});
  const ReferencePath path({{2.0, 6.0}, {38.0, 6.0}});
  Mppi m(f, UnicycleLimits{}, 0.12, 0.05, 1, p);
  m.reset(path);
  Pose2 pose{2.0, 6.0, 0.0};
  UnicycleCommand prev{};
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 400; ++k) {
    prev = m.compute({pose, prev, {}}).command;
    pose = integrateArc(pose, prev, 0.05);
    if (k >= 200) sum += prev.v, ++n;
  }
  return sum / n;
}

// Distance to the goal after 60 s on the path (2,6) -> (10,6) -> (10, 6 + side), or 0 once
// the robot rests within the 0.2 m goal tolerance.
double finalTurnGap(double side, double path_angle_threshold) {
  const OccupancyGrid g(200, 60, 0.2);
  const DistanceField f(g, {UnknownCells::Occupied, false});
  const ReferencePath path({{2.0, 6.0}, {10.0, 6.0}, {10.0, 6.0 + side}});
  MppiParams p;
  p.path_angle.threshold_to_consider = path_angle_threshold;
  Mppi m(f, UnicycleLimits{}, 0.12, 0.05, 1, p);
  m.reset(path);
  Pose2 pose{2.0, 6.0, 0.0};
  UnicycleCommand prev{};
  double d = 0.0;
  for (int k = 0; k < 1200; ++k) {
    prev = m.compute({pose, prev, {}}).command;
    pose = integrateArc(pose, prev, 0.05);
    d = (Vec2(pose.x, pose.y) - path.goal()).norm();
    if (d < 0.2 && prev.v < 0.01) return 0.0;
  }
  return d;
}

}  // namespace

int main() {
  MppiParams defaults;
  MppiParams no_gamma;
  no_gamma.gamma = 0.0;
  MppiParams strong_follow;
  strong_follow.path_follow.weight = 20.0;
  std::printf("cruise speed on an empty straight path (mean v over 10-20 s):\n");
  std::printf("  Nav2 defaults              %.3f m/s\n", cruiseSpeed(defaults));
  std::printf("  gamma = 0                  %.3f m/s\n", cruiseSpeed(no_gamma));
  std::printf("  path_follow.weight = 20    %.3f m/s\n", cruiseSpeed(strong_follow));
  std::printf("distance left to the goal after 60 s on a path ending in a turn (0 = reached):\n");
  std::printf("  side [m]   threshold 0.5 (Nav2)   threshold 0 (ofnav)\n");
  for (double side : {1.0, 0.3, -2.0, 0.6}) {
    std::printf("  %6.1f     %8.2f m             %8.2f m\n", side, finalTurnGap(side, 0.5),
                finalTurnGap(side, 0.0));
  }
  return 0;
}
