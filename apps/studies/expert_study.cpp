// Drives episodes with the hybrid expert itself (the labelling controller with the expert as
// driver), or with a trained policy, on any scenario: the measurements behind the expert's
// documented parameters (docs/experiments/neural_ofmpc_study.md, "Hybrid expert: the choices
// measured").
//
//   build/ofnav_expert_study --scenario scenarios/s2.yaml --runs 100 --seed 1
//       [--config configs/train.yaml] [--dwell N] [--horizon N] [--margin M]
//       [--w-progress W] [--model FILE] [--threads N] [--diagnose]
//
// Run i uses runSeed(seed, i), as `ofnav eval` does, so the numbers pair with its runs.csv.
// Prints success, collision (standing / moving), timeout and undrawable-episode counts and the
// mean steps of the successful runs; --diagnose describes each dynamic collision and each
// timeout (counting those where a standing obstacle pins the standing robot). Deterministic at
// any thread count: every run is independent.
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "ofnav/io/model_file.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/io/training_config.hpp"
#include "ofnav/learning/dataset.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/sim/episode.hpp"

namespace {

using namespace ofnav;

struct RunOutcome {
  bool drawn = false;  ///< the scenario produced this run's episode
  EpisodeOutcome outcome = EpisodeOutcome::Timeout;
  int steps = 0;
  bool standing = false;
  std::string detail;   ///< --diagnose: how a dynamic collision or a timeout came about
  bool pinned = false;  ///< --diagnose: a timeout with a standing obstacle at the robot
};

// The first of the steps before `end` that were all commanded v < 0.01 m/s (`end` when the
// step before it was not): since when the robot has stood.
std::size_t standingSince(const std::vector<TraceStep>& trace, std::size_t end) {
  while (end > 0 && trace[end - 1].command.v < 0.01) --end;
  return end;
}

// For a dynamic collision: how long the robot had stood, and where the obstacle came from in
// the robot frame (x ahead, y left) when the robot stopped and at the end.
std::string describeCollision(const EpisodeResult& ep, double dt) {
  const auto& tr = ep.trace;
  if (tr.empty() || ep.collided_obstacle < 0) return {};
  const std::size_t stop = standingSince(tr, tr.size() - 1);  // the last step is the hit
  const auto rel = [&](std::size_t k) {
    const TraceStep& s = tr[k];
    const ObstacleState& o = s.obstacles[static_cast<std::size_t>(ep.collided_obstacle)];
    const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
    const double dx = o.position.x() - s.pose.x, dy = o.position.y() - s.pose.y;
    char buf[160];
    std::snprintf(buf, sizeof buf, "obs at (%+.2f, %+.2f) vel (%+.2f, %+.2f)", c * dx + sn * dy,
                  -sn * dx + c * dy, c * o.velocity.x() + sn * o.velocity.y(),
                  -sn * o.velocity.x() + c * o.velocity.y());
    return std::string(buf);
  };
  char buf[400];
  std::snprintf(buf, sizeof buf, "stood %.2f s; at stop: %s; at hit: %s",
                (tr.size() - 1 - stop) * dt, rel(stop).c_str(), rel(tr.size() - 1).c_str());
  return buf;
}

// For a timeout: since when the robot has stood (commanded v < 0.01 m/s to the end) and which
// obstacles pin it (within 0.05 m of contact at the end, and whether they stand too: a
// yielding obstacle waiting for the robot while the robot waits for it is a deadlock).
std::string describeTimeout(const EpisodeResult& ep, double dt, double robot_radius_m,
                            bool& pinned) {
  const auto& tr = ep.trace;
  pinned = false;
  if (tr.empty()) return {};
  const std::size_t stop = standingSince(tr, tr.size());  // == tr.size(): it never stood
  const Pose2& pose = ep.final_pose;                      // the state after the last step
  std::string near;
  int standing_near = 0;
  for (std::size_t i = 0; i < ep.final_obstacles.size(); ++i) {
    const ObstacleState& o = ep.final_obstacles[i];
    if (!o.present) continue;
    const double gap = (o.position - Vec2(pose.x, pose.y)).norm() - o.radius - robot_radius_m;
    if (gap > 0.05) continue;
    const bool stands = o.velocity.norm() < 0.01;
    standing_near += stands ? 1 : 0;
    char buf[96];
    const double bearing =
        wrapAngle(std::atan2(o.position.y() - pose.y, o.position.x() - pose.x) - pose.yaw);
    std::snprintf(buf, sizeof buf, "%s#%zu gap %.3f m at %+.0f deg%s", near.empty() ? "" : ", ", i,
                  gap, bearing * 180.0 / std::numbers::pi, stands ? " (standing)" : "");
    near += buf;
  }
  pinned = standing_near > 0 && stop < tr.size();
  char buf[512];
  std::snprintf(buf, sizeof buf, "timeout: stood for the last %.1f s (since t = %.1f s); near: %s",
                (tr.size() - stop) * dt, stop * dt, near.empty() ? "none" : near.c_str());
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Drive scenario episodes with the hybrid expert (or a policy) and count outcomes");
  std::string scenario_file, config_file = "configs/train.yaml", model_file;
  int runs = 40, threads = 2, dwell = -1, horizon = -1;
  double w_progress = -1.0, margin = -1.0;
  bool diagnose = false;
  std::uint64_t seed = 1;
  app.add_option("--scenario", scenario_file, "Scenario file")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--config", config_file, "Training config (expert parameters)")
      ->check(CLI::ExistingFile);
  app.add_option("--runs", runs, "Runs")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "Base seed (run i: runSeed(seed, i))");
  app.add_option("--threads", threads, "Threads")->check(CLI::Range(1, 256));
  app.add_option("--dwell", dwell, "Override expert.dwell_steps")->check(CLI::Range(0, 1000));
  app.add_option("--horizon", horizon, "Override expert.horizon_steps")->check(CLI::Range(1, 200));
  app.add_option("--w-progress", w_progress, "Override expert.w_progress")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--margin", margin, "Override expert.contact_margin_m")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--model", model_file, "Drive with this policy (.ofnn) instead of the expert")
      ->check(CLI::ExistingFile);
  app.add_flag("--diagnose", diagnose, "Describe every dynamic collision and timeout");
  CLI11_PARSE(app, argc, argv);
  try {
    io::TrainingConfigFile cfg = io::loadTrainingConfig(config_file);
    LearningConfig& c = cfg.config;
    if (dwell >= 0) c.expert.dwell_steps = dwell;
    if (horizon > 0) c.expert.horizon_steps = horizon;
    if (w_progress >= 0) c.expert.w_progress = w_progress;
    if (margin >= 0) c.expert.contact_margin_m = margin;
    c.validate();
    std::shared_ptr<const ResidualMlp> model;
    if (!model_file.empty())
      model = std::make_shared<const ResidualMlp>(io::loadResidualModel(model_file));
    const Scenario scenario = io::loadScenario(scenario_file);
    std::vector<RunOutcome> out(static_cast<std::size_t>(runs));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    tbb::parallel_for(0, runs, [&](int i) {
      InstanceResult drawn = scenario.instantiate(runSeed(seed, static_cast<std::uint64_t>(i)));
      if (!drawn.ok()) return;
      EpisodeInstance& inst = drawn.instance;
      ExpertParams expert = c.expert;
      expert.delta_omega_max = inst.config.limits.omega_max;
      std::vector<TrainingSample> sink;
      LabellingController controller(scenario.map().distanceField(), inst.config.limits,
                                     inst.config.robot_radius_m, inst.config.dt,
                                     scenario.spec().controller.ofmpc, c.neural, expert, c.weights,
                                     model ? Driver::Policy : Driver::Expert, model, sink);
      auto planner = makePlanner(c.planner, scenario.map(), scenario.plannerSettings());
      const EpisodeResult ep =
          runEpisode(scenario.map(), *planner, controller, inst.obstacles, inst.config, diagnose,
                     plannerOnMap(c.planner, scenario.plannerSettings()));
      RunOutcome& r = out[static_cast<std::size_t>(i)];
      r = {true,
           ep.metrics.outcome,
           ep.metrics.steps,
           ep.metrics.collision_speed_mps < 0.01,
           std::string(),
           false};
      if (diagnose) {
        r.detail = ep.metrics.outcome == EpisodeOutcome::Timeout
                       ? describeTimeout(ep, inst.config.dt, inst.config.robot_radius_m, r.pinned)
                       : describeCollision(ep, inst.config.dt);
      }
    });
    int success = 0, standing = 0, moving = 0, stat = 0, timeout = 0, other = 0, undrawn = 0,
        pinned = 0;
    double steps = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const RunOutcome& r = out[i];
      if (!r.drawn) {
        ++undrawn;
        continue;
      }
      if (!r.detail.empty()) std::printf("run %zu: %s\n", i, r.detail.c_str());
      switch (r.outcome) {
        case EpisodeOutcome::Success:
          ++success;
          steps += r.steps;
          break;
        case EpisodeOutcome::CollisionDynamic:
          ++(r.standing ? standing : moving);
          break;
        case EpisodeOutcome::CollisionStatic:
          ++stat;
          break;
        case EpisodeOutcome::Timeout:
          ++timeout;
          pinned += r.pinned ? 1 : 0;
          break;
        default:
          ++other;
      }
    }
    std::printf("%s: %s, %d runs, seed %llu, dwell %d, horizon %d, w_progress %g, margin %g\n",
                scenario.spec().name.c_str(), model ? "policy" : "expert", runs,
                static_cast<unsigned long long>(seed), c.expert.dwell_steps, c.expert.horizon_steps,
                c.expert.w_progress, c.expert.contact_margin_m);
    std::printf(
        "  success %d  dynamic (standing %d, moving %d)  static %d  timeout %d  other %d"
        "  undrawn %d  mean steps %.1f\n",
        success, standing, moving, stat, timeout, other, undrawn,
        success > 0 ? steps / success : 0.0);
    if (diagnose) {
      std::printf("  timeouts with the robot standing against a standing obstacle: %d of %d\n",
                  pinned, timeout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
