// The replay page's data: quantised delta coding, non-finite values, and the size of a long,
// crowded episode (issue: under about 5 MB for 600 s with 30 obstacles).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "ofnav/random/rng.hpp"
#include "ofnav/replay/replay.hpp"

using ofnav::EpisodeResult;
using ofnav::ObstacleState;
using ofnav::TraceStep;

namespace {

/// Sums the integer deltas of a column and scales them back (null is NaN, the sum unchanged).
std::vector<double> undelta(const nlohmann::json& list, double scale) {
  std::vector<double> out;
  long long acc = 0;
  for (const auto& v : list) {
    if (v.is_null()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    acc += v.get<long long>();
    out.push_back(acc / scale);
  }
  return out;
}

/// The same for a step-major [k][j] list of `columns` columns, each column on its own.
std::vector<double> undeltaColumns(const nlohmann::json& list, std::size_t columns, double scale) {
  std::vector<double> out(list.size());
  for (std::size_t j = 0; j < columns; ++j) {
    nlohmann::json column = nlohmann::json::array();
    for (std::size_t k = j; k < list.size(); k += columns) column.push_back(list[k]);
    const std::vector<double> values = undelta(column, scale);
    for (std::size_t k = 0; k < values.size(); ++k) out[k * columns + j] = values[k];
  }
  return out;
}

/// `steps` steps of a robot driving a circle among `m` random walkers at 0.5-1.5 m/s in a
/// 15 x 13 m square (the plaza stand-in's shape), seeded.
EpisodeResult crowdedEpisode(int steps, int m) {
  EpisodeResult e;
  ofnav::Rng rng(7);
  std::vector<ObstacleState> obstacles(static_cast<std::size_t>(m));
  for (auto& o : obstacles) {
    o.position = {rng.uniform(0.0, 15.0), rng.uniform(0.0, 13.0)};
    const double heading = rng.uniform(0.0, 6.283185307179586), speed = rng.uniform(0.5, 1.5);
    o.velocity = {speed * std::cos(heading), speed * std::sin(heading)};
    o.radius = 0.3;
  }
  for (int k = 0; k < steps; ++k) {
    TraceStep s;
    s.t = k * 0.05;
    s.pose = {7.5 + 4.0 * std::cos(0.01 * k), 6.5 + 4.0 * std::sin(0.01 * k), 0.01 * k + 1.57};
    s.command = {0.4, 0.2};
    s.diagnostics = {{"threat", 0.0}, {"escaped", 0.0}, {"contact_s", 1.25}};
    for (auto& o : obstacles) {
      const double turn = rng.uniform(-0.1, 0.1), c = std::cos(turn), sn = std::sin(turn);
      o.velocity = {c * o.velocity.x() - sn * o.velocity.y(), sn * o.velocity.x() + c * o.velocity.y()};
      o.position += 0.05 * o.velocity;
    }
    s.obstacles = obstacles;
    e.trace.push_back(std::move(s));
  }
  e.final_pose = e.trace.back().pose;
  e.final_obstacles = obstacles;
  e.reference.waypoints = {{1.0, 1.0}, {14.0, 12.0}};
  return e;
}

}  // namespace

TEST(Replay, PositionsAreMillimetreDeltasAndNonFiniteValuesAreNull) {
  EpisodeResult e = crowdedEpisode(50, 2);
  e.trace[10].pose.x = std::numeric_limits<double>::quiet_NaN();
  const ofnav::OccupancyGrid grid(20, 20, 1.0);
  const auto j = nlohmann::json::parse(ofnav::replay::replayJson(grid, {}, {{"a", "A", &e}}));
  const auto& run = j["runs"][0];
  ASSERT_EQ(run["poses"], 51);  // 50 steps and the final pose
  const std::vector<double> x = undelta(run["x"], 1000.0);
  ASSERT_EQ(x.size(), 51u);
  EXPECT_TRUE(std::isnan(x[10]));
  for (int k = 0; k < 50; ++k) {
    if (k == 10) continue;
    // Rounded to the millimetre: within half of one.
    EXPECT_NEAR(x[static_cast<std::size_t>(k)], e.trace[static_cast<std::size_t>(k)].pose.x, 0.0005 + 1e-12);
  }
  // The obstacles' columns are step-major: obstacle 1 of step k is entry 2k + 1.
  const std::vector<double> ox = undeltaColumns(run["obstacles"]["x"], 2, 1000.0);
  ASSERT_EQ(ox.size(), 2u * 51u);
  EXPECT_NEAR(ox[2 * 20 + 1], e.trace[20].obstacles[1].position.x(), 0.0005 + 1e-12);
  const std::vector<double> ovy = undeltaColumns(run["obstacles"]["vy"], 2, 100.0);
  EXPECT_NEAR(ovy[2 * 20], e.trace[20].obstacles[0].velocity.y(), 0.005 + 1e-12);  // cm/s
  EXPECT_EQ(run["diagnostic_fields"], nlohmann::json({"threat", "escaped", "contact_s"}));
  EXPECT_EQ(run["diagnostics"][3][2], 1.25);
}

TEST(Replay, TheMapIsRunLengthCodedRowMajorFromTheBottom) {
  // A 4 x 2 grid: row 0 free but for (3, 0); row 1 unknown: "f3o1u4".
  ofnav::OccupancyGrid grid(4, 2, 0.5);
  grid.set({3, 0}, ofnav::CellState::Occupied);
  for (int c = 0; c < 4; ++c) grid.set({c, 1}, ofnav::CellState::Unknown);
  const auto j = nlohmann::json::parse(ofnav::replay::replayJson(grid, {}, {}));
  EXPECT_EQ(j["map"]["cells"], "f3o1u4");
  EXPECT_EQ(j["runs"], nlohmann::json::array());
}

TEST(Replay, ATitleCannotCloseTheDataScript) {
  const ofnav::OccupancyGrid grid(2, 2, 1.0);
  ofnav::replay::ReplayScene scene;
  scene.title = "</script><script>alert(1)</script>";
  const std::string html = ofnav::replay::replayHtml(grid, scene, {});
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
  EXPECT_NE(html.find("\\u003c/script>"), std::string::npos);
}

TEST(Replay, SixHundredSecondsWithThirtyObstaclesStayUnderFiveMegabytes) {
  // 12,000 steps (600 s at 20 Hz), 30 walkers at up to 1.5 m/s, on a 15 x 13 m map of 5 cm cells.
  const EpisodeResult e = crowdedEpisode(12000, 30);
  const ofnav::OccupancyGrid grid(300, 260, 0.05);
  const std::string html = ofnav::replay::replayHtml(grid, {}, {{"a", "A", &e}});
  RecordProperty("bytes", std::to_string(html.size()));
  EXPECT_LT(html.size(), 5'000'000u) << html.size();
}

TEST(Replay, ARunWithoutAnEpisodeIsRefused) {
  const ofnav::OccupancyGrid grid(2, 2, 1.0);
  EXPECT_THROW(ofnav::replay::replayJson(grid, {}, {{"a", "A", nullptr}}), std::invalid_argument);
}
