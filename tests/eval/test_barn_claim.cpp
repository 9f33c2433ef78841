// The BARN-style claim (issue 23, §4): on 40 generated worlds that are not the shipped set
// (seeds 1001-1040, the shipped schedule of fill and smoothing), with no moving obstacles,
// ofnav-mpc never collides, completes every world that OFMPC or RPP completes and more, and
// completes significantly more than the paper's OFMPC (exact two-sided McNemar test).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "mcnemar.hpp"
#include "ofnav/eval/evaluation.hpp"
#include "ofnav/io/scenario_loader.hpp"

namespace ofnav::eval {
namespace {

namespace fs = std::filesystem;

TEST(BarnClaim, OfnavMpcCompletesHeldOutWorldsWithoutCollisions) {
  const fs::path dir =
      fs::temp_directory_path() / ("ofnav_barn_claim_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::size_t ours = 0, ofmpc = 0, rpp = 0, only_ours = 0, only_ofmpc = 0, collisions = 0;
  std::size_t peer_only = 0;  // worlds a peer completes and ofnav-mpc does not
  for (int k = 0; k < 40; ++k) {
    char fill[16];
    std::snprintf(fill, sizeof fill, "%.4f", 0.20 + 0.12 * k / 39.0);
    const fs::path file = dir / ("world_" + std::to_string(k) + ".yaml");
    std::ofstream(file) << "name: held_out_" << k
                        << "\nmap:\n  generator: {kind: barn, seed: " << 1001 + k
                        << ", resolution: 0.05, fill_fraction: " << fill
                        << ", smoothing_iterations: " << 2 + k % 3
                        << ", path_radius_m: 0.25}\nstart_goal: {mode: fixed, start: [2.25, 1.0, "
                           "90], goal: [2.25, 11.0]}\ngoal_tolerance_m: 1.0\nmax_steps: 2000\n";
    const Scenario scenario = io::loadScenario(file);
    EvaluationOptions o;
    o.runs = 1;
    o.seed = 1;
    o.threads = 1;
    const EvaluationResult r = evaluate(
        scenario,
        parseRunConfigs("improved-astar+ofnav-mpc,improved-astar+ofmpc,improved-astar+rpp"), o);
    const bool a = r.records[0].metrics.outcome == EpisodeOutcome::Success;
    const bool b = r.records[1].metrics.outcome == EpisodeOutcome::Success;
    const bool c = r.records[2].metrics.outcome == EpisodeOutcome::Success;
    ours += a;
    ofmpc += b;
    rpp += c;
    only_ours += a && !b;
    only_ofmpc += b && !a;
    peer_only += !a && (b || c);
    const EpisodeOutcome out = r.records[0].metrics.outcome;
    collisions += out == EpisodeOutcome::CollisionStatic || out == EpisodeOutcome::CollisionDynamic;
  }
  fs::remove_all(dir);
  EXPECT_EQ(collisions, 0u);
  EXPECT_EQ(peer_only, 0u) << "ofnav-mpc " << ours << ", OFMPC " << ofmpc << ", RPP " << rpp;
  EXPECT_GT(ours, ofmpc);
  EXPECT_GT(ours, rpp);
  EXPECT_LT(mcnemarExact(only_ours, only_ofmpc), 0.05)
      << only_ours << " only ofnav-mpc, " << only_ofmpc << " only OFMPC";
}

}  // namespace
}  // namespace ofnav::eval
