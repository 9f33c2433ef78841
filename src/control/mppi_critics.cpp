#include "ofnav/control/mppi_critics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ofnav/common/validation.hpp"

namespace ofnav::mppi {

namespace {

// costs += (weight * cost)^power (Nav2 raises the weighted cost).
void addWeighted(Eigen::ArrayXf& costs, const Eigen::ArrayXf& cost, double weight, int power) {
  const auto w = static_cast<float>(weight);
  if (power == 1) {
    costs += w * cost;
  } else {
    costs += (w * cost).pow(static_cast<float>(power));
  }
}

}  // namespace

void Trajectories::resize(Eigen::Index batch, Eigen::Index steps) {
  vx.setZero(batch, steps);
  wz.setZero(batch, steps);
  x.setZero(batch, steps);
  y.setZero(batch, steps);
  yaw.setZero(batch, steps);
}

ClearanceGrid::ClearanceGrid(const DistanceField& field) {
  constexpr int kRim = 2;  // clearanceAt reads clearance() up to two cells outside the map
  const int w = field.width() + 2 * kRim, h = field.height() + 2 * kRim;
  stride_ = static_cast<std::size_t>(w);
  values_.resize(stride_ * static_cast<std::size_t>(h));
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      values_[static_cast<std::size_t>(r) * stride_ + static_cast<std::size_t>(c)] =
          static_cast<float>(std::min(field.clearance({c - kRim, r - kRim}), 1e6));
    }
  }
  // Index coordinates: cell centres at integers, shifted by the rim.
  const Vec2 g0 = field.worldToGrid({0.0, 0.0});
  const Vec2 gx = field.worldToGrid({1.0, 0.0}) - g0;
  const Vec2 gy = field.worldToGrid({0.0, 1.0}) - g0;
  const double shift = kRim - 0.5;
  ax_ = static_cast<float>(gx.x());
  bx_ = static_cast<float>(gy.x());
  cx_ = static_cast<float>(g0.x() + shift);
  ay_ = static_cast<float>(gx.y());
  by_ = static_cast<float>(gy.y());
  cy_ = static_cast<float>(g0.y() + shift);
  max_x_ = static_cast<float>(w - 1) - 1e-3f;
  max_y_ = static_cast<float>(h - 1) - 1e-3f;
}

void CriticWorkspace::resize(Eigen::Index batch) {
  a.setZero(batch);
  b.setZero(batch);
  c.setZero(batch);
  d.setZero(batch);
  index.setZero(batch);
}

int furthestReachedPathPoint(CriticData& data) {
  if (data.furthest_reached) return *data.furthest_reached;
  const Trajectories& tr = data.trajectories;
  const LocalPath& path = data.path;
  const Eigen::Index last = tr.steps() - 1;
  Eigen::ArrayXf& best = data.work.a;
  Eigen::ArrayXf& d2 = data.work.b;
  Eigen::ArrayXi& index = data.work.index;
  best.setConstant(std::numeric_limits<float>::infinity());
  index.setZero();
  // Vectorised over the batch, one path point at a time; the first nearest point wins ties.
  for (int j = 0; j < path.size; ++j) {
    d2 = (tr.x.col(last) - path.x(j)).square() + (tr.y.col(last) - path.y(j)).square();
    index = (d2 < best).select(j, index);
    best = best.min(d2);
  }
  const int furthest = path.size > 0 ? index.maxCoeff() : 0;
  data.furthest_reached = furthest;
  return furthest;
}

void ConstraintCriticParams::validate() const {
  validateTable(*this, "mppi.constraint");
}

void constraintCritic(const ConstraintCriticParams& p, CriticData& data, Eigen::ArrayXf& costs) {
  if (!p.enabled) return;
  const Trajectories& tr = data.trajectories;
  const auto v_max = static_cast<float>(data.limits.v_max);
  const auto v_min = static_cast<float>(data.limits.v_min);
  Eigen::ArrayXf& cost = data.work.a;
  cost.setZero();
  for (Eigen::Index t = 0; t < tr.steps(); ++t) {
    cost += (tr.vx.col(t) - v_max).max(0.0f) + (v_min - tr.vx.col(t)).max(0.0f);
  }
  cost *= static_cast<float>(data.model_dt);
  addWeighted(costs, cost, p.weight, p.power);
}

