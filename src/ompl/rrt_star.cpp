#include "ofnav/ompl/rrt_star.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <time.h>  // clock_gettime(CLOCK_THREAD_CPUTIME_ID): POSIX

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include "ofnav/planning/path_utils.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav::ompl {

namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;
using Clock = std::chrono::steady_clock;

/// Radius of the disc that stands for a point robot: isClear(p, 0) holds inside obstacles too.
constexpr double kPointRobotRadiusM = 1e-6;

/// The streams of PlanRequest::seed, one per OMPL RNG (ofnav::Rng::split, like the scenario's).
enum Stream : std::uint64_t { kSampler = 1, kPlanner = 2, kSimplifier = 3 };

/// OMPL seeds std::mt19937, which keeps 32 bits of a seed: hand it exactly those.
std::uint32_t streamSeed(std::uint64_t seed, Stream stream) {
  return static_cast<std::uint32_t>(Rng(seed).split(stream).next());
}

/// CPU time [s] the calling thread has used. Unlike the wall clock it is not stretched by other
/// threads and processes competing for the cores (the harness runs episodes in parallel), so a
/// cap on it does not end a search early on a busy machine.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void silenceOmplLog() {
  static std::once_flag once;
  std::call_once(once, [] { ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE); });
}

Vec2 toVec(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

/// OMPL's uniform sampler over the bounds, with its RNG seeded from the request.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// RRT* with its RNG (the goal-bias draws) seeded from the request.
class SeededRrtStar final : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
  std::size_t treeSize() const { return nn_ ? nn_->size() : 0; }
};

/// The path simplifier with its RNG seeded from the request.
class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

/// Valid: inside the map, and the robot disc there touches no obstacle (exact).
class DiscValidity final : public ob::StateValidityChecker {
 public:
  DiscValidity(ob::SpaceInformation* si, const PlanningMap& map, double radius)
      : StateValidityChecker(si), map_(map), radius_(radius) {}
  bool isValid(const ob::State* state) const override { return valid(toVec(state)); }
  bool valid(const Vec2& p) const {
    return map_.grid().worldToCell(p).has_value() && map_.distanceField().isClear(p, radius_);
  }

 private:
  const PlanningMap& map_;
  double radius_;
};

/// Valid: the disc swept along the straight segment touches no obstacle (exact-conservative,
/// PlanningMap::segmentFree). Both endpoints inside the (convex) map keep the segment inside.
class SweptDiscValidator final : public ob::MotionValidator {
 public:
  SweptDiscValidator(ob::SpaceInformation* si, const PlanningMap& map, const DiscValidity& state,
                     double radius)
      : MotionValidator(si), map_(map), state_(state), radius_(radius) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = state_.valid(toVec(s2)) && map_.segmentFree(toVec(s1), toVec(s2), radius_);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  /// The variant that reports the last valid state: walks the segment in quarter-cell steps.
  /// RRT* and the simplifier steps used here do not call it; OMPL's interface requires it.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Vec2 a = toVec(s1), b = toVec(s2);
    const int n = std::max(
        1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * map_.grid().resolution()))));
    double last = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (!state_.valid(a + (b - a) * t)) break;
      last = t;
    }
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, last, last_valid.first);
    last_valid.second = last;
    return false;
  }

 private:
  const PlanningMap& map_;
  const DiscValidity& state_;
  double radius_;
};

/// The world-axis bounding box of the (possibly rotated) map rectangle.
ob::RealVectorBounds mapBounds(const OccupancyGrid& grid) {
  const Pose2& o = grid.origin();
  const double w = grid.width() * grid.resolution(), h = grid.height() * grid.resolution();
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, o.x + std::min({0.0, c * w, -s * h, c * w - s * h}));
  bounds.setHigh(0, o.x + std::max({0.0, c * w, -s * h, c * w - s * h}));
  bounds.setLow(1, o.y + std::min({0.0, s * w, c * h, s * w + c * h}));
  bounds.setHigh(1, o.y + std::max({0.0, s * w, c * h, s * w + c * h}));
  return bounds;
}

/// OMPL's PathSimplifier::simplify() without its B-spline smoothing (which adds dozens of
/// vertices per segment, and with them turns for the controller) and without its wall-clock
/// termination (so the result is a function of the seed): shortcutting, vertex reduction and
/// the collapse of close vertices, each repeated while it improves the path, at most 5 times as
/// simplify() does.
void simplify(og::PathSimplifier& simplifier, og::PathGeometric& path) {
  constexpr int kRounds = 5;
  for (int k = 0; k < kRounds && simplifier.shortcutPath(path); ++k) {
  }
  for (int k = 0; k < kRounds && simplifier.reduceVertices(path); ++k) {
  }
  simplifier.collapseCloseVertices(path);
  for (int k = 0; k < kRounds && simplifier.reduceVertices(path); ++k) {
  }
}

