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

EpisodeStepper::EpisodeStepper(const PlanningMap& map, GlobalPlanner& planner,
                               Controller& controller,
                               std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                               const EpisodeConfig& config, bool keep_trace,
                               const PlannerOnMap& replanner)
    : map_(map),
      controller_(controller),
      obstacles_(obstacles),
      config_(config),
      keep_trace_(keep_trace),
      perception_rng_(config.perception_seed) {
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
  EpisodeMetrics& m = result_.metrics;

  // Plan once, timed.
  PlanRequest request{Vec2(config.start.x, config.start.y), config.goal, config.plan_limits,
                      config.plan_seed};
  const PlanResult plan = planner.plan(request);
  m.plan_status = plan.status;
  m.planning_time_s = plan.stats.time_s;
  if (!plan.ok()) {
    m.outcome = EpisodeOutcome::PlanningFailed;
    return;
  }
  result_.reference = plan.path;
  reference_.emplace(plan.path.dense);
  controller_.reset(*reference_);
  // Throws when the recovery is on and no replanner was given: it would silently do nothing.
  recovery_.emplace(map, replanner, config.recovery, config.robot_radius_m);

  pose_ = config.start;
  perceived_.reserve(obstacles.size());
  m.step_times_s.reserve(static_cast<std::size_t>(std::min(config.max_steps, 100000)));
  m.outcome = EpisodeOutcome::Timeout;
  running_ = true;
}

const ControlInput& EpisodeStepper::input() {
  if (!running_) throw std::logic_error("EpisodeStepper::input: the episode has ended");
  if (!perceived_this_step_) {
    perceived_.clear();
    for (const auto& o : obstacles_) {
      perceived_.push_back(config_.perception.enabled()
                               ? config_.perception.perceive(o->state(), perception_rng_)
                               : o->state());
    }
    input_ = ControlInput{pose_, previous_, perceived_, step_};
    perceived_this_step_ = true;
  }
  return input_;
}

void EpisodeStepper::advance(const ControlResult& control, double step_time_s) {
  input();  // perceives, if the caller did not ask: the noise stream advances either way
  EpisodeMetrics& m = result_.metrics;
  const int k = step_;
  const UnicycleCommand u = control.command;
  m.step_times_s.push_back(step_time_s);
  m.controller_time_s += step_time_s;
  if (keep_trace_) {
    TraceStep step{k * config_.dt, pose_, u, {}, control.status,
                   {control.diagnostics.begin(), control.diagnostics.end()}};
    step.obstacles.reserve(obstacles_.size());
    for (const auto& o : obstacles_) step.obstacles.push_back(o->state());
    result_.trace.push_back(std::move(step));
  }

  if (auto path = recovery_->update(k * config_.dt, pose_, u.v, perceived_, config_.goal,
                                    config_.plan_limits, config_.plan_seed)) {
    // The new path takes effect from the next step; this step's command stands.
    // reset() restarts the controller's counters: keep what it counted so far.
    m.controller += controller_.stats();
    reference_.emplace(path->dense);
    controller_.reset(*reference_);
    result_.replanned.push_back({k * config_.dt, std::move(*path)});
  }

  const Pose2 next = integrateArc(pose_, u, config_.dt);
  m.path_length_m += std::hypot(next.x - pose_.x, next.y - pose_.y);
  pose_ = next;
  previous_ = u;
  // The obstacles move after the robot and see where it now is (ObstacleReaction).
  const RobotDisc robot{Vec2(pose_.x, pose_.y), config_.robot_radius_m};
  for (auto& o : obstacles_) o->step(config_.dt, robot);
  speed_sum_ += u.v;
  m.steps = k + 1;
  m.sim_time_s = m.steps * config_.dt;
  const Vec2 p(pose_.x, pose_.y);
  tracking_sum_ += reference_->distanceTo(p);
  ++step_;
  perceived_this_step_ = false;

  // Collisions after the move: the robot disc against static obstacles and obstacle discs.
  // Exact where it can lower the minimum (and so where it can be a collision, the minimum
  // being >= 0 while the episode runs).
  const double static_clearance =
      map_.distanceField().obstacleDistanceBelow(
          p, m.min_static_clearance_m + config_.robot_radius_m) -
      config_.robot_radius_m;
  m.min_static_clearance_m = std::min(m.min_static_clearance_m, static_clearance);
  bool hit_dynamic = false;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const ObstacleState& s = obstacles_[i]->state();
    if (!s.present) continue;
    const double sep = (p - s.position).norm() - config_.robot_radius_m - s.radius;
    m.min_separation_m = std::min(m.min_separation_m, sep);
    if (sep < 0.0 && !hit_dynamic) {
      hit_dynamic = true;
      result_.collided_obstacle = static_cast<int>(i);
    }
  }
  if (static_clearance < 0.0) {
    m.outcome = EpisodeOutcome::CollisionStatic;
    result_.collided_obstacle = -1;  // the static hit is reported, even if a disc hit too
    m.collision_speed_mps = u.v;
    running_ = false;
  } else if (hit_dynamic) {
    m.outcome = EpisodeOutcome::CollisionDynamic;
    m.collision_speed_mps = u.v;
    running_ = false;
  } else if ((p - config_.goal).norm() <= config_.goal_tolerance_m) {
    m.outcome = EpisodeOutcome::Success;
    running_ = false;
  } else if (step_ >= config_.max_steps) {
    running_ = false;  // Timeout
  }
}

EpisodeResult EpisodeStepper::finish() {
  running_ = false;
  if (!reference_) return std::move(result_);  // planning failed: nothing ran
  EpisodeMetrics& m = result_.metrics;
  m.controller += controller_.stats();
  m.shield_checks = m.controller.counter("shield_checks");
  m.shield_interventions = m.controller.counter("shield_interventions");
  m.shield_evasions = m.controller.counter("shield_evasions");
  m.replans = recovery_->replans();
  m.replanning_time_s = recovery_->timeS();
  result_.final_pose = pose_;
  result_.final_time_s = m.sim_time_s;
  if (keep_trace_) {
    for (const auto& o : obstacles_) result_.final_obstacles.push_back(o->state());
  }
  if (m.steps > 0) {
    m.mean_speed_mps = speed_sum_ / m.steps;
    m.tracking_error_m = tracking_sum_ / m.steps;
  }
  return std::move(result_);
}

EpisodeResult runEpisode(const PlanningMap& map, GlobalPlanner& planner, Controller& controller,
                         std::vector<std::unique_ptr<ObstacleMotion>>& obstacles,
                         const EpisodeConfig& config, bool keep_trace,
                         const PlannerOnMap& replanner) {
  using Clock = std::chrono::steady_clock;
  EpisodeStepper episode(map, planner, controller, obstacles, config, keep_trace, replanner);
  while (episode.running()) {
    throwIfStopRequested(config.stop);
    const ControlInput& input = episode.input();
    const auto t0 = Clock::now();
    const ControlResult control = controller.compute(input);
    const double step_time = std::chrono::duration<double>(Clock::now() - t0).count();
    episode.advance(control, step_time);
  }
  return episode.finish();
}

}  // namespace ofnav
