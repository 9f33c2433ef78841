// GCC 12 reports a false -Wrestrict in std::operator+(const char*, std::string&&) once inlined
// (GCC bug 105651, fixed in GCC 13); the string building below is ordinary.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include "ofnav/eval/report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "ofnav/eval/barn_score.hpp"
#include "ofnav/eval/statistics.hpp"

namespace ofnav::eval {

namespace {

/// Shortest round-trip text of a double (std::to_chars), "inf"/"-inf"/"nan" otherwise.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// "a, b, c".
std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// Appends one CSV row (the fields never contain commas: names, numbers, enum spellings).
void appendRow(std::string& out, const std::vector<std::string>& fields) {
  bool first = true;
  for (const std::string& f : fields) {
    if (!first) out.push_back(',');
    out.append(f);
    first = false;
  }
  out.push_back('\n');
}

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string controllerDisplay(const std::string& c) {
  if (c == "ofmpc") return "OFMPC";
  if (c == "neural-ofmpc") return "Neural-OFMPC";
  if (c == "dwa") return "DWA";
  if (c == "rpp") return "RPP";
  if (c == "mppi") return "MPPI";
  return c;
}

}  // namespace

std::string plannerDisplayName(std::string_view p) {
  if (p == "astar") return "A*";
  if (p == "sdm-astar") return "SDM-A*";
  if (p == "improved-astar") return "Improved A*";
  if (p == "theta-star") return "Theta*";
  if (p == "rrt-star") return "RRT*";
  return std::string(p);
}

std::string displayName(const RunConfig& config) {
  return plannerDisplayName(config.planner) + "-" + controllerDisplay(config.controller);
}

std::string runsCsv(const EvaluationResult& result) {
  std::string out =
      "run,run_seed,config,planner,controller,outcome,plan_status,steps,sim_time_s,"
      "mean_speed_mps,path_length_m,tracking_error_m,min_separation_m,min_static_clearance_m,"
      "collision_speed_mps,shield_checks,shield_interventions,start_x,start_y,start_yaw,goal_x,"
      "goal_y,replans" +
      std::string(result.barn_score ? ",optimal_time_s,barn_score" : "") + "\n";
  for (const RunRecord& r : result.records) {
    const RunConfig& c = result.configs.at(r.config);
    const EpisodeMetrics& m = r.metrics;
    std::vector<std::string> row = {std::to_string(r.run),
                                    std::to_string(r.run_seed),
                                    c.name,
                                    c.planner,
                                    c.controller,
                                    std::string(toString(m.outcome)),
                                    std::string(toString(m.plan_status)),
                                    std::to_string(m.steps),
                                    num(m.sim_time_s),
                                    num(m.mean_speed_mps),
                                    num(m.path_length_m),
                                    num(m.tracking_error_m),
                                    num(m.min_separation_m),
                                    num(m.min_static_clearance_m),
                                    num(m.collision_speed_mps),
                                    std::to_string(m.shield_checks),
                                    std::to_string(m.shield_interventions),
                                    num(r.start.x),
                                    num(r.start.y),
                                    num(r.start.yaw),
                                    num(r.goal.x()),
                                    num(r.goal.y()),
                                    std::to_string(m.replans)};
    if (result.barn_score) {
      row.push_back(num(r.optimal_time_s));
      row.push_back(
          num(barnScore(m.outcome == EpisodeOutcome::Success, m.sim_time_s, r.optimal_time_s)));
    }
    appendRow(out, row);
  }
  return out;
}

std::string timingsCsv(const EvaluationResult& result) {
  std::string out =
      "run,run_seed,config,planning_time_s,controller_time_s,step_time_us_p50,"
      "step_time_us_max,run_time_s,setup_time_s\n";
  for (const RunRecord& r : result.records) {
    const EpisodeMetrics& m = r.metrics;
    std::vector<double> us;
    us.reserve(m.step_times_s.size());
    for (double t : m.step_times_s) us.push_back(t * 1e6);
    const double p50 = percentileNearestRank(us, 50.0);
    const double mx = percentileNearestRank(us, 100.0);
    appendRow(out,
              {std::to_string(r.run), std::to_string(r.run_seed), result.configs.at(r.config).name,
               num(m.planning_time_s), num(m.controller_time_s), num(p50), num(mx),
               num(r.run_time_s), num(r.setup_time_s)});
  }
  return out;
}

std::string tableMarkdown(const EvaluationResult& result) {
  const auto& ss = result.summaries;
  std::string out = "Scenario `" + result.scenario + "`, " + std::to_string(result.runs) +
                    " runs, seed " + std::to_string(result.seed) + ".\n\n| Metric |";
  for (const auto& s : ss) out.append(" ").append(displayName(s.config)).append(" |");
  out += "\n|---|";
  for (std::size_t i = 0; i < ss.size(); ++i) out += "---:|";
  out += "\n";
  const auto row = [&](const std::string& label, auto cell) {
    out.append("| ").append(label).append(" |");
    for (const auto& s : ss) out.append(" ").append(cell(s)).append(" |");
    out.append("\n");
  };
  const auto pct = [](double v) { return fixed(100.0 * v, 1) + " %"; };
  row("Success rate", [&](const ConfigSummary& s) {
    return pct(s.success_rate) + " (" + std::to_string(s.successes) + "/" + std::to_string(s.runs) +
           ")";
  });
  row("95 % CI (Wilson)", [&](const ConfigSummary& s) {
    return "[" + fixed(100.0 * s.success_ci95.first, 1) + ", " +
           fixed(100.0 * s.success_ci95.second, 1) + "] %";
  });
  row("Collision rate", [&](const ConfigSummary& s) { return pct(s.collision_rate); });
  row("&nbsp;&nbsp;static / dynamic", [&](const ConfigSummary& s) {
    return pct(s.collision_static_rate) + " / " + pct(s.collision_dynamic_rate);
  });
  row("&nbsp;&nbsp;dynamic, robot standing still⁵",
      [&](const ConfigSummary& s) { return pct(s.passive_collision_rate); });
  row("Timeout rate", [&](const ConfigSummary& s) { return pct(s.timeout_rate); });
  row("Planning failures", [&](const ConfigSummary& s) { return pct(s.planning_failure_rate); });
  row("Steps¹", [&](const ConfigSummary& s) { return fixed(s.mean_steps, 1); });
  row("Time to goal [s]¹", [&](const ConfigSummary& s) { return fixed(s.mean_time_to_goal_s, 2); });
  row("Planning time [ms]²",
      [&](const ConfigSummary& s) { return fixed(1e3 * s.mean_planning_time_s, 3); });
  row("Controller time per run [ms]¹",
      [&](const ConfigSummary& s) { return fixed(1e3 * s.mean_controller_time_s, 3); });
  row("Step time p50 / p99 / max [µs]³", [&](const ConfigSummary& s) {
    return fixed(s.step_time_us_p50, 2) + " / " + fixed(s.step_time_us_p99, 2) + " / " +
           fixed(s.step_time_us_max, 1);
  });
  row("Mean speed [m/s]¹", [&](const ConfigSummary& s) { return fixed(s.mean_speed_mps, 3); });
  row("Tracking error [m]¹",
      [&](const ConfigSummary& s) { return fixed(s.mean_tracking_error_m, 4); });
  row("Min separation [m]⁴", [&](const ConfigSummary& s) { return fixed(s.min_separation_m, 3); });
  row("Shield interventions⁶", [&](const ConfigSummary& s) {
    return std::isfinite(s.shield_intervention_rate) ? pct(s.shield_intervention_rate) : "–";
  });
  row("Shield evasions⁷", [&](const ConfigSummary& s) {
    return std::isfinite(s.shield_evasion_rate) ? pct(s.shield_evasion_rate) : "–";
  });
  if (result.barn_score) {
    row("BARN score⁸", [&](const ConfigSummary& s) { return fixed(s.mean_barn_score, 3); });
  }
  if (result.recovery) {
    row("Replans per run² (time [ms])", [&](const ConfigSummary& s) {
      return fixed(s.mean_replans, 2) + " (" + fixed(1e3 * s.mean_replanning_time_s, 3) + ")";
    });
  }
  out +=
      "\n¹ Mean over the successful runs. ² Mean over all runs. ³ Nearest-rank percentiles over "
      "every control step of every run. ⁴ Smallest gap between the robot disc and an obstacle "
      "disc over the successful runs. ⁵ " +
      (result.reacting_groups.empty()
           ? std::string("The obstacles do not react to the robot (paper §VIII), so a stopped "
                         "robot can be walked into.")
           : "Dynamic collisions with the robot commanded to v ≤ 0.01 m/s. The groups that "
             "react to the robot never step into it (" +
                 joined(result.reacting_groups) +
                 "): such a hit is by a group that does not react, or the robot's own creep.") +
      " ⁶ Learned commands the safety shield replaced by "
      "OFMPC's, over every step (– for controllers without a shield). ⁷ Learned commands that "
      "failed d ≥ d_safe but were kept by the evasion rule (an obstacle closing in, a strictly "
      "larger predicted gap than OFMPC's command)." +
      (result.recovery ? std::string(" The scenario's recovery is on: a robot blocked next to "
                                     "standing obstacles replans around them (sim/recovery.hpp).")
                       : std::string()) +
      " Timings are wall-clock on the machine that ran the evaluation." +
      (result.barn_score
           ? " ⁸ Mean over the runs of success · T_opt / clip(T, 2 T_opt, 8 T_opt) (Perille et al. "
             "2020; a failure scores 0), with T the time to goal and T_opt the run's Theta* path "
             "length at the robot radius over v_max" +
                 std::string(ss.empty() || ss.front().barn_scored_runs == result.runs
                                 ? ""
                                 : "; runs where Theta* finds no path are left out (" +
                                       std::to_string(result.runs - ss.front().barn_scored_runs) +
                                       " of " + std::to_string(result.runs) + ")") +
                 "."
           : std::string()) +
      "\n";
  const PairedSummary paired = summarizePaired(result);
  out.append("\nPaired: means over the " + std::to_string(paired.runs) +
             " runs that every configuration completed.\n\n| Metric |");
  for (const auto& s : ss) out.append(" ").append(displayName(s.config)).append(" |");
  out.append("\n|---|");
  for (std::size_t i = 0; i < ss.size(); ++i) out.append("---:|");
  out.append("\n");
  const auto paired_row = [&](const std::string& label, auto cell) {
    out.append("| ").append(label).append(" |");
    for (const auto& c : paired.configs) out.append(" ").append(cell(c)).append(" |");
    out.append("\n");
  };
  using Per = PairedSummary::PerConfig;
  paired_row("Steps", [](const Per& c) { return fixed(c.mean_steps, 1); });
  paired_row("Mean speed [m/s]", [](const Per& c) { return fixed(c.mean_speed_mps, 3); });
  paired_row("Tracking error [m]", [](const Per& c) { return fixed(c.mean_tracking_error_m, 4); });
  paired_row("Executed path length [m]",
             [](const Per& c) { return fixed(c.mean_path_length_m, 2); });
  return out;
}

std::string failureClassesMarkdown(const EvaluationResult& result) {
  const auto& ss = result.summaries;
  const bool oracle = !ss.empty() && ss.front().failures.oracle_known;
  std::string out = "Failed runs by class (each counted once, in this order" +
                    std::string(oracle ? "" : "; no oracle ran, so none is called unavoidable") +
                    ").\n\n| Failures |";
  for (const auto& s : ss) out.append(" ").append(displayName(s.config)).append(" |");
  out += "\n|---|";
  for (std::size_t i = 0; i < ss.size(); ++i) out += "---:|";
  out += "\n";
  const auto row = [&](const std::string& label, auto count) {
    out.append("| ").append(label).append(" |");
    for (const auto& s : ss) out.append(" ").append(std::to_string(count(s.failures))).append(" |");
    out.append("\n");
  };
  row("planning failed", [](const FailureClasses& f) { return f.planning_failed; });
  if (oracle) {
    row("unavoidable (the oracle failed too)",
        [](const FailureClasses& f) { return f.unavoidable; });
  }
  row("hit while standing (\\|v\\| ≤ 0.05 m/s)",
      [](const FailureClasses& f) { return f.hit_standing; });
  row("hit while moving", [](const FailureClasses& f) { return f.hit_moving; });
  row("static collision", [](const FailureClasses& f) { return f.static_collision; });
  row("timeout", [](const FailureClasses& f) { return f.timeout; });
  return out;
}

std::string summaryJson(const EvaluationResult& result) {
  nlohmann::json j;
  j["scenario"] = result.scenario;
  j["runs"] = result.runs;
  j["seed"] = result.seed;
  j["wall_time_s"] = result.wall_time_s;
  // The groups whose obstacles react to the robot ("name: reaction"); [] for the default.
  j["reacting_groups"] = result.reacting_groups;
  j["recovery"] = result.recovery;
  j["configs"] = nlohmann::json::array();
  for (const ConfigSummary& s : result.summaries) {
    nlohmann::json c;
    c["name"] = s.config.name;
    c["planner"] = s.config.planner;
    c["controller"] = s.config.controller;
    c["successes"] = s.successes;
    c["success_rate"] = s.success_rate;
    c["success_ci95"] = {s.success_ci95.first, s.success_ci95.second};
    c["collision_rate"] = s.collision_rate;
    c["collision_static_rate"] = s.collision_static_rate;
    c["collision_dynamic_rate"] = s.collision_dynamic_rate;
    c["passive_collision_rate"] = s.passive_collision_rate;
    c["timeout_rate"] = s.timeout_rate;
    c["planning_failure_rate"] = s.planning_failure_rate;
    c["mean_steps"] = finiteOrNull(s.mean_steps);
    c["mean_time_to_goal_s"] = finiteOrNull(s.mean_time_to_goal_s);
    c["mean_planning_time_s"] = finiteOrNull(s.mean_planning_time_s);
    c["mean_controller_time_s"] = finiteOrNull(s.mean_controller_time_s);
    c["step_time_us_p50"] = finiteOrNull(s.step_time_us_p50);
    c["step_time_us_p99"] = finiteOrNull(s.step_time_us_p99);
    c["step_time_us_max"] = finiteOrNull(s.step_time_us_max);
    c["mean_speed_mps"] = finiteOrNull(s.mean_speed_mps);
    c["mean_tracking_error_m"] = finiteOrNull(s.mean_tracking_error_m);
    c["min_separation_m"] = finiteOrNull(s.min_separation_m);
    c["shield_intervention_rate"] = finiteOrNull(s.shield_intervention_rate);
    c["shield_evasion_rate"] = finiteOrNull(s.shield_evasion_rate);
    c["mean_replans"] = s.mean_replans;
    c["mean_replanning_time_s"] = s.mean_replanning_time_s;
    if (result.barn_score) {
      c["mean_barn_score"] = finiteOrNull(s.mean_barn_score);
      c["barn_scored_runs"] = s.barn_scored_runs;
    }
    const FailureClasses& f = s.failures;
    c["failure_classes"] = {
        {"planning_failed", f.planning_failed},
        {"unavoidable", f.oracle_known ? nlohmann::json(f.unavoidable) : nlohmann::json(nullptr)},
        {"hit_standing", f.hit_standing},
        {"hit_moving", f.hit_moving},
        {"static_collision", f.static_collision},
        {"timeout", f.timeout}};
    j["configs"].push_back(std::move(c));
  }
  const PairedSummary paired = summarizePaired(result);
  j["paired"]["runs"] = paired.runs;
  j["paired"]["configs"] = nlohmann::json::array();
  for (std::size_t c = 0; c < paired.configs.size(); ++c) {
    const auto& p = paired.configs[c];
    j["paired"]["configs"].push_back(
        {{"name", result.configs[c].name},
         {"mean_steps", finiteOrNull(p.mean_steps)},
         {"mean_speed_mps", finiteOrNull(p.mean_speed_mps)},
         {"mean_tracking_error_m", finiteOrNull(p.mean_tracking_error_m)},
         {"mean_path_length_m", finiteOrNull(p.mean_path_length_m)}});
  }
  return j.dump(2) + "\n";
}

}  // namespace ofnav::eval