/// plan() without the timing: the statuses, the OMPL problem, the solve and the path.
PlanResult search(const PlanningMap& map, const RrtStarOptions& options,
                  const std::vector<std::int32_t>& components, const PlanRequest& request,
                  Clock::time_point t0) {
  const double cpu0 = threadCpuSeconds();
  PlanResult result;
  const auto finish = [&result](PlanStatus s) {
    result.status = s;
    return std::move(result);
  };
  const GridEndpoints endpoints = gridEndpoints(map, request);
  if (endpoints.status != PlanStatus::Success) return finish(endpoints.status);
  const OccupancyGrid& grid = map.grid();
  const double radius = std::max(map.options().inflation_radius_m, kPointRobotRadiusM);

  // The OMPL problem: R^2 over the map, disc validity, swept-disc motions, path length.
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  space->setBounds(mapBounds(grid));
  const std::uint32_t sampler_seed = streamSeed(request.seed, kSampler);
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto validity = std::make_shared<DiscValidity>(si.get(), map, radius);
  si->setStateValidityChecker(validity);
  si->setMotionValidator(std::make_shared<SweptDiscValidator>(si.get(), map, *validity, radius));
  si->setup();

  if (!validity->valid(request.start)) return finish(PlanStatus::StartOccupied);
  if (!validity->valid(request.goal)) return finish(PlanStatus::GoalOccupied);
  if (components[grid.index(endpoints.start)] != components[grid.index(endpoints.goal)]) {
    return finish(PlanStatus::NoPath);
  }

  ob::ScopedState<> start(space), goal(space);
  start[0] = request.start.x();
  start[1] = request.start.y();
  goal[0] = request.goal.x();
  goal[1] = request.goal.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  // RRT* reaches the goal only by adding the goal sample itself (goal bias), a copy of the goal
  // state, so the default threshold (machine epsilon) means "exactly the goal".
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  auto planner = std::make_shared<SeededRrtStar>(si, streamSeed(request.seed, kPlanner));
  if (options.range_m > 0.0) planner->setRange(options.range_m);
  planner->setGoalBias(options.goal_bias);
  planner->setRewireFactor(options.rewire_factor);
  planner->setProblemDefinition(pdef);
  planner->setup();

  // Three bounds, the first reached wins: the iteration budget (the deterministic one), the
  // CPU-time cap of the options, and the request's wall-clock budget (as for every planner).
  // The clocks are read every 8 iterations (a thread-CPU-time read is a system call).
  const std::size_t budget = std::min(options.iterations, request.limits.max_expansions);
  const bool wall_timed = request.limits.max_time_s < 3.15e7;  // a year or more: no limit
  const auto deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>(wall_timed ? request.limits.max_time_s : 0.0));
  const ob::PlannerTerminationCondition ptc([&] {
    const unsigned int n = planner->numIterations();
    if (n >= budget) return true;
    if (n % 8 != 0) return false;
    return threadCpuSeconds() - cpu0 >= options.max_time_s ||
           (wall_timed && Clock::now() >= deadline);
  });
  planner->solve(ptc);
  result.stats.expansions = planner->numIterations();
  result.stats.generated = planner->treeSize();
  if (!pdef->hasExactSolution()) {
    // Only the bound that ended the search tells which: the iteration budget, else a clock.
    return finish(result.stats.expansions >= budget ? PlanStatus::IterationLimit
                                                    : PlanStatus::TimeLimit);
  }

  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  if (options.simplify) {
    SeededSimplifier simplifier(si, streamSeed(request.seed, kSimplifier));
    simplify(simplifier, path);
  }
  std::vector<Vec2> points;
  points.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) points.push_back(toVec(path.getState(i)));
  // The path starts and ends at copies of the request's states; assign them exactly anyway.
  points.front() = request.start;
  points.back() = request.goal;
  result.stats.search_cost = polylineLength(points);
  result.path.dense = densify(points, options.dense_spacing_m);
  result.path.waypoints = std::move(points);
  return finish(PlanStatus::Success);
}

}  // namespace

RrtStar::RrtStar(const PlanningMap& map, RrtStarOptions options)
    : map_(map), options_(options), components_(traversableComponents(map)) {
  options_.validate();
  silenceOmplLog();
}

PlanResult RrtStar::plan(const PlanRequest& request) {
  const auto t0 = Clock::now();
  PlanResult result = search(map_, options_, components_, request, t0);
  result.stats.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

const std::vector<std::string>& registerPlanners() {
  static const std::vector<std::string> names{"rrt-star"};
  static std::once_flag once;
  std::call_once(once, [] {
    silenceOmplLog();
    registerPlanner("rrt-star", [](const PlanningMap& map, const PlannerSettings& settings) {
      RrtStarOptions options = settings.rrt_star;
      options.dense_spacing_m = settings.dense_spacing_m;
      return std::make_unique<RrtStar>(map, options);
    });
  });
  return names;
}

}  // namespace ofnav::ompl