void GoalCriticParams::validate() const {
  validateTable(*this, "mppi.goal");
}

void goalCritic(const GoalCriticParams& p, CriticData& data, Eigen::ArrayXf& costs) {
  // On near the goal (Nav2), and also once the path is nearly used up (ofnav): a robot that
  // turns at 20 deg/s can overshoot by more than the threshold (its turning radius at 0.5 m/s is
  // 1.4 m), and with the path critics off nothing else would bring it back.
  if (!p.enabled || (data.goal_distance_m >= p.threshold_to_consider &&
                     data.remaining_path_m >= p.threshold_to_consider)) {
    return;
  }
  const Trajectories& tr = data.trajectories;
  const auto gx = static_cast<float>(data.goal.x());
  const auto gy = static_cast<float>(data.goal.y());
  Eigen::ArrayXf& cost = data.work.c;
  cost.setZero();
  for (Eigen::Index t = 0; t < tr.steps(); ++t) {
    cost += ((tr.x.col(t) - gx).square() + (tr.y.col(t) - gy).square()).sqrt();
  }
  cost /= static_cast<float>(tr.steps());
  addWeighted(costs, cost, p.weight, p.power);
}

void PathFollowCriticParams::validate() const {
  validateTable(*this, "mppi.path_follow");
}

void pathFollowCritic(const PathFollowCriticParams& p, CriticData& data, Eigen::ArrayXf& costs) {
  const LocalPath& path = data.path;
  if (!p.enabled || path.size < 2 || data.remaining_path_m < p.threshold_to_consider) return;
  const int furthest = furthestReachedPathPoint(data);
  int index = std::min(furthest + p.offset_from_furthest, path.size - 1);
  // Drive past a dynamic obstacle on the path, not into it: the first valid point from there.
  while (index < path.size - 2 && !path.valid[static_cast<std::size_t>(index)]) ++index;
  const Trajectories& tr = data.trajectories;
  const Eigen::Index last = tr.steps() - 1;
  Eigen::ArrayXf& cost = data.work.c;
  cost = ((tr.x.col(last) - path.x(index)).square() + (tr.y.col(last) - path.y(index)).square())
             .sqrt();
  addWeighted(costs, cost, p.weight, p.power);
}

void PathAlignCriticParams::validate() const {
  validateTable(*this, "mppi.path_align");
}

void pathAlignCritic(const PathAlignCriticParams& p, CriticData& data, Eigen::ArrayXf& costs) {
  const LocalPath& path = data.path;
  if (!p.enabled || path.size < 2 || data.remaining_path_m < p.threshold_to_consider) return;
  // Only while the batch actually tracks the path (not while crawling or turning onto it).
  const int furthest = furthestReachedPathPoint(data);
  if (furthest < p.offset_from_furthest) return;

  // Off when dynamic obstacles block much of the path ahead: the obstacles critic leads there.
  int check_end = path.size - 1;
  for (int i = std::max(furthest, 1); i < path.size - 1; ++i) {
    if (path.arc(i) > p.occupancy_check_min_distance) {
      check_end = i;
      break;
    }
  }
  int invalid = 0;
  for (int i = 0; i < check_end; ++i) {
    if (!path.valid[static_cast<std::size_t>(i)]) ++invalid;
    if (invalid > 2 && static_cast<double>(invalid) / check_end > p.max_path_occupancy_ratio) {
      return;
    }
  }

  const Trajectories& tr = data.trajectories;
  const int step = p.trajectory_point_step;
  const float spacing = path.size > 1 ? path.arc(1) : 1.0f;
  Eigen::ArrayXf& cost = data.work.c;
  for (Eigen::Index b = 0; b < tr.batch(); ++b) {
    float integrated = 0.0f, summed = 0.0f;
    int samples = 0;
    float px = tr.x(b, 0), py = tr.y(b, 0);
    for (Eigen::Index t = step; t < tr.steps(); t += step) {
      const float x = tr.x(b, t), y = tr.y(b, t);
      integrated += std::sqrt((x - px) * (x - px) + (y - py) * (y - py));
      px = x;
      py = y;
      // The path point whose arc length is closest to the trajectory's integrated length
      // (uniform spacing except the last segment, which may be shorter).
      int i = std::min(static_cast<int>(integrated / spacing + 0.5f), path.size - 1);
      if (i == path.size - 1 &&
          std::abs(path.arc(i - 1) - integrated) < std::abs(path.arc(i) - integrated)) {
        --i;
      }
      if (!path.valid[static_cast<std::size_t>(i)]) continue;
      const float dx = path.x(i) - x, dy = path.y(i) - y;
      summed += std::sqrt(dx * dx + dy * dy);
      ++samples;
    }
    cost(b) = samples > 0 ? summed / static_cast<float>(samples) : 0.0f;
  }
  addWeighted(costs, cost, p.weight, p.power);
}

