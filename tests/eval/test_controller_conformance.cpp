// The controller conformance suite: every controller the factory builds, the paper's and the
// peers', passes the same checks, the status contract of ControlResult included. Neural-OFMPC
// runs the shipped model.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "ofnav/control/controller_factory.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/world/obstacle_future.hpp"

// Allocation counting for DoesNotAllocatePerStepAfterWarmUp: this test binary (all of
// ofnav_eval_tests, not only this file) interposes malloc, calloc and realloc, so while
// `counting` is set on the calling thread both operator new (libstdc++'s calls malloc) and
// Eigen's dynamic matrices (std::malloc, invisible to a replaced operator new) are counted.
// Over-aligned allocations (aligned_alloc, posix_memalign, aligned operator new) are not. glibc
// exports the real allocator as __libc_malloc & co. Under a sanitizer the runtime owns malloc,
// so the probe would fall back to counting operator new only (today the eval tests are not
// built with the sanitizers).
namespace alloc_probe {
thread_local bool counting = false;
std::atomic<long> count{0};
}  // namespace alloc_probe

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define OFNAV_ALLOC_PROBE_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || \
    defined(OFNAV_ALLOC_PROBE_SANITIZED)
#define OFNAV_ALLOC_PROBE_MALLOC 0
void* operator new(std::size_t n) {
  if (alloc_probe::counting) ++alloc_probe::count;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return ::operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#else
#define OFNAV_ALLOC_PROBE_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);               // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);       // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t n) noexcept {
  if (alloc_probe::counting) ++alloc_probe::count;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  if (alloc_probe::counting) ++alloc_probe::count;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (alloc_probe::counting) ++alloc_probe::count;
  return __libc_realloc(p, n);
}
}
#endif

namespace ofnav {
namespace {

constexpr double kDt = 0.05;
constexpr double kRadius = 0.12;
constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<const ResidualMlp> shippedModel() {
  static const auto model = std::make_shared<const ResidualMlp>(
      io::loadResidualModel(std::string(OFNAV_SOURCE_DIR) + "/models/neural_ofmpc.ofnn"));
  return model;
}

/// An obstacle that keeps its velocity, as drive() moves them (no reflection): the oracle's
/// future of drive()'s world.
class ConstantVelocity final : public ObstacleMotion {
 public:
  explicit ConstantVelocity(ObstacleState s) : state_(s) {}
  const ObstacleState& state() const override { return state_; }

