// The critics of the MPPI controller (control/mppi.hpp), modelled on Nav2's
// nav2_mppi_controller: each critic is a small unit that scores a whole batch of sampled
// trajectories at once and adds its cost into the batch cost array, so the optimiser only sums
// them. Each is a free function of (its parameters, the shared CriticData, costs) and can be
// tested on a hand-made batch.
//
// Arrays are struct-of-arrays, batch x time (Eigen, column-major: one time step of every sample
// is contiguous, so the per-step updates vectorise over the batch). Floats, as in Nav2: the
// batch is 1000 x 56 and float halves the memory traffic and doubles the SIMD width.
//
// Departures from Nav2, each because ofnav has no costmap:
//   - Distances come from the exact distance field (static) and from the obstacle discs
//     predicted at constant velocity at each trajectory point's time (dynamic), instead of an
//     inflated costmap's cost inverted to a distance.
//   - Path points are "invalid" (Nav2: in collision in the costmap) when the robot disc at that
//     point overlaps an obstacle disc at its current position.
// Nav2's goal-angle, twirling and cost critics are left out: the scenarios have no goal
// heading, and the obstacles critic covers the costmap. The path-angle critic is (it is in
// Nav2's default critic list, and without it a robot that starts facing away from its path
// never turns: turning left and turning right score the same and the softmax averages them to
// omega = 0).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/geometry/types.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav::mppi {

/// A batch of sampled trajectories. Column t is the state after control step t+1 (step t's
/// velocities vx(:, t), wz(:, t) are the ones applied during it, after the acceleration
/// limits).
struct Trajectories {
  Eigen::ArrayXXf vx, wz;     ///< applied velocities [m/s], [rad/s]
  Eigen::ArrayXXf x, y, yaw;  ///< poses at the end of each step [m, m, rad]
  void resize(Eigen::Index batch, Eigen::Index steps);
  Eigen::Index batch() const { return x.rows(); }
  Eigen::Index steps() const { return x.cols(); }
};

/// The reference ahead of the robot, resampled every `spacing_m` from the robot's progress
/// along it (Nav2's pruned, transformed plan; Nav2's plans come at the costmap resolution,
/// typically 0.05 m, and its critics' offsets count points, so the spacing is fixed).
struct LocalPath {
  Eigen::ArrayXf x, y;              ///< capacity; the first `size` entries are used [m]
  Eigen::ArrayXf arc;               ///< arc length from the first point [m]
  std::vector<std::uint8_t> valid;  ///< 0: an obstacle disc overlaps the robot there
  int size = 0;
};

/// The static clearance of DistanceField::clearanceAt as a float grid with a two-cell rim,
/// interpolated inline: the obstacles critic reads it at every point of every trajectory (56,000
/// reads a step), where DistanceField::clearanceAt's bounds handling and doubles cost 40 % of
/// the step. It plays the role of Nav2's costmap. The same values to float rounding (tested).
class ClearanceGrid {
 public:
  explicit ClearanceGrid(const DistanceField& field);
  /// Bilinear clearance [m] at a world point; values beyond 1e6 m (nothing blocked) read 1e6.
  float at(float x, float y) const {
    float gx = ax_ * x + bx_ * y + cx_;
    float gy = ay_ * x + by_ * y + cy_;
    // Outside the rim the value is the rim's (constant there): clamp into it.
    gx = gx < 0.0f ? 0.0f : (gx > max_x_ ? max_x_ : gx);
    gy = gy < 0.0f ? 0.0f : (gy > max_y_ ? max_y_ : gy);
    const int c = static_cast<int>(gx), r = static_cast<int>(gy);
    const float tx = gx - static_cast<float>(c), ty = gy - static_cast<float>(r);
    const float* p = values_.data() + static_cast<std::size_t>(r) * stride_ + c;
    const float lo = p[0] + tx * (p[1] - p[0]);
    const float hi = p[stride_] + tx * (p[stride_ + 1] - p[stride_]);
    return lo + ty * (hi - lo);
  }

 private:
  // Grid index coordinates (rim included, cell centres at integers) = A * world + c.
  float ax_ = 0, bx_ = 0, cx_ = 0, ay_ = 0, by_ = 0, cy_ = 0;
  float max_x_ = 0, max_y_ = 0;
  std::size_t stride_ = 0;
  std::vector<float> values_;
};

