// Every parameter table (common/parameters.hpp) drives its struct's validate(): the defaults
// pass, and each number or integer pushed just outside its table range, one field at a time,
// is rejected with the field named. A field added to a table is covered without a new test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller_factory.hpp"
#include "ofnav/learning/dataset.hpp"
#include "ofnav/learning/hybrid_expert.hpp"
#include "ofnav/learning/learning_config.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/grid_astar.hpp"
#include "ofnav/planning/key_turning_nodes.hpp"
#include "ofnav/planning/planner.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/planning/rrt_star_options.hpp"
#include "ofnav/scenario/scenario.hpp"
#include "ofnav/sim/recovery.hpp"
#include "ofnav/world/dynamic_obstacles.hpp"
#include "ofnav/world/sampling.hpp"
#include "ofnav/world/unicycle.hpp"

namespace ofnav {
namespace {

/// Visits a table and moves its `target`-th number or integer (in table order, nested groups
/// included) out of range; `name` is that field's name, empty when the table has fewer fields.
class OutOfRange {
 public:
  explicit OutOfRange(int target) : target_(target) {}

  void number(const ParamInfo& info, double& value) {
    if (hit(info)) value = info.lo - (std::abs(info.lo) + 1.0);
  }
  template <class T>
  void integer(const ParamInfo& info, T& value) {
    // A 0/1 switch stored as bool has no value outside its range: not counted.
    if constexpr (!std::is_same_v<T, bool>) {
      if (!hit(info)) return;
      using L = std::numeric_limits<T>;
      if (info.lo - 1 >= static_cast<double>(L::lowest())) {
        value = static_cast<T>(info.lo - 1);
      } else {
        value = static_cast<T>(info.hi + 1);
      }
    }
  }
  void flag(const ParamInfo&, bool&) {}
  void seed(const ParamInfo&, std::uint64_t&) {}
  void numbers(const ParamInfo& info, std::vector<double>& values) {
    if (hit(info)) values.push_back(info.hi + 1.0);
  }
  static double below(const ParamInfo& info) { return info.lo - (std::abs(info.lo) + 1.0); }
  template <class E>
  void choice(const ParamInfo&, E&, std::span<const ParamChoice<E>>) {}
  void text(const ParamInfo&, std::string&) {}
  void file(const ParamInfo&, std::string&) {}
  void range(const ParamInfo& info, double& lo, double&) {
    if (hit(info)) lo = below(info);
  }
  void angle(const ParamInfo& info, double& rad) {
    if (hit(info)) rad = below(info) * kParamDegToRad;
  }
  template <class Point>
  void point(const ParamInfo& info, Point& p) {
    if (hit(info)) p.x() = below(info);
  }
  template <class Point>
  void points(const ParamInfo& info, std::vector<Point>& ps) {
    if (hit(info)) ps.push_back(Point(info.hi + 1.0, 0.0));
  }
  template <class Box>
  void box(const ParamInfo& info, Box& b) {
    if (!hit(info)) return;
    b.min = {below(info), 0.0};
    b.max = {0.0, 0.0};
  }
  template <class P>
  void group(const ParamInfo&, P& nested) {
    nested.describe(*this);
  }
  template <class Opt>
  void optional(const ParamInfo&, Opt& nested) {
    if (nested) nested->describe(*this);
  }

  std::string name;