 private:
  void advance(double dt, const RobotDisc*) override { state_.position += state_.velocity * dt; }
  ObstacleState state_;
};

/// `obstacles`: what drive() will move, for the controllers that are told the future (oracle).
std::unique_ptr<Controller> build(const std::string& name, const DistanceField& field,
                                  std::vector<ObstacleState> obstacles = {}) {
  ControllerSettings settings;
  settings.model = shippedModel();
  ControllerContext context{field, UnicycleLimits{}, kRadius, kDt, 0, 0.2, {}};
  context.obstacle_future = [obstacles] {
    std::vector<std::unique_ptr<ObstacleMotion>> motions;
    for (const ObstacleState& o : obstacles)
      motions.push_back(std::make_unique<ConstantVelocity>(o));
    return std::make_unique<ObstacleFuture>(std::move(motions), kDt);
  };
  return makeController(name, context, settings);
}

/// An open 24 m x 12 m plane (the border is not an obstacle).
struct OpenPlane {
  OccupancyGrid grid{120, 60, 0.2};
  DistanceField field{grid, {UnknownCells::Occupied, false}};
};

struct Drive {
  std::vector<UnicycleCommand> commands;
  std::vector<Pose2> poses;
  std::vector<ControlStatus> statuses;
};

/// Runs `controller` from `start` along `path` for up to `steps` steps, stopping early once
/// within `stop_within` of the goal and slower than 0.01 m/s (0: never early).
Drive drive(Controller& controller, const ReferencePath& path, Pose2 start, int steps,
            std::span<const ObstacleState> obstacles = {}, double stop_within = 0.25) {
  controller.reset(path);
  Drive d;
  Pose2 pose = start;
  UnicycleCommand prev{};
  std::vector<ObstacleState> obs(obstacles.begin(), obstacles.end());
  for (int k = 0; k < steps; ++k) {
    const ControlResult result = controller.compute({pose, prev, obs, k});
    const UnicycleCommand u = result.command;
    d.commands.push_back(u);
    d.statuses.push_back(result.status);
    pose = integrateArc(pose, u, kDt);
    d.poses.push_back(pose);
    prev = u;
    for (ObstacleState& o : obs) o.position += o.velocity * kDt;
    if ((Vec2(pose.x, pose.y) - path.goal()).norm() < stop_within && u.v < 0.01) break;
  }
  return d;
}

class ControllerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(ControllerConformance, ReachesTheGoalInAnEmptyMapFromSeveralHeadings) {
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  for (double yaw : {0.0, kPi / 2, -kPi / 2, 3 * kPi / 4, kPi}) {
    auto c = build(GetParam(), plane.field);
    const Drive d = drive(*c, path, {2.0, 6.0, yaw}, 3000);  // 150 s for 18 m
    const Pose2& end = d.poses.back();
    EXPECT_LT((Vec2(end.x, end.y) - path.goal()).norm(), 0.25) << "start heading " << yaw;
  }
}

TEST_P(ControllerConformance, NeverExceedsTheVelocityAndAccelerationLimits) {
  // A crossing obstacle makes every controller brake and steer.
  OpenPlane plane;
  const UnicycleLimits l;
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  const std::vector<ObstacleState> obs{{{8.0, 9.0}, {0.0, -0.4}, 0.25, true},
                                       {{14.0, 3.0}, {0.0, 0.3}, 0.25, true}};
  auto c = build(GetParam(), plane.field, obs);
  const Drive d = drive(*c, path, {2.0, 6.0, 0.3}, 1500, obs);
  constexpr double kTol = 1e-9;
  UnicycleCommand prev{};
  for (std::size_t k = 0; k < d.commands.size(); ++k) {
    const UnicycleCommand& u = d.commands[k];
    ASSERT_GE(u.v, l.v_min - kTol) << k;
    ASSERT_LE(u.v, l.v_max + kTol) << k;
    ASSERT_LE(std::abs(u.omega), l.omega_max + kTol) << k;
    ASSERT_LE(std::abs(u.v - prev.v), l.a_max * kDt + kTol) << k;
    ASSERT_LE(std::abs(u.omega - prev.omega), l.alpha_max * kDt + kTol) << k;
    prev = u;
  }
}

TEST_P(ControllerConformance, StopsBeforeAWallAcrossThePath) {
  // The reference runs straight through a wall 1 m thick at x in [10, 11) (the map changed
  // after planning). The robot must come to rest without touching it.
  OccupancyGrid g(120, 60, 0.2);
  for (int r = 0; r < 60; ++r) {
    for (int col = 50; col < 55; ++col) g.set({col, r}, CellState::Occupied);
  }
  const DistanceField wall(g, {UnknownCells::Occupied, false});
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  auto c = build(GetParam(), wall);
  const Drive d = drive(*c, path, {2.0, 6.0, 0.0}, 800);
  double min_clearance = 1e9;
  for (const Pose2& p : d.poses) {
    min_clearance = std::min(min_clearance, wall.obstacleDistance({p.x, p.y}) - kRadius);
  }
  EXPECT_GT(min_clearance, 0.0);
  EXPECT_LT(d.commands.back().v, 0.01);
  EXPECT_LT(d.poses.back().x, 10.0);
  EXPECT_GT(d.poses.back().x, 5.0);  // it did drive toward the wall first
}

TEST_P(ControllerConformance, IsDeterministic) {
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  const std::vector<ObstacleState> obs{{{8.0, 9.0}, {0.0, -0.4}, 0.25, true}};
  auto a = build(GetParam(), plane.field, obs);
  auto b = build(GetParam(), plane.field, obs);
  const Drive da = drive(*a, path, {2.0, 6.0, 0.0}, 600, obs);
  const Drive db = drive(*b, path, {2.0, 6.0, 0.0}, 600, obs);
  ASSERT_EQ(da.commands.size(), db.commands.size());
  for (std::size_t k = 0; k < da.commands.size(); ++k) {
    ASSERT_EQ(da.commands[k], db.commands[k]) << k;
  }
  // reset() starts over: the same controller object gives the same run again.
  const Drive again = drive(*a, path, {2.0, 6.0, 0.0}, 600, obs);
  ASSERT_EQ(again.commands.size(), da.commands.size());
  for (std::size_t k = 0; k < da.commands.size(); ++k) {
    ASSERT_EQ(again.commands[k], da.commands[k]) << k;
  }
}

TEST_P(ControllerConformance, ReportsOkOnTheWayAndAtGoalOnArrival) {
  // An empty plane, the robot facing along a straight path: nothing to brake for, so the
  // first step is Ok; 60 s for 10 m, never stopped early, so the last step is AtGoal.
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {12.0, 6.0}});
  auto c = build(GetParam(), plane.field);
  const Drive d = drive(*c, path, {2.0, 6.0, 0.0}, 1200, {}, 0.0);
  ASSERT_FALSE(d.statuses.empty());
  EXPECT_EQ(d.statuses.front(), ControlStatus::Ok) << toString(d.statuses.front());
  EXPECT_EQ(d.statuses.back(), ControlStatus::AtGoal) << toString(d.statuses.back());
  EXPECT_LT((Vec2(d.poses.back().x, d.poses.back().y) - path.goal()).norm(), 0.25);
  // Far from the goal the controller never claims to be there.
  for (std::size_t k = 0; k < d.poses.size(); ++k) {
    if ((Vec2(d.poses[k].x, d.poses[k].y) - path.goal()).norm() > 1.0) {
      ASSERT_NE(d.statuses[k], ControlStatus::AtGoal) << k;
    }
  }
}