/// Scratch arrays the critics reuse (sized once by the controller, so scoring never
/// allocates); their contents mean nothing between calls.
struct CriticWorkspace {
  Eigen::ArrayXf a, b, c, d;  ///< batch-sized
  Eigen::ArrayXi index;       ///< batch-sized
  void resize(Eigen::Index batch);
};

/// Everything the critics read. `furthest_reached` caches furthestReachedPathPoint().
struct CriticData {
  CriticWorkspace& work;
  const Trajectories& trajectories;
  const LocalPath& path;
  const DistanceField& field;      ///< exact distances near obstacles
  const ClearanceGrid& clearance;  ///< the field's bilinear clearance, fast
  std::span<const ObstacleState> obstacles;
  UnicycleLimits limits;
  double robot_radius_m = 0.12;
  double model_dt = 0.05;
  Vec2 goal{0.0, 0.0};
  double goal_distance_m = 0.0;   ///< robot to goal, straight line [m]
  double remaining_path_m = 0.0;  ///< path length from the robot's progress to the goal [m]
  std::optional<int> furthest_reached;
  bool fail = false;  ///< set by the obstacles critic when every trajectory collides
};

/// The largest, over the batch, of the index of the local-path point nearest to each
/// trajectory's last point (Nav2's findPathFurthestReachedPoint): how far along the path the
/// batch reaches. Computed once per scoring and cached in data.furthest_reached.
int furthestReachedPathPoint(CriticData& data);

/// The fields every critic's table starts with: on/off and Nav2's cost power.
template <class V>
void describeCritic(V& v, bool& enabled, int& power) {
  v.flag({"enabled", "", 0, 1, "score with this critic"}, enabled);
  v.integer({"power", "", 1, 8, "costs += (weight * cost)^power"}, power);
}

struct ConstraintCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 4.0;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
  }
  void validate() const;
};
/// weight * sum_t (max(vx - v_max, 0) + max(v_min - vx, 0)) * dt: velocities outside the
/// limits (zero for samples that respect them; it matters when the limits change).
void constraintCritic(const ConstraintCriticParams& p, CriticData& data, Eigen::ArrayXf& costs);

struct GoalCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 5.0;
  double threshold_to_consider = 1.4;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
    v.number({"threshold_to_consider", "m", 0.0, 1e6,
              "it scores when the goal distance or the remaining path is below this"},
             threshold_to_consider);
  }
  void validate() const;
};
/// Near the goal, or with less than the threshold of path left: weight * mean_t |p_t - goal|.
/// (Nav2 checks only the distance to the goal; see goalCritic's comment.)
void goalCritic(const GoalCriticParams& p, CriticData& data, Eigen::ArrayXf& costs);

struct PathFollowCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 5.0;
  int offset_from_furthest = 5;
  double threshold_to_consider = 1.4;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
    v.integer({"offset_from_furthest", "points", 0, 100000,
               "path points beyond the furthest reached one"},
              offset_from_furthest);
    v.number(
        {"threshold_to_consider", "m", 0.0, 1e6, "remaining path length below which it is off"},
        threshold_to_consider);
  }
  void validate() const;
};
/// weight * |p_last - path[furthest + offset]| (the first valid point from there): pulls the
/// trajectories' ends along the path.
void pathFollowCritic(const PathFollowCriticParams& p, CriticData& data, Eigen::ArrayXf& costs);

struct PathAlignCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 14.0;
  double max_path_occupancy_ratio = 0.05;
  double occupancy_check_min_distance = 2.0;
  int offset_from_furthest = 20;
  int trajectory_point_step = 4;
  double threshold_to_consider = 0.5;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
    v.number(
        {"max_path_occupancy_ratio", "", 0.0, 1.0, "off when more of the path ahead is invalid"},
        max_path_occupancy_ratio);
    v.number({"occupancy_check_min_distance", "m", 0.0, 1e6, "path checked for that ratio"},
             occupancy_check_min_distance);
    v.integer({"offset_from_furthest", "points", 0, 100000,
               "off until the batch reaches this many points along"},
              offset_from_furthest);
    v.integer({"trajectory_point_step", "", 1, 100000, "every n-th trajectory point is compared"},
              trajectory_point_step);
    v.number(
        {"threshold_to_consider", "m", 0.0, 1e6, "remaining path length below which it is off"},
        threshold_to_consider);
  }
  void validate() const;
};
/// weight * mean over strided trajectory points of the distance to the path point at the same
/// arc length (the trajectory's integrated length matched to the path's), skipping invalid
/// path points: keeps the trajectories on the path, not just their ends.
void pathAlignCritic(const PathAlignCriticParams& p, CriticData& data, Eigen::ArrayXf& costs);

