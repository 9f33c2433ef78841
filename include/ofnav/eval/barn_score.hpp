// The BARN score (Perille et al., SSRR 2020): how close a successful run came to the fastest
// possible one, on a scale where 0.5 is reaching the goal in twice the optimal time.
#pragma once

#include "ofnav/planning/planner_factory.hpp"

namespace ofnav::eval {

/// success · T_opt / clip(T, 2 T_opt, 8 T_opt): 0 for a failed run, 0.5 at T ≤ 2 T_opt, 0.125 at
/// T ≥ 8 T_opt. NaN when T_opt is not finite and positive (no optimal time to compare with).
double barnScore(bool success, double time_s, double optimal_time_s);

/// T_opt of a task: the length of the Theta* path (any-angle, so the shortest a grid search
/// finds) from `start` to `goal` on `map`, whose inflation is the robot radius, over `v_max`.
/// NaN when Theta* finds no path. The search has no wall-clock budget, so T_opt does not depend
/// on the machine.
double optimalTimeS(const PlanningMap& map, const PlannerSettings& settings, Vec2 start, Vec2 goal,
                    double v_max);

}  // namespace ofnav::eval