void ObstaclesCriticParams::validate() const {
  validateTable(*this, "mppi.obstacles");
}

void obstaclesCritic(const ObstaclesCriticParams& p, CriticData& data, Eigen::ArrayXf& costs) {
  if (!p.enabled) return;
  const Trajectories& tr = data.trajectories;
  const DistanceField& field = data.field;
  const double r = data.robot_radius_m;
  const auto margin = static_cast<float>(p.collision_margin_distance);
  const auto inflation = static_cast<float>(p.inflation_radius);
  const float repulsion_gap = inflation - static_cast<float>(r);  // centre distance < inflation
  const bool near_goal = data.goal_distance_m < p.near_goal_distance;
  // clearanceAt over-estimates the exact distance by at most 0.354 cells (distance_field.hpp);
  // where it could be within the margin, measure exactly.
  const double slack = 0.36 * field.resolution();
  const double exact_cap = r + p.collision_margin_distance;

  Eigen::ArrayXf& critical = data.work.a;
  Eigen::ArrayXf& repulsion = data.work.b;
  Eigen::ArrayXf& collided = data.work.c;  // 1 once a trajectory has collided
  Eigen::ArrayXf& gap = data.work.d;
  critical.setZero();
  repulsion.setZero();
  collided.setZero();
  for (Eigen::Index t = 0; t < tr.steps(); ++t) {
    // Static gaps (a gather from the field: scalar), only for trajectories still alive.
    for (Eigen::Index b = 0; b < tr.batch(); ++b) {
      if (collided(b) > 0.0f) {
        gap(b) = std::numeric_limits<float>::infinity();
        continue;
      }
      const double approx = data.clearance.at(tr.x(b, t), tr.y(b, t)) - r;
      double g = approx;
      if (approx - slack < p.collision_margin_distance) {
        const double lower = field.distanceLowerBound({tr.x(b, t), tr.y(b, t)}, exact_cap);
        g = lower < exact_cap ? lower - r : std::max(approx, lower - r);
      }
      gap(b) = static_cast<float>(g);
    }
    // Dynamic gaps: each obstacle disc predicted at constant velocity at this point's time.
    // An obstacle farther from the batch's bounding box at this time than the repulsion (and
    // margin) zone cannot change any cost, so it is skipped: the costs are the same.
    const double time = static_cast<double>(t + 1) * data.model_dt;
    const float x_lo = tr.x.col(t).minCoeff(), x_hi = tr.x.col(t).maxCoeff();
    const float y_lo = tr.y.col(t).minCoeff(), y_hi = tr.y.col(t).maxCoeff();
    const float zone = std::max(repulsion_gap, margin) + 1e-3f;  // slack for float rounding
    for (const ObstacleState& o : data.obstacles) {
      if (!o.present) continue;
      const Vec2 c = predictConstantVelocity(o, time);
      const float ox =
          std::max({x_lo - static_cast<float>(c.x()), 0.0f, static_cast<float>(c.x()) - x_hi});
      const float oy =
          std::max({y_lo - static_cast<float>(c.y()), 0.0f, static_cast<float>(c.y()) - y_hi});
      if (std::sqrt(ox * ox + oy * oy) - static_cast<float>(r + o.radius) >= zone) continue;
      const auto cx = static_cast<float>(c.x()), cy = static_cast<float>(c.y());
      const auto reach = static_cast<float>(r + o.radius);
      gap = gap.min(((tr.x.col(t) - cx).square() + (tr.y.col(t) - cy).square()).sqrt() - reach);
    }
    // Points after a trajectory's first collision do not count (Nav2 stops scoring there).
    const auto alive = collided == 0.0f;
    const auto hit = alive && gap < 0.0f;
    const auto scored = alive && gap >= 0.0f;
    critical += (scored && gap < margin).select(margin - gap, 0.0f);
    if (!near_goal) repulsion += (scored && gap < repulsion_gap).select(inflation - gap, 0.0f);
    collided = hit.select(1.0f, collided);
  }
  data.fail = (collided > 0.0f).all();
  // Repulsion is a preference: normalised by the horizon and by the batch's best, as in Nav2.
  const float min_repulsion = repulsion.minCoeff();
  const auto raw = (collided > 0.0f).select(static_cast<float>(p.collision_cost), critical);
  const auto cw = static_cast<float>(p.critical_weight);
  const auto rw = static_cast<float>(p.repulsion_weight);
  const float steps = static_cast<float>(tr.steps());
  if (p.power == 1) {
    costs += cw * raw + rw * (repulsion - min_repulsion) / steps;
  } else {
    costs += (cw * raw + rw * (repulsion - min_repulsion) / steps).pow(static_cast<float>(p.power));
  }
}