struct ObstaclesCriticParams {
  bool enabled = true;
  int power = 1;
  double critical_weight = 20.0;
  double repulsion_weight = 1.5;
  double collision_cost = 10000.0;  // Nav2's example configuration
  double collision_margin_distance = 0.1;
  double near_goal_distance = 0.5;
  double inflation_radius = 0.55;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"critical_weight", "", 0.0, 1e9, "weight of the critical (collision) cost"},
             critical_weight);
    v.number({"repulsion_weight", "", 0.0, 1e9, "weight of the repulsion cost"}, repulsion_weight);
    v.number({"collision_cost", "", 0.0, 1e12, "cost of a colliding trajectory"}, collision_cost);
    v.number({"collision_margin_distance", "m", 0.0, 100.0, "gap below which points are penalised"},
             collision_margin_distance);
    v.number({"near_goal_distance", "m", 0.0, 1e6, "no repulsion this close to the goal"},
             near_goal_distance);
    v.number({"inflation_radius", "m", 0.0, 100.0, "repulsion for gaps below it"},
             inflation_radius);
  }
  void validate() const;
  /// Nav2's critic is checked on the costmap's cells; here the static gap near obstacles is
  /// measured exactly (DistanceField::distanceLowerBound) and far from them read from the
  /// cheap bilinear clearance, which only feeds the repulsion.
};
/// Along each trajectory until its first collision (gap < 0 to a static obstacle or a predicted
/// obstacle disc): critical = sum (margin - gap) over points with gap < margin, repulsion = sum
/// (inflation_radius - gap) over points within the inflation radius (not near the goal). Cost
/// = critical_weight * (collision_cost if it collides, else critical) + repulsion_weight *
/// (repulsion - min over the batch) / steps. Sets data.fail when every trajectory collides.
void obstaclesCritic(const ObstaclesCriticParams& p, CriticData& data, Eigen::ArrayXf& costs);

struct PathAngleCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 2.0;
  int offset_from_furthest = 4;
  /// Nav2: 0.5; ofnav: 0, because at 20 deg/s a final turn of more than about 1 rad does not fit
  /// in the 2.8 s horizon, so without a heading term the robot stops short of the goal
  /// (docs/baselines.md).
  double threshold_to_consider = 0.0;
  double max_angle_to_furthest = 1.0;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
    v.integer({"offset_from_furthest", "points", 0, 100000,
               "the target is this many points beyond the furthest"},
              offset_from_furthest);
    v.number(
        {"threshold_to_consider", "m", 0.0, 1e6, "remaining path length below which it is off"},
        threshold_to_consider);
    v.number({"max_angle_to_furthest", "rad", 0.0, 3.2,
              "on only when the target is this far off the heading"},
             max_angle_to_furthest);
  }
  void validate() const;
};
/// When the robot's heading is more than max_angle_to_furthest off the direction to the path
/// point offset_from_furthest beyond the furthest reached one: weight * mean_t |angle between
/// the trajectory's heading and the direction from its point to that target| (Nav2's forward
/// preference mode).
void pathAngleCritic(const PathAngleCriticParams& p, const Pose2& robot, CriticData& data,
                     Eigen::ArrayXf& costs);

struct PreferForwardCriticParams {
  bool enabled = true;
  int power = 1;
  double weight = 5.0;
  double threshold_to_consider = 0.5;
  template <class V>
  void describe(V& v) {
    describeCritic(v, enabled, power);
    v.number({"weight", "", 0.0, 1e9, "critic weight"}, weight);
    v.number(
        {"threshold_to_consider", "m", 0.0, 1e6, "remaining path length below which it is off"},
        threshold_to_consider);
  }
  void validate() const;
};
/// weight * sum_t max(-vx, 0) * dt (zero for a robot that cannot reverse).
void preferForwardCritic(const PreferForwardCriticParams& p, CriticData& data,
                         Eigen::ArrayXf& costs);

}  // namespace ofnav::mppi
