// Parameters of the `rrt-star` planner (OMPL's RRT*, include/ofnav/ompl/rrt_star.hpp).
//
// The planner itself lives in the optional ofnav::ompl adapter; its parameters live here, in
// core, so that PlannerSettings (and through it the scenario files, the CLI and the harness) can
// carry them to the planner factory without core knowing OMPL.
//
// Termination (the determinism rule, docs/baselines.md): RRT* stops after `iterations` samples,
// or when the planning thread has used `max_time_s` of CPU time, or when the request's
// wall-clock budget PlanLimits::max_time_s has passed, whichever comes first.
//  - With the defaults the iteration budget ends the search (measured, below), so the path is a
//    function of (map, request, seed) alone, at any thread count and machine load.
//  - The time cap is on the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not the wall clock:
//    measured here, a wall-clock cap of 0.2 s cut 1500-iteration searches short when four
//    planning threads shared the 2 cores with other builds, and so made the harness's runs.csv
//    depend on its thread count. CPU time does not grow while the thread waits for a core. It
//    only guards against a pathological map or a much slower machine; when it (or the wall-clock
//    budget) ends the search, the result depends on the machine: PlanStats::expansions below the
//    iteration budget tells.
//  - PlanLimits::max_expansions tightens the iteration budget (the smaller wins).
#pragma once

#include <cstddef>
#include <span>

#include "ofnav/common/parameters.hpp"

namespace ofnav {

struct RrtStarOptions {
  /// `simplify` is written true or false in scenario files.
  static constexpr ParamChoice<bool> kTrueFalse[] = {{"true", true}, {"false", false}};

  /// RRT*'s steering range [m]: a new vertex is at most this far from its nearest tree vertex.
  /// 0 keeps OMPL's own default, 20 % of the map's diagonal (tools::SelfConfig::
  /// configurePlannerRange; 7.2 m on the bundled 30 m x 20 m cluttered map).
  double range_m = 0.0;
  /// Probability of sampling the goal instead of a uniform state. 0.05 is OMPL's default
  /// (RRTstar::goalBias_), the value its documentation recommends keeping.
  double goal_bias = 0.05;
  /// Scales the k-nearest rewiring neighbourhood k = rewire_factor * e (1 + 1/d) log n
  /// (Karaman & Frazzoli 2011, with d = 2). OMPL's default 1.1; >= 1 keeps RRT* asymptotically
  /// optimal.
  double rewire_factor = 1.1;
  /// Iteration (sample) budget: the deterministic stop. The default ends well inside the 0.2 s
  /// cap on the bundled maps; twice as many barely shorten the simplified path
  /// (docs/experiments/planner_studies.md).
  std::size_t iterations = 1500;
  /// Cap [s] on the planning thread's CPU time (CPU rather than wall-clock time, see above).
  double max_time_s = 0.2;
  /// Run OMPL's PathSimplifier on the RRT* path (vertex reduction, shortcutting, collapsing
  /// close vertices), with its random choices seeded from the request too.
  bool simplify = true;
  /// Spacing of Path::dense [m]. The factory sets it from PlannerSettings::dense_spacing_m, as
  /// for every planner, so it is not in the table.
  double dense_spacing_m = 0.1;

  /// The table of a scenario's `planner.rrt_star` block.
  template <class V>
  void describe(V& v) {
    v.number({"range_m", "m", 0.0, 1e6, "steering range; 0: OMPL's 20 % of the map diagonal"},
             range_m);
    v.number({"goal_bias", "", 0.0, 1.0, "probability of sampling the goal"}, goal_bias);
    v.number({"rewire_factor", "", 1.0, 100.0, "scales the k-nearest rewiring neighbourhood"},
             rewire_factor);
    v.integer({"iterations", "samples", 1, 1e9, "sample budget: the deterministic stop"},
              iterations);
    v.number({"max_time_s", "s", 1e-6, 3600.0, "cap on the planning thread's CPU time"},
             max_time_s);
    v.choice({"simplify", "", 0, 0, "run OMPL's PathSimplifier on the path"}, simplify,
             std::span<const ParamChoice<bool>>(kTrueFalse));
  }
  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

}  // namespace ofnav
