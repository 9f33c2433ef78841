#include "ofnav/control/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"

namespace ofnav {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGoalScore = 1e9;  ///< above any progress; minus the arrival step

int wholeSteps(double seconds, double dt) {
  return std::max(1, static_cast<int>(std::lround(seconds / dt)));
}

}  // namespace

void OracleParams::validate() const {
  validateTable(*this, "oracle");
  if (replan_s > horizon_s) {
    throw std::invalid_argument("oracle.replan_s = " + std::to_string(replan_s) +
                                " is longer than oracle.horizon_s = " + std::to_string(horizon_s));
  }
}

Oracle::Oracle(const DistanceField& field, const UnicycleLimits& limits, double robot_radius_m,
               double dt, double goal_tolerance_m, std::unique_ptr<ObstacleFuture> future,
               OracleParams params)
    : field_(field),
      limits_(limits),
      robot_radius_(robot_radius_m),
      dt_(dt),
      goal_tolerance_(goal_tolerance_m),
      future_(std::move(future)),
      params_(params) {
  params_.validate();
  limits_.validate();
  requireInRange(robot_radius_m, 1e-6, 100.0, "oracle", "robot_radius_m");
  requireInRange(dt, 1e-6, 10.0, "oracle", "dt");
  requireInRange(goal_tolerance_m, 0.0, 100.0, "oracle", "goal_tolerance_m");
  if (!future_) {
    throw std::invalid_argument(
        "controller 'oracle' needs the obstacles' true future, which only an evaluation of "
        "non-reacting traffic can give (it is not a deployable controller)");
  }
  segment_steps_ = wholeSteps(params_.segment_s, dt);
  layers_ = std::max(1, static_cast<int>(std::ceil(wholeSteps(params_.horizon_s, dt) /
                                                   static_cast<double>(segment_steps_))));
  replan_steps_ = wholeSteps(params_.replan_s, dt);
  segment_travel_ =
      std::max(std::abs(limits_.v_max), std::abs(limits_.v_min)) * segment_steps_ * dt;
  // Forward speeds evenly across [0, v_max]; a robot that can reverse adds v_min.
  for (int i = limits_.v_min < 0.0 ? -1 : 0; i < params_.speed_levels; ++i) {
    const double v = i < 0 ? limits_.v_min
                           : limits_.v_max * i / static_cast<double>(params_.speed_levels - 1);
    for (int j = 0; j < params_.turn_levels; ++j) {
      const double w = params_.turn_levels == 1
                           ? 0.0
                           : -limits_.omega_max + 2.0 * limits_.omega_max * j /
                                                      static_cast<double>(params_.turn_levels - 1);
      targets_.push_back({v, w});
    }
  }
}

void Oracle::doReset(const ReferencePath& path) {
  path_ = std::make_unique<ReferencePath>(path);
  have_plan_ = false;
  searches_ = 0;
  no_clear_plan_ = 0;
}

std::vector<ControllerCounter> Oracle::counters() const {
  return {{"oracle_searches", searches_}, {"oracle_no_clear_plan", no_clear_plan_}};
}

bool Oracle::clear(const Vec2& p, int step, bool check_static) const {
  if (check_static && !field_.isClear(p, robot_radius_ + params_.margin_m)) return false;
  const auto states = future_->at(step);
  for (int i : relevant_) {
    const ObstacleState& o = states[static_cast<std::size_t>(i)];
    if (!o.present) continue;
    const double r = robot_radius_ + o.radius + params_.margin_m;
    if ((p - o.position).squaredNorm() < r * r) return false;
  }
  return true;
}

double Oracle::score(const Vec2& p, double s) const {
  return s - params_.lateral_weight * (p - path_->pointAt(s)).norm();
}

bool Oracle::expand(const Node& from, int primitive, int first_step, Node& child) {
  child = from;
  child.primitive = primitive;
  const UnicycleCommand target = targets_[static_cast<std::size_t>(primitive)];
  // The static check is skipped for a segment that cannot reach a wall: the robot moves at most
  // segment_travel_ in it, and a lower bound on its distance from walls covers that.
  const double need = robot_radius_ + params_.margin_m + segment_travel_;
  const bool check_static = field_.distanceLowerBound(Vec2(from.pose.x, from.pose.y), need) < need;
  for (int k = 0; k < segment_steps_; ++k) {
    child.command = applyLimits(target, child.command, limits_, dt_);
    child.pose = integrateArc(child.pose, child.command, dt_);
    const Vec2 p(child.pose.x, child.pose.y);
    // As the episode checks: the robot after its move against the obstacles after theirs.
    if (!clear(p, first_step + k + 1, check_static)) return false;
    ++child.clear_steps;
    if ((p - path_->goal()).norm() <= goal_tolerance_) {
      child.at_goal = true;
      child.s = path_->length();
      child.score = kGoalScore - child.clear_steps;
      return true;
    }
  }
  const Vec2 p(child.pose.x, child.pose.y);
  const double reach = segment_travel_ + 0.2;
  child.s = path_->project(p, from.s - reach, from.s + reach).s;
  child.score = score(p, child.s);
  return true;
}