 private:
  bool hit(const ParamInfo& info) {
    if (index_++ != target_) return false;
    name = std::string(info.name);
    return true;
  }
  int target_;
  int index_ = 0;
};

template <class P>
int checkEveryField(const P& defaults) {
  EXPECT_NO_THROW(defaults.validate());
  int fields = 0;
  for (int k = 0;; ++k) {
    P p = defaults;
    OutOfRange probe(k);
    p.describe(probe);
    if (probe.name.empty()) break;
    ++fields;
    try {
      p.validate();
      ADD_FAILURE() << "validate() accepted " << probe.name << " outside its table range";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(probe.name), std::string::npos)
          << "the error does not name " << probe.name << ": " << e.what();
    }
  }
  return fields;
}

TEST(ParameterTables, EveryTableDrivesItsValidate) {
  const ControllerSettings c;
  // The counts are the number and integer rows of each table, so a table that stopped
  // describing its fields would fail here.
  EXPECT_GT(checkEveryField(c.ofmpc), 0);
  EXPECT_GT(checkEveryField(c.neural), 0);
  EXPECT_GT(checkEveryField(c.dwa), 0);
  EXPECT_GT(checkEveryField(c.rpp), 0);
  EXPECT_GT(checkEveryField(c.mppi), 0);
  EXPECT_EQ(checkEveryField(RecoveryOptions{}), 6);
  EXPECT_GT(checkEveryField(SdmOptions{}), 0);
  EXPECT_GT(checkEveryField(SampleWeights{}), 0);
  EXPECT_EQ(checkEveryField(UnicycleLimits{}), 5);  // v_min, v_max, omega_max, a_max, alpha_max
  EXPECT_EQ(checkEveryField(KeyTurningNodeOptions{}), 2);
  EXPECT_EQ(checkEveryField(RrtStarOptions{}), 5);        // simplify is a choice
  // border_walls is a bool; barn: 3 numbers and 3 integers
  EXPECT_EQ(checkEveryField(MapGeneratorOptions{}), 11 + 6);
  EXPECT_EQ(checkEveryField(RandomWalkParams{}), 4);
  EXPECT_EQ(checkEveryField(StartGoalSampling{}), 3);
  EXPECT_EQ(checkEveryField(PerceptionNoise{}), 2);
  // alphas + 3 integers + 6 numbers, and evasion.*: 4 numbers + 2 integers
  EXPECT_EQ(checkEveryField(ExpertParams{}), 10 + 6);
  EXPECT_EQ(checkEveryField(EvasionParams{}), 4 + 2);  // 4 numbers, speed and turn levels
  EXPECT_EQ(checkEveryField(TurnParams{}), 2);
  EXPECT_EQ(checkEveryField(TrainerOptions{}), 5);
  EXPECT_EQ(checkEveryField(PlannerSettings{}), 1 + 4 + 2 + 5);  // dense_spacing_m, sdm, ktn, rrt
  EXPECT_GT(checkEveryField(LearningConfig{}), 2 + 10 + 5);      // episodes, max_steps, groups

  // An obstacle group's table follows its model: count, speed_mps, radius_m, then
  // spawn (region, near_route_m, keep_out_m, separation_m) and the model's own rows.
  const auto group = [](MotionModel m) { return ObstacleGroupSpec::forModel(m); };
  EXPECT_EQ(checkEveryField(group(MotionModel::Linear)), 3 + 4 + 1);      // crossing_spread_deg
  EXPECT_EQ(checkEveryField(group(MotionModel::RandomWalk)), 3 + 4 + 4);  // random_walk.*
  ObstacleGroupSpec route = group(MotionModel::Waypoints);
  route.waypoints = {Vec2(0.0, 0.0), Vec2(1.0, 0.0)};
  EXPECT_EQ(checkEveryField(route), 3 + 4 + 1);  // waypoints
  // A recording has no speed or spawn: count, radius_m and recorded's seconds_per_frame_id,
  // offset, rotation_deg, scale, start_time_s, max_gap_s.
  ObstacleGroupSpec recorded = group(MotionModel::Recorded);
  recorded.recorded.file = "peds.txt";
  EXPECT_EQ(checkEveryField(recorded), 2 + 6);
}

TEST(ParameterTables, AnObstacleGroupsDefaultsFollowItsModel) {
  EXPECT_EQ(ObstacleGroupSpec::forModel(MotionModel::Linear).count, 1);
  EXPECT_EQ(ObstacleGroupSpec::forModel(MotionModel::Recorded).count, 0);  // every track
  // A linear group with no disc is out of its table's range [1, 10000]; a recording's is [0, ..].
  ObstacleGroupSpec g = ObstacleGroupSpec::forModel(MotionModel::Linear);
  g.count = 0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

TEST(ParameterTables, AnUnboundedBudgetTakesInfinity) {
  PlanLimits limits;
  limits.max_time_s = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(validateTable(limits, "planner"));
  limits.max_time_s = 0.0;  // below 1e-6
  EXPECT_THROW(validateTable(limits, "planner"), std::invalid_argument);
  limits.max_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validateTable(limits, "planner"), std::invalid_argument);
}

TEST(ParameterTables, AnAngleIsCheckedInTheDegreesItIsWrittenIn) {
  // crossing_spread_deg in [0, 180]: 180 deg = pi rad passes, pi + 1e-9 does not.
  ObstacleGroupSpec g = ObstacleGroupSpec::forModel(MotionModel::Linear);
  g.crossing_spread_rad = 180.0 * kParamDegToRad;
  EXPECT_NO_THROW(g.validate());
  g.crossing_spread_rad = 3.141592653589793 + 1e-9;
  try {
    g.validate();
    ADD_FAILURE() << "accepted a spread above 180 deg";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("crossing_spread_deg"), std::string::npos) << e.what();
  }
}

TEST(ParameterTables, AChoiceHeldAsTextMustBeOneOfItsNames) {
  LearningConfig c;
  c.planner = "theta-star";  // a planner, but not one the learning episodes take
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(ParameterTables, ListsNeedOneValueAndNameTheBadElement) {
  ExpertParams e;
  e.alphas = {};
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e.alphas = {0.5, 2.5};  // [0, 2]: the second is out
  try {
    e.validate();
    ADD_FAILURE() << "accepted alpha 2.5";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("expert.alphas[1]"), std::string::npos) << err.what();
  }
}

TEST(ParameterTables, DerivedFieldsStayCheckedOutsideTheTable) {
  // Set by the caller, not read from files, but validate() still guards them.
  ExpertParams e;
  e.delta_omega_max = -1.0;
  EXPECT_THROW(e.validate(), std::invalid_argument);
  KeyTurningNodeOptions k;
  k.robot_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(k.validate(), std::invalid_argument);
  RrtStarOptions r;
  r.dense_spacing_m = 0.0;
  EXPECT_THROW(r.validate(), std::invalid_argument);
  UnicycleLimits u;
  u.v_min = -2.0;  // below -v_max
  EXPECT_THROW(u.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ofnav