TEST_P(ControllerConformance, BrakingStatusesNeverSpeedUp) {
  // Braking, NoValidCommand and AtGoal promise a command that slows the robot (or holds it at
  // rest): |v| never rises. Checked on the wall across the path and on crossing traffic, where
  // the controllers do brake.
  OccupancyGrid g(120, 60, 0.2);
  for (int r = 0; r < 60; ++r) {
    for (int col = 50; col < 55; ++col) g.set({col, r}, CellState::Occupied);
  }
  const DistanceField wall(g, {UnknownCells::Occupied, false});
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  const std::vector<ObstacleState> obs{{{8.0, 9.0}, {0.0, -0.4}, 0.25, true},
                                       {{14.0, 3.0}, {0.0, 0.3}, 0.25, true}};
  auto on_wall = build(GetParam(), wall);
  auto in_traffic = build(GetParam(), plane.field, obs);
  std::size_t braking = 0;
  for (const Drive& d : {drive(*on_wall, path, {2.0, 6.0, 0.0}, 800),
                         drive(*in_traffic, path, {2.0, 6.0, 0.3}, 1500, obs)}) {
    double prev_v = 0.0;
    for (std::size_t k = 0; k < d.commands.size(); ++k) {
      if (d.statuses[k] != ControlStatus::Ok) {
        ++braking;
        ASSERT_LE(std::abs(d.commands[k].v), std::abs(prev_v) + 1e-12)
            << k << " " << toString(d.statuses[k]);
      }
      prev_v = d.commands[k].v;
    }
  }
  EXPECT_GT(braking, 0u);  // the contract was exercised
}

TEST_P(ControllerConformance, CountsEveryStepByStatusAndResetsTheCount) {
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {20.0, 6.0}});
  const std::vector<ObstacleState> obs{{{8.0, 9.0}, {0.0, -0.4}, 0.25, true}};
  auto c = build(GetParam(), plane.field, obs);
  const Drive d = drive(*c, path, {2.0, 6.0, 0.0}, 300, obs);
  const ControllerStats stats = c->stats();
  std::array<std::size_t, kControlStatusCount> expected{};
  for (ControlStatus s : d.statuses) ++expected[static_cast<std::size_t>(s)];
  EXPECT_EQ(stats.steps, expected);
  // Counter names are unique, and the diagnostics view keeps its names from step to step.
  for (std::size_t i = 0; i < stats.counters.size(); ++i) {
    for (std::size_t j = i + 1; j < stats.counters.size(); ++j) {
      EXPECT_NE(stats.counters[i].name, stats.counters[j].name);
    }
  }
  c->reset(path);
  const ControlResult first = c->compute({{2.0, 6.0, 0.0}, {}, obs});
  const std::vector<Diagnostic> names(first.diagnostics.begin(), first.diagnostics.end());
  const ControlResult second = c->compute({{2.0, 6.0, 0.0}, first.command, obs});
  ASSERT_EQ(second.diagnostics.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_FALSE(names[i].name.empty());
    EXPECT_EQ(second.diagnostics[i].name, names[i].name);
  }
  std::size_t total = 0;
  for (std::size_t n : c->stats().steps) total += n;
  EXPECT_EQ(total, 2u);  // reset() restarted the count
}