void Oracle::search(const Pose2& pose, const UnicycleCommand& previous, int step, int layers,
                    int beam_width, Plan& plan) {
  ++searches_;
  const int last = step + layers * segment_steps_;
  future_->extendTo(last + 1);
  // Only the obstacles that come within the robot's reach over the horizon are checked.
  relevant_.clear();
  const double reach =
      std::max(std::abs(limits_.v_max), std::abs(limits_.v_min)) * (last - step) * dt_ +
      robot_radius_ + params_.margin_m;
  const Vec2 from(pose.x, pose.y);
  for (std::size_t i = 0; i < future_->size(); ++i) {
    for (int k = step; k <= last; ++k) {
      const ObstacleState& o = future_->at(k)[i];
      if (o.present && (o.position - from).norm() < reach + o.radius) {
        relevant_.push_back(static_cast<int>(i));
        break;
      }
    }
  }
  layers_nodes_.resize(static_cast<std::size_t>(layers) + 1);
  for (auto& l : layers_nodes_) l.clear();
  Node root;
  root.pose = pose;
  root.command = previous;
  root.s = path_->project(Vec2(pose.x, pose.y)).s;
  root.score = score(Vec2(pose.x, pose.y), root.s);
  layers_nodes_[0].push_back(root);

  // The best end found: a goal, else the deepest clear node with the best score, else the
  // branch that stayed clear longest (a collision is then unavoidable within this search).
  int best_layer = 0, best_index = 0;
  Node best = root;
  const auto better = [](const Node& a, const Node& b) {
    if (a.at_goal != b.at_goal) return a.at_goal;
    // Both at the goal: the earlier arrival (its score says so).
    if (!a.at_goal && a.clear_steps != b.clear_steps) return a.clear_steps > b.clear_steps;
    return a.score > b.score;
  };
  int dead_layer = -1, dead_parent = -1, dead_primitive = -1;
  Node dead;
  dead.clear_steps = -1;

  const double v_bin = limits_.v_max / std::max(1, params_.speed_levels - 1);
  const double w_bin = 2.0 * limits_.omega_max / std::max(1, params_.turn_levels - 1);
  for (int layer = 0; layer < layers; ++layer) {
    const auto& parents = layers_nodes_[static_cast<std::size_t>(layer)];
    if (parents.empty()) break;
    children_.clear();
    const int first_step = step + layer * segment_steps_;
    for (std::size_t pi = 0; pi < parents.size(); ++pi) {
      const Node& parent = parents[pi];
      if (parent.at_goal) continue;
      for (int prim = 0; prim < static_cast<int>(targets_.size()); ++prim) {
        Node child;
        const bool ok = expand(parent, prim, first_step, child);
        child.parent = static_cast<int>(pi);
        if (!ok) {
          if (child.clear_steps > dead.clear_steps ||
              (child.clear_steps == dead.clear_steps && child.score > dead.score)) {
            dead = child;
            dead_layer = layer;
            dead_parent = static_cast<int>(pi);
            dead_primitive = prim;
          }
          continue;
        }
        children_.push_back(child);
      }
    }
    // Merge per lattice cell (the child with the best score stays), then keep the beam.
    keyed_.clear();
    for (std::size_t i = 0; i < children_.size(); ++i) {
      const Node& c = children_[i];
      const auto cx = static_cast<std::int64_t>(std::floor(c.pose.x / params_.cell_m));
      const auto cy = static_cast<std::int64_t>(std::floor(c.pose.y / params_.cell_m));
      // integrateArc keeps the yaw in (-pi, pi].
      const auto ch =
          static_cast<std::int64_t>(std::floor((c.pose.yaw + kPi) / params_.heading_bin_rad));
      const auto cv = static_cast<std::int64_t>(std::lround(c.command.v / v_bin));
      const auto cw = static_cast<std::int64_t>(std::lround(c.command.omega / w_bin));
      const std::uint64_t key = (static_cast<std::uint64_t>(cx & 0xFFFFF) << 44) ^
                                (static_cast<std::uint64_t>(cy & 0xFFFFF) << 24) ^
                                (static_cast<std::uint64_t>(ch & 0x3FF) << 14) ^
                                (static_cast<std::uint64_t>(cv & 0x7F) << 7) ^
                                static_cast<std::uint64_t>(cw & 0x7F);
      keyed_.push_back({key, static_cast<int>(i)});
    }
    std::sort(keyed_.begin(), keyed_.end(), [&](const Keyed& a, const Keyed& b) {
      if (a.key != b.key) return a.key < b.key;
      const Node& na = children_[static_cast<std::size_t>(a.index)];
      const Node& nb = children_[static_cast<std::size_t>(b.index)];
      if (na.score != nb.score) return na.score > nb.score;
      return a.index < b.index;
    });
    kept_.clear();
    for (std::size_t i = 0; i < keyed_.size(); ++i) {
      if (i == 0 || keyed_[i].key != keyed_[i - 1].key) kept_.push_back(keyed_[i].index);
    }
    const auto by_score = [&](int a, int b) {
      const Node& na = children_[static_cast<std::size_t>(a)];
      const Node& nb = children_[static_cast<std::size_t>(b)];
      if (na.score != nb.score) return na.score > nb.score;
      return a < b;
    };
    const std::size_t beam = static_cast<std::size_t>(beam_width);
    if (kept_.size() > beam) {
      std::partial_sort(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(beam),
                        kept_.end(), by_score);
      kept_.resize(beam);
    } else {
      std::sort(kept_.begin(), kept_.end(), by_score);
    }
    auto& next = layers_nodes_[static_cast<std::size_t>(layer) + 1];
    for (int i : kept_) {
      next.push_back(children_[static_cast<std::size_t>(i)]);
      if (better(next.back(), best)) {
        best = next.back();
        best_layer = layer + 1;
        best_index = static_cast<int>(next.size()) - 1;
      }
    }
  }

  // The chain of primitives to the chosen end, replayed into per-step commands.
  primitives_.clear();
  plan.start_step = step;
  int layer = best_layer, index = best_index;
  if (dead.clear_steps > best.clear_steps && !best.at_goal) {
    primitives_.push_back(dead_primitive);
    layer = dead_layer;
    index = dead_parent;
  }
  while (layer > 0) {
    const Node& n = layers_nodes_[static_cast<std::size_t>(layer)][static_cast<std::size_t>(index)];
    primitives_.push_back(n.primitive);
    index = n.parent;
    --layer;
  }
  std::reverse(primitives_.begin(), primitives_.end());
  plan.commands.clear();
  UnicycleCommand u = previous;
  for (int prim : primitives_) {
    const UnicycleCommand target = targets_[static_cast<std::size_t>(prim)];
    for (int k = 0; k < segment_steps_; ++k) {
      u = applyLimits(target, u, limits_, dt_);
      plan.commands.push_back(u);
    }
  }
  const bool all_dead = best.clear_steps < layers * segment_steps_ && !best.at_goal;
  plan.clear_steps = all_dead ? std::max(best.clear_steps, dead.clear_steps) : best.clear_steps;
  plan.at_goal = best.at_goal;
  if (all_dead) ++no_clear_plan_;
}

