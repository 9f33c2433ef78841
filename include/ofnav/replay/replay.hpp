// The episode replay: one self-contained HTML page (web/replay.html, embedded at build time)
// with the map, the reference paths and every traced step (pose, command, status, the
// controller's diagnostics, obstacles) of one or more runs of the same episode, to scrub in a
// browser. docs/replay.md describes the page and the data format.
#pragma once

#include <string>
#include <vector>

#include "ofnav/map/occupancy_grid.hpp"
#include "ofnav/sim/episode.hpp"

namespace ofnav::replay {

/// One configuration's run of the episode; `episode` must carry its trace.
struct ReplayRun {
  std::string name;   ///< "improved-astar+ofnav-mpc"
  std::string label;  ///< shown in the legend ("Improved A*-ofnav-mpc")
  const EpisodeResult* episode = nullptr;
};

struct ReplayScene {
  std::string title;
  Pose2 start{};
  Vec2 goal{0.0, 0.0};
  double dt = 0.05;
  double robot_radius_m = 0.12;
  double goal_tolerance_m = 0.2;
  double speed_max_mps = 1.0;  ///< the top of the speed colour scale
  /// How far ahead the page draws the command's arc and the obstacles' constant-velocity
  /// prediction [s].
  double horizon_s = 2.0;

  /// The scene of an episode: its start, goal, period, robot and top speed.
  static ReplayScene of(const EpisodeConfig& episode, std::string title);
};

/// The data the page replays, as JSON (format version 1, docs/replay.md): positions in mm,
/// headings in 1e-4 rad, commands in mm/s and mrad/s, obstacle velocities in cm/s, each as
/// integer deltas along time (null where a value is not finite). Throws std::invalid_argument when a run has no episode.
std::string replayJson(const OccupancyGrid& grid, const ReplayScene& scene,
                       const std::vector<ReplayRun>& runs);

/// The page: web/replay.html with replayJson() inlined.
std::string replayHtml(const OccupancyGrid& grid, const ReplayScene& scene,
                       const std::vector<ReplayRun>& runs);

}  // namespace ofnav::replay
