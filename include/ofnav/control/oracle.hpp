// `oracle`: a clairvoyant controller, for measuring how much success is physically possible.
// It is NOT a deployable controller: it is given the true future of every obstacle
// (world/obstacle_future.hpp), which no robot has.
//
// Every replan it searches over space and time, from the robot's current pose and command, for
// the command sequence that goes furthest along the reference path within `horizon_s` without
// coming closer than `margin_m` to a static obstacle or to any obstacle disc at its true
// position at every control step. The search is a beam search on a lattice of motion
// primitives:
//   - a primitive holds a target (v, omega) for `segment_s`, reached through the robot's own
//     acceleration limits (applyLimits, eq. 8) and integrated exactly (integrateArc), step by
//     step as the episode will execute it;
//   - after each layer, the children are merged per cell of (x, y, heading, v) (the one with
//     more progress stays) and the `beam_width` with the most progress are expanded;
//   - the score is progress along the path minus `lateral_weight` times the distance from it;
//     reaching the goal tolerance ends a branch with the best score, earlier arrival first;
//   - when every branch collides before the horizon, the one that stays clear longest wins (so
//     the robot is hit as late as possible: it had no collision-free choice in this search).
// The plan is executed for `replan_s`, then searched again with the horizon moved on; the
// plan being executed is kept when the new search finds nothing that stays clear as long.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ofnav/common/parameters.hpp"
#include "ofnav/control/controller.hpp"
#include "ofnav/world/obstacle_future.hpp"

namespace ofnav {

struct OracleParams {
  double horizon_s = 6.0;
  double segment_s = 0.25;
  double replan_s = 2.0;
  int speed_levels = 5;  ///< target speeds evenly across [0, v_max] (and v_min when below 0)
  int turn_levels = 5;   ///< target turn rates evenly across [-omega_max, omega_max]
  int beam_width = 150;
  int rescue_factor = 8;  ///< beam multiple of the second search when every branch collides
  double cell_m = 0.2;
  double heading_bin_rad = 0.2617993877991494;  ///< 15 deg
  double margin_m = 0.01;
  double lateral_weight = 0.5;

  template <class V>
  void describe(V& v) {
    v.number({"horizon_s", "s", 0.5, 60.0, "how far ahead each search looks"}, horizon_s);
    v.number({"segment_s", "s", 0.05, 5.0,
              "how long a primitive holds its target (rounded to whole control steps)"},
             segment_s);
    v.number({"replan_s", "s", 0.05, 60.0, "how long a plan is executed before the next search"},
             replan_s);
    v.integer({"speed_levels", "", 2, 21, "target speeds of a primitive"}, speed_levels);
    v.integer({"turn_levels", "", 1, 21, "target turn rates of a primitive (odd keeps 0)"},
              turn_levels);
    v.integer({"beam_width", "", 1, 100000, "lattice states expanded per layer"}, beam_width);
    v.integer({"rescue_factor", "", 1, 1000,
               "when every branch collides, search again twice as far with a beam this many "
               "times as wide; 1: never"},
              rescue_factor);
    v.number({"cell_m", "m", 1e-3, 10.0, "position cell of the lattice merge"}, cell_m);
    v.number({"heading_bin_rad", "rad", 1e-3, 3.2, "heading bin of the lattice merge"},
             heading_bin_rad);
    v.number({"margin_m", "m", 0.0, 1.0, "required gap to static obstacles and obstacle discs"},
             margin_m);
    v.number({"lateral_weight", "", 0.0, 100.0, "score per metre away from the path"},
             lateral_weight);
  }
  /// Throws std::invalid_argument naming the field, the value and the allowed range (and a
  /// replan_s longer than horizon_s).
  void validate() const;
};

class Oracle final : public Controller {
 public:
  /// `future` holds the episode's obstacles' true future (required). Throws
  /// std::invalid_argument for a null future or bad parameters.
  Oracle(const DistanceField& field, const UnicycleLimits& limits, double robot_radius_m, double dt,
         double goal_tolerance_m, std::unique_ptr<ObstacleFuture> future, OracleParams params = {});

  std::string_view name() const override { return "oracle"; }
  const OracleParams& params() const { return params_; }

 protected:
  void doReset(const ReferencePath& path) override;
  ControlResult doCompute(const ControlInput& input) override;
  std::vector<ControllerCounter> counters() const override;

 private:
  struct Node {
    Pose2 pose;
    UnicycleCommand command;  ///< the last command applied
    double s = 0.0;           ///< progress along the path [m]
    double score = 0.0;
    int parent = -1;      ///< index into the previous layer
    int primitive = -1;   ///< the target held from the parent
    int clear_steps = 0;  ///< control steps from the root that stay clear
    bool at_goal = false;
  };
  struct Plan {
    std::vector<UnicycleCommand> commands;  ///< one per control step from `start_step`
    int start_step = 0;
    int clear_steps = 0;  ///< how many of them stay clear (all, unless the search had no way)
    bool at_goal = false;
  };

  struct Keyed {
    std::uint64_t key;
    int index;
  };

  /// Searches from (pose, previous) at control step `step` into `plan`.
  void search(const Pose2& pose, const UnicycleCommand& previous, int step, int layers,
              int beam_width, Plan& plan);
  /// Simulates one primitive from `from`; false when it collides (child.clear_steps says when).
  bool expand(const Node& from, int primitive, int first_step, Node& child);
  bool clear(const Vec2& p, int step, bool check_static) const;
  double score(const Vec2& p, double s) const;

  const DistanceField& field_;
  UnicycleLimits limits_;
  double robot_radius_;
  double dt_;
  double goal_tolerance_;
  std::unique_ptr<ObstacleFuture> future_;
  OracleParams params_;
  int segment_steps_ = 5;
  int layers_ = 24;
  int replan_steps_ = 20;
  double segment_travel_ = 0.25;  ///< the furthest the robot moves in one primitive [m]
  std::vector<UnicycleCommand> targets_;

  std::unique_ptr<ReferencePath> path_;
  Plan plan_, candidate_, rescue_;
  bool have_plan_ = false;
  // Search buffers, kept between searches so that a step allocates nothing after the first.
  std::vector<std::vector<Node>> layers_nodes_;
  std::vector<Node> children_;
  std::vector<Keyed> keyed_;
  std::vector<int> kept_;
  std::vector<int> primitives_;
  std::vector<int> relevant_;  ///< obstacles within reach of this search
  std::size_t searches_ = 0;
  std::size_t no_clear_plan_ = 0;  ///< searches in which every branch collided
};

}  // namespace ofnav
