#include "ofnav/control/ofmpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void requireRange(double value, double lo, double hi, const char* field) {
  requireInRange(value, lo, hi, "ofmpc", field);
}

}  // namespace

void OfmpcParams::validate() const {
  validateTable(*this, "ofmpc");
  requireRange(long_horizon_steps, short_horizon_steps, 1000, "long_horizon_steps");
}

double safeDistance(double robot_radius, double obstacle_radius, double v, const OfmpcParams& p) {
  // Eq. (5): d_safe = r_r + r_o + v t_r + v^2 / (2 a_emg).
  return robot_radius + obstacle_radius + v * p.reaction_time_s + v * v / (2.0 * p.emergency_decel);
}

double timeToClosestApproach(const Vec2& relative_position, const Vec2& relative_velocity) {
  // Eq. (6): t_ca = -(p_o - p_r)^T (v_o - v_r) / |v_o - v_r|^2.
  const double vv = relative_velocity.squaredNorm();
  if (vv < 1e-12) return kInf;  // moving in parallel: the distance does not shrink
  const double t = -relative_position.dot(relative_velocity) / vv;
  return t > 0.0 ? t : kInf;  // receding: the closest approach is behind us
}

double speedScale(double clearance, double t_ca, const OfmpcParams& p) {
  const double delta = p.safe_margin_m;
  const double outer = delta + p.guard_zone_m;
  if (clearance >= outer) return 1.0;  // outside the guard zone: no slowing
  if (clearance <= 0.0) return 0.0;    // inside d_safe
  // Piecewise linear in clearance: 0 -> alpha_at_risk_edge over the risk zone (0, delta],
  // then -> 1 over the guard zone (delta, delta + guard).
  double a = 0.0;
  if (clearance <= delta) {
    a = delta > 0.0 ? p.alpha_at_risk_edge * clearance / delta : p.alpha_at_risk_edge;
  } else {
    const double u = p.guard_zone_m > 0.0 ? (clearance - delta) / p.guard_zone_m : 1.0;
    a = p.alpha_at_risk_edge + (1.0 - p.alpha_at_risk_edge) * u;
  }
  // Time-aware: an approach due soon slows further.
  const double time_factor =
      p.tca_horizon_s > 0.0 ? std::clamp(t_ca / p.tca_horizon_s, p.alpha_min_tca, 1.0) : 1.0;
  return std::clamp(a * time_factor, 0.0, 1.0);
}

Ofmpc::Ofmpc(const DistanceField& field, UnicycleLimits limits, double robot_radius, double dt,
             OfmpcParams params)
    : field_(field), limits_(limits), robot_radius_(robot_radius), dt_(dt), params_(params) {
  limits_.validate();
  params_.validate();
  if (!(std::isfinite(robot_radius) && robot_radius > 0.0)) {
    throw std::invalid_argument("ofmpc: robot radius must be positive, got " +
                                std::to_string(robot_radius));
  }
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw std::invalid_argument("ofmpc: dt must be positive, got " + std::to_string(dt));
  }
}

void Ofmpc::doReset(const ReferencePath& path) {
  path_ = path;
  progress_.reset();
  diag_ = {};
}

UnicycleCommand Ofmpc::nominal(const Pose2& pose) {
  const Vec2 p(pose.x, pose.y);
  progress_.update(path_, p);
  diag_.progress_s = progress_.s();
  const Vec2 goal = path_.goal();
  const double d_goal = (goal - p).norm();
  diag_.goal_distance = d_goal;
  diag_.turning_in_place = false;
  if (d_goal <= params_.goal_tolerance_m) return {0.0, 0.0};
  const Vec2 target = path_.pointAt(progress_.s() + params_.lookahead_m);
  const Vec2 to_target = target - p;
  const double dist = to_target.norm();
  if (dist < 1e-9) return {0.0, 0.0};
  const double heading_error = wrapAngle(std::atan2(to_target.y(), to_target.x()) - pose.yaw);
  if (std::abs(heading_error) > params_.turn_in_place_rad) {
    diag_.turning_in_place = true;
    return {0.0, std::clamp(params_.heading_gain * heading_error, -limits_.omega_max,
                            limits_.omega_max)};
  }
  // Pure pursuit: the arc through the target has curvature 2 sin(e) / L.
  const double curvature = 2.0 * std::sin(heading_error) / dist;
  double v = limits_.v_max;
  if (std::abs(curvature) > 1e-9) v = std::min(v, limits_.omega_max / std::abs(curvature));
  v = std::min(
      v, std::sqrt(2.0 * params_.goal_decel * std::max(d_goal - params_.goal_tolerance_m, 0.0)));
  v = std::max(v, 0.0);
  double omega = v * curvature;
  // At a crawl the arc's turn rate vanishes; keep turning towards the target.
  if (std::abs(omega) < std::abs(params_.heading_gain * heading_error) && v < 0.05) {
    omega = params_.heading_gain * heading_error;
  }
  return {v, std::clamp(omega, -limits_.omega_max, limits_.omega_max)};
}