ControlResult Oracle::doCompute(const ControlInput& input) {
  const int step = input.step;
  const Vec2 p(input.pose.x, input.pose.y);
  ControlResult result;
  if ((p - path_->goal()).norm() <= goal_tolerance_) {
    result.command = applyLimits({0.0, 0.0}, input.previous, limits_, dt_);
    result.status = ControlStatus::AtGoal;
    have_plan_ = false;
    return result;
  }
  const int into = have_plan_ ? step - plan_.start_step : -1;
  const bool exhausted = !have_plan_ || into < 0 || into >= static_cast<int>(plan_.commands.size());
  if (exhausted || into >= replan_steps_) {
    search(input.pose, input.previous, step, layers_, params_.beam_width, candidate_);
    // Every branch collided: before accepting a collision, look twice as far with a beam
    // `rescue_factor` times as wide (rare, so its cost is small on average).
    if (!candidate_.at_goal && candidate_.clear_steps < layers_ * segment_steps_ &&
        params_.rescue_factor > 1) {
      search(input.pose, input.previous, step, 2 * layers_,
             params_.beam_width * params_.rescue_factor, rescue_);
      if (rescue_.at_goal || rescue_.clear_steps > candidate_.clear_steps) {
        std::swap(candidate_, rescue_);
      }
    }
    const int old_clear = exhausted ? -1 : plan_.clear_steps - into;
    // Keep the plan being executed when the new search found nothing that stays clear as long.
    if (exhausted || candidate_.at_goal ||
        (!plan_.at_goal && candidate_.clear_steps >= old_clear)) {
      std::swap(plan_, candidate_);
      have_plan_ = true;
    }
  }
  const int k = step - plan_.start_step;
  if (k < 0 || k >= static_cast<int>(plan_.commands.size())) {
    // No plan covers this step (a search with no primitive at all): brake.
    result.command = applyLimits({0.0, 0.0}, input.previous, limits_, dt_);
    result.status = ControlStatus::NoValidCommand;
    return result;
  }
  result.command = plan_.commands[static_cast<std::size_t>(k)];
  // Slowing down is how the plan keeps clear (or stops at a wall): reported as braking.
  if (result.command.v < input.previous.v) result.status = ControlStatus::Braking;
  return result;
}

}  // namespace ofnav
