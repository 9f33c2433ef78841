// The evaluation's outputs as text: runs.csv, timings.csv, table.md and summary.json. Writing
// them (atomically) is the caller's job.
//
// runs.csv holds only what is a deterministic function of (scenario, seed, runs, configs):
// it is bit-identical for any thread count. The wall-clock measurements (planning time,
// controller time, per-step percentiles) go to timings.csv, which differs from run to run.
#pragma once

#include <string>

#include "ofnav/eval/evaluation.hpp"

namespace ofnav::eval {

/// Header: run,run_seed,config,planner,controller,outcome,plan_status,steps,sim_time_s,
/// mean_speed_mps,path_length_m,tracking_error_m,min_separation_m,min_static_clearance_m,
/// collision_speed_mps,shield_checks,shield_interventions,start_x,start_y,start_yaw,goal_x,goal_y.
/// Numbers are the shortest text that reads back to the same double; "inf" when there was nothing
/// to measure (no obstacle).
std::string runsCsv(const EvaluationResult& result);

/// Header: run,run_seed,config,planning_time_s,controller_time_s,step_time_us_p50,
/// step_time_us_max.
std::string timingsCsv(const EvaluationResult& result);

/// Table I analogue: metrics as rows, configurations as columns, in Markdown, with a header
/// line naming the scenario, runs and seed, a second table of the paired means (runs every
/// configuration completed), and a footnote on how each row is averaged.
std::string tableMarkdown(const EvaluationResult& result);

/// {"scenario", "runs", "seed", "wall_time_s", "reacting_groups": ["<group>: <reaction>", ...]
/// (empty unless obstacles react to the robot), "configs": [{"name", "planner", "controller",
/// "success_rate", "success_ci95": [lo, hi], "collision_rate", "timeout_rate", "mean_steps",
/// "mean_time_to_goal_s", "mean_planning_time_s", "mean_controller_time_s", "step_time_us_p50",
/// "step_time_us_p99", "step_time_us_max", "mean_speed_mps", "mean_tracking_error_m",
/// "min_separation_m", plus "successes", "collision_static_rate", "collision_dynamic_rate",
/// "passive_collision_rate", "planning_failure_rate", "shield_intervention_rate"}], "paired":
/// {"runs", "configs": [{"name", "mean_steps", "mean_speed_mps", "mean_tracking_error_m",
/// "mean_path_length_m"}]}}. NaN and infinities (no successful run, no obstacle) are null.
std::string summaryJson(const EvaluationResult& result);

/// The failure classes of every configuration (FailureClasses) as a Markdown table, one column
/// per configuration; the unavoidable row only when an oracle ran on the same episodes.
std::string failureClassesMarkdown(const EvaluationResult& result);

/// The display name of a planner ("Improved A*", "Theta*", "RRT*"; unknown names unchanged),
/// shared by the reports, `ofnav plan` and the figures.
std::string plannerDisplayName(std::string_view planner);

/// The paper's display name of a configuration, e.g. "Improved A*-OFMPC".
std::string displayName(const RunConfig& config);

}  // namespace ofnav::eval