ControlResult Ofmpc::doCompute(const ControlInput& input) {
  const UnicycleCommand command = step(input);
  ControlStatus status = ControlStatus::Ok;
  if (diag_.goal_distance <= params_.goal_tolerance_m) {
    status = ControlStatus::AtGoal;
  } else if (diag_.imminent || diag_.blocked) {
    status = ControlStatus::Braking;  // step 4's (or 5's) stop
  }
  values_ = {{{"alpha", diag_.alpha},
              {"d_min", diag_.d_min},
              {"clearance", diag_.clearance},
              {"t_ca", diag_.t_ca},
              {"critical_obstacle", static_cast<double>(diag_.critical_obstacle)},
              {"imminent", diag_.imminent ? 1.0 : 0.0},
              {"risk", diag_.risk ? 1.0 : 0.0},
              {"blocked", diag_.blocked ? 1.0 : 0.0},
              {"static_clearance", diag_.static_clearance},
              {"goal_distance", diag_.goal_distance}}};
  return {command, status, values_};
}

UnicycleCommand Ofmpc::step(const ControlInput& input) {
  const UnicycleCommand nom = nominal(input.pose);
  diag_.nominal = nom;
  diag_.alpha = 1.0;
  diag_.d_min = kInf;
  diag_.clearance = kInf;
  diag_.t_ca = kInf;
  diag_.critical_obstacle = -1;
  diag_.imminent = diag_.risk = diag_.blocked = false;
  diag_.static_clearance = kInf;

  // Forward simulation of the robot under the nominal command (steps 1..N).
  const int n_short = params_.short_horizon_steps;
  const int n_long = params_.long_horizon_steps;
  Pose2 robot[1001];
  robot[0] = input.pose;
  for (int k = 1; k <= n_long; ++k) robot[k] = integrateArc(robot[k - 1], nom, dt_);

  // Static obstacles: the exact distance along the predicted motion.
  for (int k = 1; k <= n_long; ++k) {
    // Exact where it can lower the minimum or block the short horizon.
    const double limit = k <= n_short
                             ? std::max(diag_.static_clearance, params_.static_stop_margin_m)
                             : diag_.static_clearance;
    const double c = field_.obstacleDistanceBelow({robot[k].x, robot[k].y}, limit + robot_radius_) -
                     robot_radius_;
    diag_.static_clearance = std::min(diag_.static_clearance, c);
    if (k <= n_short && c < params_.static_stop_margin_m && nom.v > 0.0) diag_.blocked = true;
  }

  const Vec2 v_robot = nom.v * Vec2(std::cos(input.pose.yaw), std::sin(input.pose.yaw));
  double alpha = 1.0;
  for (std::size_t i = 0; i < input.obstacles.size(); ++i) {
    const ObstacleState& o = input.obstacles[i];
    if (!o.present) continue;
    double d_short = kInf, d_long = kInf;
    for (int k = 1; k <= n_long; ++k) {
      const Vec2 po = predictConstantVelocity(o, k * dt_);
      const double d = (Vec2(robot[k].x, robot[k].y) - po).norm();
      d_long = std::min(d_long, d);  // eq. (3) over the long horizon
      if (k <= n_short) d_short = std::min(d_short, d);
    }
    const double d_now = (Vec2(input.pose.x, input.pose.y) - o.position).norm();
    const double d_safe = safeDistance(robot_radius_, o.radius, nom.v, params_);
    const double t_ca =
        timeToClosestApproach(o.position - Vec2(input.pose.x, input.pose.y), o.velocity - v_robot);
    const double clearance = d_long - d_safe;
    // Imminent: within the next 1-3 steps the gap closes to inside d_safe.
    if (d_short <= d_safe && d_short < d_now) diag_.imminent = true;
    if (d_long <= d_safe + params_.safe_margin_m) diag_.risk = true;  // eq. (4)
    alpha = std::min(alpha, speedScale(clearance, t_ca, params_));
    // The most critical obstacle: the smallest predicted clearance on the long horizon.
    if (clearance < diag_.clearance) {
      diag_.critical_obstacle = static_cast<int>(i);
      diag_.d_min = d_long;
      diag_.clearance = clearance;
      diag_.t_ca = t_ca;
    }
  }
  diag_.alpha = alpha;

  // Eq. (7); the turn rate is scaled with the speed so the planned arc keeps its curvature,
  // except when turning in place.
  UnicycleCommand desired{alpha * nom.v, nom.v > 0.0 ? alpha * nom.omega : nom.omega};
  // Step 4 stops with omega -> 0 (or the nominal turn when blocked).
  if (diag_.imminent || diag_.blocked) desired = {0.0, diag_.blocked ? nom.omega : 0.0};
  // Eq. (8).
  UnicycleCommand command = applyLimits(desired, input.previous, limits_, dt_);
  // Step 5: room to brake.
  if (params_.braking_check && command.v > 0.0 && !brakingTailClear(input.pose, command)) {
    diag_.blocked = true;
    command = applyLimits({0.0, nom.omega}, input.previous, limits_, dt_);
  }
  return command;
}

bool Ofmpc::brakingTailClear(const Pose2& pose, const UnicycleCommand& command) const {
  FixedTurnRollout rollout(pose, command.omega, dt_);
  const double radius = robot_radius_ + params_.static_stop_margin_m;
  const double dv = limits_.a_max * dt_;
  for (double v = command.v; v > 0.0; v -= dv) {
    if (!field_.isClear(rollout.step(v), radius)) return false;
  }
  return true;
}

}  // namespace ofnav
