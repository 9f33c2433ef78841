#include "ofnav/sim/episode.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "ofnav/common/validation.hpp"

namespace ofnav {

std::string_view toString(EpisodeOutcome outcome) {
  switch (outcome) {
    case EpisodeOutcome::Success:
      return "success";
    case EpisodeOutcome::CollisionStatic:
      return "collision_static";
    case EpisodeOutcome::CollisionDynamic:
      return "collision_dynamic";
    case EpisodeOutcome::Timeout:
      return "timeout";
    case EpisodeOutcome::PlanningFailed:
      return "planning_failed";
  }
  return "timeout";
}

void EpisodeConfig::validate() const {
  requireInRange(dt, 1e-4, 10.0, "episode", "dt");
  requireInRange(max_steps, 1, 1e8, "episode", "max_steps");
  requireInRange(goal_tolerance_m, 0.0, 100.0, "episode", "goal_tolerance_m");
  requireInRange(robot_radius_m, 1e-3, 100.0, "episode", "robot_radius_m");
  limits.validate();
  perception.validate();
  recovery.validateFor(limits.v_max);
}

EpisodeResult runEpisode(const PlanningMap& map, GlobalPlanner& planner, Controller& controller,
                         std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                         const EpisodeConfig& config, bool keep_trace,
                         const PlannerOnMap& replanner) {
  using Clock = std::chrono::steady_clock;
  config.validate();
  throwIfStopRequested(config.stop);
  if (keep_trace &&
      static_cast<std::size_t>(config.max_steps) * obstacles.size() > kMaxTracedObstacleStates) {
    throw std::invalid_argument("max_steps: a trace of up to " + std::to_string(config.max_steps) +
                                " steps with " + std::to_string(obstacles.size()) +
                                " obstacles would keep more than " +
                                std::to_string(kMaxTracedObstacleStates) +
                                " obstacle states (lower max_steps, or run without a trace)");
  }
  EpisodeResult result;
  EpisodeMetrics& m = result.metrics;

  // Plan once, timed.
  PlanRequest request{Vec2(config.start.x, config.start.y), config.goal, config.plan_limits,
                      config.plan_seed};
  const PlanResult plan = planner.plan(request);
  m.plan_status = plan.status;
  m.planning_time_s = plan.stats.time_s;
  if (!plan.ok()) {
    m.outcome = EpisodeOutcome::PlanningFailed;
    return result;
  }
  result.reference = plan.path;
  ReferencePath reference(plan.path.dense);
  controller.reset(reference);
  // Throws when the recovery is on and no replanner was given: it would silently do nothing.
  BlockedRecovery recovery(map, replanner, config.recovery, config.robot_radius_m);

  const DistanceField& field = map.distanceField();
  Pose2 pose = config.start;
  UnicycleCommand previous{};
  std::vector<ObstacleState> perceived;
  Rng perception_rng(config.perception_seed);
  perceived.reserve(obstacles.size());
  m.step_times_s.reserve(static_cast<std::size_t>(std::min(config.max_steps, 100000)));
  double speed_sum = 0.0, tracking_sum = 0.0;
  m.outcome = EpisodeOutcome::Timeout;
  for (int k = 0; k < config.max_steps; ++k) {
    throwIfStopRequested(config.stop);
    perceived.clear();
    for (const auto& o : obstacles) {
      perceived.push_back(config.perception.enabled()
                              ? config.perception.perceive(o->state(), perception_rng)
                              : o->state());
    }
    const auto t0 = Clock::now();
    const ControlResult control = controller.compute({pose, previous, perceived, k});
    const UnicycleCommand u = control.command;
    const double step_time = std::chrono::duration<double>(Clock::now() - t0).count();
    m.step_times_s.push_back(step_time);
    m.controller_time_s += step_time;
    if (keep_trace) {
      TraceStep step{k * config.dt, pose, u, {}, control.status};
      step.obstacles.reserve(obstacles.size());
      for (const auto& o : obstacles) step.obstacles.push_back(o->state());
      result.trace.push_back(std::move(step));
    }

    if (auto path = recovery.update(k * config.dt, pose, u.v, perceived, config.goal,
                                    config.plan_limits, config.plan_seed)) {
      // The new path takes effect from the next step; this step's command stands.
      // reset() restarts the controller's counters: keep what it counted so far.
      m.controller += controller.stats();
      reference = ReferencePath(path->dense);
      controller.reset(reference);
      result.replanned.push_back({k * config.dt, std::move(*path)});
    }

    const Pose2 next = integrateArc(pose, u, config.dt);
    m.path_length_m += std::hypot(next.x - pose.x, next.y - pose.y);
    pose = next;
    previous = u;
    // The obstacles move after the robot and see where it now is (ObstacleReaction).
    const RobotDisc robot{Vec2(pose.x, pose.y), config.robot_radius_m};
    for (auto& o : obstacles) o->step(config.dt, robot);
    speed_sum += u.v;
    m.steps = k + 1;
    m.sim_time_s = m.steps * config.dt;
    const Vec2 p(pose.x, pose.y);
    tracking_sum += reference.distanceTo(p);

    // Collisions after the move: the robot disc against static obstacles and obstacle discs.
    const double static_clearance = field.obstacleDistance(p) - config.robot_radius_m;
    m.min_static_clearance_m = std::min(m.min_static_clearance_m, static_clearance);
    bool hit_dynamic = false;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const ObstacleState& s = obstacles[i]->state();
      if (!s.present) continue;
      const double sep = (p - s.position).norm() - config.robot_radius_m - s.radius;
      m.min_separation_m = std::min(m.min_separation_m, sep);
      if (sep < 0.0 && !hit_dynamic) {
        hit_dynamic = true;
        result.collided_obstacle = static_cast<int>(i);
      }
    }
    if (static_clearance < 0.0) {
      m.outcome = EpisodeOutcome::CollisionStatic;
      result.collided_obstacle = -1;  // the static hit is reported, even if a disc hit too
      m.collision_speed_mps = u.v;
      break;
    }
    if (hit_dynamic) {
      m.outcome = EpisodeOutcome::CollisionDynamic;
      m.collision_speed_mps = u.v;
      break;
    }
    if ((p - config.goal).norm() <= config.goal_tolerance_m) {
      m.outcome = EpisodeOutcome::Success;
      break;
    }
  }
  m.controller += controller.stats();
  m.shield_checks = m.controller.counter("shield_checks");
  m.shield_interventions = m.controller.counter("shield_interventions");
  m.shield_evasions = m.controller.counter("shield_evasions");
  m.replans = recovery.replans();
  m.replanning_time_s = recovery.timeS();
  result.final_pose = pose;
  result.final_time_s = m.sim_time_s;
  if (keep_trace) {
    for (const auto& o : obstacles) result.final_obstacles.push_back(o->state());
  }
  if (m.steps > 0) {
    m.mean_speed_mps = speed_sum / m.steps;
    m.tracking_error_m = tracking_sum / m.steps;
  }
  return result;
}

}  // namespace ofnav
