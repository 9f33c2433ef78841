#include "ofnav/control/features.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {

namespace {

constexpr double kPi = 3.14159265358979323846;

float clamp1(double x, double lo = -1.0, double hi = 1.0) {
  return static_cast<float>(std::clamp(x, lo, hi));
}

}  // namespace

void FeatureOptions::validate() const {
  if (set != FeatureSet::Table && set != FeatureSet::Lookahead) {
    throw std::invalid_argument("features.set: unknown feature set " +
                                std::to_string(static_cast<int>(set)));
  }
  validateTable(*this, "features");
}

double lookaheadContactGap(const Pose2& pose, double v0, double v_target, double omega,
                           std::span<const ObstacleState> obstacles, double robot_radius_m,
                           double a_max, double dt, int steps) {
  double gap = std::numeric_limits<double>::infinity();
  bool any = false;
  for (const ObstacleState& o : obstacles) any = any || o.present;
  if (!any) return gap;
  // The robot's positions once, then per obstacle the smallest squared distance and a single
  // square root (sqrt is monotone, so this is exactly min_k |r_k - o_k| - r_r - r_o).
  constexpr int kChunk = 64;
  std::array<Vec2, kChunk> r;
  FixedTurnRollout rollout(pose, omega, dt);
  double v = v0;
  const double dv = a_max * dt;
  for (int first = 1; first <= steps; first += kChunk) {
    const int n = std::min(kChunk, steps - first + 1);
    for (int j = 0; j < n; ++j) {
      v = v < v_target ? std::min(v_target, v + dv) : std::max(v_target, v - dv);
      r[static_cast<std::size_t>(j)] = rollout.step(v);
    }
    for (const ObstacleState& o : obstacles) {
      if (!o.present) continue;
      double d2 = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        d2 = std::min(
            d2, (r[static_cast<std::size_t>(j)] - predictConstantVelocity(o, (first + j) * dt))
                    .squaredNorm());
      }
      gap = std::min(gap, std::sqrt(d2) - robot_radius_m - o.radius);
    }
  }
  return gap;
}

FeatureVector computeFeatures(const OfmpcDiagnostics& diag, const ControlInput& input,
                              const ReferencePath& path, const FeatureContext& context) {
  const UnicycleLimits& limits = context.limits;
  const OfmpcParams& params = context.ofmpc;
  const FeatureOptions& scales = context.options;
  FeatureVector f;
  const Pose2& pose = input.pose;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  // World -> robot frame (x ahead, y to the left).
  const auto toRobot = [&](const Vec2& w) {
    return Vec2(c * w.x() + s * w.y(), -s * w.x() + c * w.y());
  };

  f(0) = diag.imminent ? 1.0f : 0.0f;
  f(1) = diag.risk ? 1.0f : 0.0f;
  const bool has_obstacle =
      diag.critical_obstacle >= 0 &&
      static_cast<std::size_t>(diag.critical_obstacle) < input.obstacles.size();
  f(2) = has_obstacle && std::isfinite(diag.t_ca) ? clamp1(diag.t_ca / scales.tca_scale_s, 0.0, 1.0)
                                                  : 1.0f;
  f(3) = has_obstacle && std::isfinite(diag.clearance)
             ? clamp1(params.guard_zone_m > 0.0 ? diag.clearance / params.guard_zone_m
                                                : (diag.clearance > 0.0 ? 1.0 : -1.0))
             : 1.0f;
  if (has_obstacle) {
    const ObstacleState& o = input.obstacles[static_cast<std::size_t>(diag.critical_obstacle)];
    const Vec2 v_robot = input.previous.v * Vec2(c, s);
    const Vec2 rel_v = toRobot(o.velocity - v_robot);
    f(4) = clamp1(rel_v.x() / scales.relative_speed_scale);
    f(5) = clamp1(rel_v.y() / scales.relative_speed_scale);
    const Vec2 rel_p = toRobot(o.position - Vec2(pose.x, pose.y));
    const double bearing = std::atan2(rel_p.y(), rel_p.x());
    f(12) = static_cast<float>(std::sin(bearing));
    f(13) = static_cast<float>(std::cos(bearing));
  } else {
    f(4) = f(5) = f(12) = f(13) = 0.0f;
  }

  // Path-relative state at OFMPC's progress point; the tangent from a short central difference.
  const double sp = diag.progress_s;
  const Vec2 on_path = path.pointAt(sp);
  const Vec2 tangent = path.pointAt(sp + 0.05) - path.pointAt(sp - 0.05);
  const double path_heading =
      tangent.squaredNorm() > 0.0 ? std::atan2(tangent.y(), tangent.x()) : pose.yaw;
  f(6) = static_cast<float>(wrapAngle(path_heading - pose.yaw) / kPi);
  const Vec2 offset = Vec2(pose.x, pose.y) - on_path;
  // Signed: positive when the robot is left of the path direction (cross product's sign).
  const double tn = tangent.norm();
  const double lateral =
      tn > 0.0 ? (tangent.x() * offset.y() - tangent.y() * offset.x()) / tn : offset.norm();
  f(7) = clamp1(lateral / scales.lateral_scale_m);
  f(8) = clamp1(input.previous.v / limits.v_max, 0.0, 1.0);
  f(9) = clamp1(input.previous.omega / limits.omega_max);
  const double goal_distance = (path.goal() - Vec2(pose.x, pose.y)).norm();
  f(10) = clamp1(goal_distance / scales.goal_scale_m, 0.0, 1.0);
  f(11) = goal_distance < scales.goal_proximity_m ? 1.0f : 0.0f;
  f(14) = std::isfinite(diag.static_clearance)
              ? clamp1(diag.static_clearance / scales.static_clearance_scale_m, 0.0, 1.0)
              : 1.0f;
  if (scales.set == FeatureSet::Lookahead) {
    const auto gapFeature = [&](double v_target) {
      const double gap = lookaheadContactGap(pose, input.previous.v, v_target, diag.nominal.omega,
                                             input.obstacles, context.robot_radius_m, limits.a_max,
                                             context.dt, scales.lookahead_steps);
      return std::isfinite(gap) ? clamp1(gap / scales.contact_gap_scale_m) : 1.0f;
    };
    f(0) = gapFeature(0.0);              // brake and wait
    f(11) = gapFeature(diag.nominal.v);  // go at the nominal speed
  }
  return f;
}

}  // namespace ofnav