TEST(ControllerRegistry, BuildsARegisteredControllerAndRefusesBadNames) {
  // A program's own controller, registered once, is built by name like the built-in ones.
  class Standstill final : public Controller {
   public:
    std::string_view name() const override { return "test-standstill"; }

   private:
    void doReset(const ReferencePath&) override {}
    ControlResult doCompute(const ControlInput&) override {
      return {{0.0, 0.0}, ControlStatus::Braking, {}};
    }
  };
  registerController("test-standstill", [](const ControllerContext&, const ControllerSettings&) {
    return std::unique_ptr<Controller>(std::make_unique<Standstill>());
  });
  const std::vector<std::string> names = controllerNames();
  EXPECT_EQ(names.front(), "ofmpc");  // built-ins first
  EXPECT_EQ(names.back(), "test-standstill");
  OpenPlane plane;
  auto c = makeController("test-standstill", ControllerContext{plane.field});
  EXPECT_EQ(c->name(), "test-standstill");
  EXPECT_EQ(c->compute({}).status, ControlStatus::Braking);
  const auto message = [](std::string name) {
    try {
      registerController(std::move(name), [](const ControllerContext&, const ControllerSettings&) {
        return std::unique_ptr<Controller>();
      });
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("mppi"), "registerController: name 'mppi' is a built-in controller");
  EXPECT_EQ(message("test-standstill"),
            "registerController: name 'test-standstill' is already registered");
  EXPECT_NE(message("a+b").find("is not allowed"), std::string::npos);
  EXPECT_THROW(makeController("nope", ControllerContext{plane.field}), std::invalid_argument);
}

TEST(AllocationProbe, CountsTheAllocationsOfTheCallingThread) {
  // The probe itself: without this, a silent probe would pass every controller.
  alloc_probe::count = 0;
  alloc_probe::counting = true;
  auto a = std::make_unique<int>(1);
  std::vector<double> v(100);
  alloc_probe::counting = false;
  auto b = std::make_unique<int>(2);  // not counted
  EXPECT_EQ(alloc_probe::count.load(), 2);
  EXPECT_EQ(*a + *b + static_cast<int>(v.size()), 103);
#if OFNAV_ALLOC_PROBE_MALLOC
  // Eigen's heap goes through std::malloc, not operator new: MPPI's batch arrays are Eigen.
  alloc_probe::count = 0;
  alloc_probe::counting = true;
  Eigen::ArrayXXd batch(100, 56);
  batch.setZero();
  alloc_probe::counting = false;
  EXPECT_EQ(alloc_probe::count.load(), 1);
  EXPECT_EQ(batch.sum(), 0.0);
#endif
}

/// The controllers a robot can run: every one but the evaluation-only oracle, whose search
/// buffers and the future it is told grow with the episode.
std::vector<std::string> deployableControllers() {
  std::vector<std::string> out;
  for (const std::string& n : controllerNames()) {
    if (n != "oracle") out.push_back(n);
  }
  return out;
}

class DeployableController : public ::testing::TestWithParam<std::string> {};

TEST_P(DeployableController, DoesNotAllocatePerStepAfterWarmUp) {
  // A crossing obstacle and a turn, so every branch that runs in a real episode runs here.
  OpenPlane plane;
  const ReferencePath path({{2.0, 6.0}, {10.0, 6.0}, {14.0, 9.0}});
  std::vector<ObstacleState> obs{{{6.0, 8.0}, {0.0, -0.4}, 0.25, true},
                                 {{11.0, 4.0}, {0.0, 0.3}, 0.25, true}};
  auto c = build(GetParam(), plane.field, obs);
  c->reset(path);
  Pose2 pose{2.0, 6.0, 0.2};
  UnicycleCommand prev{};
  int k = 0;
  const auto step = [&] {
    const UnicycleCommand u = c->compute({pose, prev, obs, k++}).command;
    pose = integrateArc(pose, u, kDt);
    prev = u;
    for (ObstacleState& o : obs) o.position += o.velocity * kDt;
  };
  for (int i = 0; i < 5; ++i) step();  // warm-up
  alloc_probe::count = 0;
  alloc_probe::counting = true;
  for (int i = 0; i < 200; ++i) step();
  alloc_probe::counting = false;
  EXPECT_EQ(alloc_probe::count.load(), 0) << "allocations in 200 steps";
}

/// "neural-ofmpc" -> "neural_ofmpc": test names take no '-'.
std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& ch : n) {
    if (ch == '-') ch = '_';
  }
  return n;
}

// Every controller of the factory, taken when the program starts (before ControllerRegistry's
// test registers its own).
INSTANTIATE_TEST_SUITE_P(EveryController, ControllerConformance,
                         ::testing::ValuesIn(controllerNames()), testName);

INSTANTIATE_TEST_SUITE_P(EveryController, DeployableController,
                         ::testing::ValuesIn(deployableControllers()), testName);

}  // namespace
}  // namespace ofnav