void PathAngleCriticParams::validate() const {
  validateTable(*this, "mppi.path_angle");
}

void pathAngleCritic(const PathAngleCriticParams& p, const Pose2& robot, CriticData& data,
                     Eigen::ArrayXf& costs) {
  const LocalPath& path = data.path;
  // One point is enough (the goal, once the progress has reached the end of the path).
  if (!p.enabled || path.size < 1 || data.remaining_path_m < p.threshold_to_consider) return;
  const int furthest = furthestReachedPathPoint(data);
  const int index = std::min(furthest + p.offset_from_furthest, path.size - 1);
  const float tx = path.x(index), ty = path.y(index);
  const double to_target =
      std::atan2(static_cast<double>(ty) - robot.y, static_cast<double>(tx) - robot.x);
  if (std::abs(wrapAngle(to_target - robot.yaw)) < p.max_angle_to_furthest) return;
  const Trajectories& tr = data.trajectories;
  Eigen::ArrayXf& cost = data.work.c;
  Eigen::ArrayXf& diff = data.work.d;
  constexpr float kPi = 3.14159265358979f;
  cost.setZero();
  for (Eigen::Index t = 0; t < tr.steps(); ++t) {
    // |wrap(heading - bearing)| for each sample; the wrap into [-pi, pi) by one fold suffices
    // (both angles are within a few turns of each other).
    diff = tr.yaw.col(t) - (ty - tr.y.col(t)).binaryExpr(tx - tr.x.col(t), [](float y, float x) {
      return std::atan2(y, x);
    });
    diff = diff - 2.0f * kPi * ((diff + kPi) / (2.0f * kPi)).floor();
    cost += diff.abs();
  }
  cost /= static_cast<float>(tr.steps());
  addWeighted(costs, cost, p.weight, p.power);
}

void PreferForwardCriticParams::validate() const {
  validateTable(*this, "mppi.prefer_forward");
}

void preferForwardCritic(const PreferForwardCriticParams& p, CriticData& data,
                         Eigen::ArrayXf& costs) {
  if (!p.enabled || data.remaining_path_m < p.threshold_to_consider) return;
  const Trajectories& tr = data.trajectories;
  Eigen::ArrayXf& cost = data.work.a;
  cost.setZero();
  for (Eigen::Index t = 0; t < tr.steps(); ++t) cost += (-tr.vx.col(t)).max(0.0f);
  cost *= static_cast<float>(data.model_dt);
  addWeighted(costs, cost, p.weight, p.power);
}

}  // namespace ofnav::mppi
