// `ofnav plan`: one query on any map (with metrics and the paper's Fig. 1), or a Moving AI
// .scen batch checked against the benchmark's optimal lengths.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_common.hpp"
#include "ofnav/eval/report.hpp"
#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/moving_ai.hpp"
#include "ofnav/planning/path_metrics.hpp"
#include "ofnav/planning/planner_factory.hpp"
#include "ofnav/plot/path_figure.hpp"

namespace ofnav::cli {

namespace {

namespace fs = std::filesystem;

struct PlanArgs {
  std::string map;
  std::string start, goal, start_cell, goal_cell;
  std::string planner = "improved-astar";
  bool planner_given = false;
  std::string scen;
  std::size_t limit = 0;
  bool skip_unfit = false;  ///< --skip-unfit-queries
  bool json = false;
  std::string png;
  std::string unknown = "occupied";
  int connectivity = 8;
  double robot_radius = 0.12;
  PlannerSettings settings;
  std::string sdm_mode = "accumulated";
  PlanLimits limits;
  std::uint64_t seed = 0;
};

/// Builds the per-map context and the list of planners from the arguments.
struct Setup {
  std::unique_ptr<PlanningMap> map;
  std::vector<std::string> planners;
  PlannerSettings settings;
};

Setup makeSetup(const PlanArgs& a) {
  Setup s;
  OccupancyGrid grid = io::loadMap(a.map);
  PlanningMapOptions mo;
  mo.unknown = a.unknown == "free" ? UnknownCells::Free : UnknownCells::Occupied;
  mo.inflation_radius_m = a.robot_radius;
  s.map = std::make_unique<PlanningMap>(std::move(grid), mo);
  s.settings = a.settings;
  s.settings.connectivity = a.connectivity == 4 ? Connectivity::Four : Connectivity::Eight;
  s.settings.sdm.mode = a.sdm_mode == "priority" ? SdmMode::Priority : SdmMode::Accumulated;
  s.settings.key_turning_nodes.robot_radius_m = a.robot_radius;
  s.settings.sdm.validate();
  s.settings.key_turning_nodes.validate();
  s.settings.rrt_star.validate();
  if (a.planner == "all") {
    // Every planner that can take these settings: jps searches 8-connected grids only.
    for (const std::string& p : plannerNames()) {
      if (p != "jps" || s.settings.connectivity == Connectivity::Eight) s.planners.push_back(p);
    }
  } else {
    s.planners = {a.planner};
  }
  return s;
}

void checkLimits(const PlanLimits& limits) {
  if (!(limits.max_time_s > 0.0) || !std::isfinite(limits.max_time_s)) {
    throw InputError("--max-time-s: expected a positive number of seconds, got " +
                     fmt::format("{}", limits.max_time_s));
  }
  if (limits.max_expansions == 0) throw InputError("--max-expansions: must be at least 1, got 0");
}

/// Statuses that mean the request itself was wrong: reported as bad input (exit 2).
void rejectBadEndpoint(const PlanResult& r, const PlanArgs& a, const Vec2& start,
                       const Vec2& goal) {
  const std::string s = fmt::format("({:.6g}, {:.6g})", start.x(), start.y());
  const std::string g = fmt::format("({:.6g}, {:.6g})", goal.x(), goal.y());
  switch (r.status) {
    case PlanStatus::StartOutOfBounds:
      throw InputError(fmt::format("--start: {} is outside the map {}", s, a.map));
    case PlanStatus::GoalOutOfBounds:
      throw InputError(fmt::format("--goal: {} is outside the map {}", g, a.map));
    case PlanStatus::StartOccupied:
      throw InputError(
          fmt::format("--start: {} is on an obstacle or within the robot radius {} m of one in {}",
                      s, a.robot_radius, a.map));
    case PlanStatus::GoalOccupied:
      throw InputError(
          fmt::format("--goal: {} is on an obstacle or within the robot radius {} m of one in {}",
                      g, a.robot_radius, a.map));
    case PlanStatus::InvalidRequest:
      throw InputError("invalid request (non-finite coordinates or limits)");
    default:
      break;
  }
}

nlohmann::ordered_json metricsJson(const PathMetrics& m) {
  nlohmann::ordered_json j;
  j["length_m"] = m.length_m;
  j["waypoints"] = m.waypoints;
  j["turns"] = m.turns;
  j["total_heading_change_rad"] = m.total_heading_change_rad;
  j["max_heading_change_rad"] = m.max_heading_change_rad;
  j["min_clearance_m"] = m.min_clearance_m;
  j["mean_clearance_m"] = m.mean_clearance_m;
  j["expansions"] = m.expansions;
  j["planning_time_s"] = m.planning_time_s;
  return j;
}

int runSingle(const PlanArgs& a) {
  checkLimits(a.limits);
  if (a.start.empty() == a.start_cell.empty()) {
    throw InputError("give exactly one of --start X,Y and --start-cell C,R");
  }
  if (a.goal.empty() == a.goal_cell.empty()) {
    throw InputError("give exactly one of --goal X,Y and --goal-cell C,R");
  }
  if (!a.png.empty()) {
    const fs::path p(a.png);
    if (p.extension() != ".png")
      throw InputError("--png: expected a path ending in .png, got '" + a.png + "'");
    const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(parent)) {
      throw InputError("--png: output folder '" + parent.string() + "' does not exist");
    }
  }
  Setup s = makeSetup(a);
  const OccupancyGrid& grid = s.map->grid();
  auto cellToWorld = [&](const std::string& text, const std::string& option) {
    const Cell c = parseCellPair(text, option);
    if (!grid.contains(c)) {
      throw InputError(fmt::format("{}: cell ({}, {}) is outside the {} x {} map {}", option, c.col,
                                   c.row, grid.width(), grid.height(), a.map));
    }
    return grid.cellCenter(c);
  };
  const Vec2 start =
      a.start.empty() ? cellToWorld(a.start_cell, "--start-cell") : parsePair(a.start, "--start");
  const Vec2 goal =
      a.goal.empty() ? cellToWorld(a.goal_cell, "--goal-cell") : parsePair(a.goal, "--goal");

  PlanRequest request{start, goal, a.limits, a.seed};
  nlohmann::ordered_json out;
  out["map"] = a.map;
  out["start"] = {start.x(), start.y()};
  out["goal"] = {goal.x(), goal.y()};
  out["planners"] = nlohmann::ordered_json::array();
  // Plan with every planner first: a bad start or goal is reported before anything is printed.
  struct Outcome {
    std::string name;
    PlanResult result;
    PathMetrics metrics;
  };
  std::vector<Outcome> outcomes;
  for (const std::string& name : s.planners) {
    auto planner = makePlanner(name, *s.map, s.settings);
    PlanResult r = planner->plan(request);
    rejectBadEndpoint(r, a, start, goal);
    const PathMetrics m = computePathMetrics(r, s.map->distanceField());
    outcomes.push_back({name, std::move(r), m});
  }

  std::vector<plot::PathSeries> series;
  bool all_ok = true;
  // The text report is assembled first and printed after the figure is written, so a failure
  // to write the figure leaves no result on stdout either.
  std::string text = fmt::format(
      "map {} ({} x {} cells, {} m/cell), start ({:.6g}, {:.6g}), goal ({:.6g}, {:.6g})\n", a.map,
      grid.width(), grid.height(), grid.resolution(), start.x(), start.y(), goal.x(), goal.y());
  text += fmt::format("{:<15} {:<15} {:>9} {:>9} {:>6} {:>10} {:>9} {:>9} {:>9} {:>10} {:>9}\n",
                      "planner", "status", "length_m", "waypoints", "turns", "sum|dh|rad",
                      "max|dh|", "clr_min_m", "clr_mean", "expansions", "time_ms");
  for (const Outcome& o : outcomes) {
    const PlanResult& r = o.result;
    const PathMetrics& m = o.metrics;
    all_ok = all_ok && r.ok();
    nlohmann::ordered_json j;
    j["planner"] = o.name;
    j["status"] = std::string(toString(r.status));
    // The cost the search minimised: the path length, plus the SDM penalties in accumulated mode.
    j["search_cost"] = r.stats.search_cost;
    j["metrics"] = metricsJson(m);
    nlohmann::ordered_json wp = nlohmann::ordered_json::array();
    for (const Vec2& p : r.path.waypoints) wp.push_back({p.x(), p.y()});
    j["waypoints"] = std::move(wp);
    out["planners"].push_back(std::move(j));
    text += fmt::format(
        "{:<15} {:<15} {:>9.3f} {:>9} {:>6} {:>10.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>10} "
        "{:>9.3f}\n",
        o.name, toString(r.status), m.length_m, m.waypoints, m.turns, m.total_heading_change_rad,
        m.max_heading_change_rad, m.min_clearance_m, m.mean_clearance_m, m.expansions,
        1e3 * m.planning_time_s);
    if (r.ok()) {
      series.push_back({eval::plannerDisplayName(o.name), r.path.waypoints, r.path.dense});
    }
  }
  if (!a.png.empty()) {
    plot::renderPathFigure(grid, series, start, goal, {}, a.png);
    text += fmt::format("wrote {}\n", a.png);
  }
  if (a.json) {
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("{}", text);
  }
  return all_ok ? kExitOk : kExitFailure;
}

int runBatch(PlanArgs a) {
  checkLimits(a.limits);
  // The benchmark's lengths are plain A*'s: check that unless a planner is named.
  if (!a.planner_given) a.planner = "astar";
  if (a.planner == "all")
    throw InputError("--planner all is not available with --scen; pick one planner");
  if (!a.start.empty() || !a.goal.empty() || !a.start_cell.empty() || !a.goal_cell.empty() ||
      !a.png.empty()) {
    throw InputError(
        "--scen runs the scenario's own queries: do not combine it with --start/--goal/--png");
  }
  Setup s = makeSetup(a);
  const OccupancyGrid& grid = s.map->grid();
  std::vector<io::MovingAiQuery> queries = io::loadMovingAiScenario(a.scen);
  const std::string map_name = fs::path(a.map).filename().string();
  for (const auto& q : queries) {
    if (fs::path(q.map).filename().string() != map_name) {
      throw io::FormatError(
          a.scen, fmt::format("line {}", q.line),
          fmt::format("field 'map' is '{}', which does not match --map {}", q.map, map_name));
    }
    if (q.map_width != grid.width() || q.map_height != grid.height()) {
      throw io::FormatError(a.scen, fmt::format("line {}", q.line),
                            fmt::format("map size {} x {} does not match {} ({} x {})", q.map_width,
                                        q.map_height, map_name, grid.width(), grid.height()));
    }
  }
  // A start or goal off the map, on an obstacle or within the robot radius of one: the line
  // does not fit the map, which is bad input unless the user asked to skip such lines.
  std::vector<io::MovingAiQuery> fitting;
  std::size_t skipped = 0;
  for (const auto& q : queries) {
    std::string unfit;
    for (auto [x, y, what] :
         {std::tuple{q.start_x, q.start_y, "start"}, std::tuple{q.goal_x, q.goal_y, "goal"}}) {
      const Cell cell = io::movingAiCell(x, y, grid.height());
      if (!unfit.empty()) break;
      if (!grid.contains(cell)) {
        unfit = fmt::format("{} ({}, {}) is outside the map", what, x, y);
      } else if (!s.map->traversable(cell)) {
        unfit = fmt::format("{} ({}, {}) is on an obstacle or within the robot radius {} m of one",
                            what, x, y, a.robot_radius);
      }
    }
    if (unfit.empty()) {
      fitting.push_back(q);
    } else if (a.skip_unfit) {
      ++skipped;
    } else {
      throw io::FormatError(a.scen, fmt::format("line {}", q.line),
                            unfit + " (--skip-unfit-queries skips such lines)");
    }
  }
  queries = std::move(fitting);
  if (a.limit > 0 && queries.size() > a.limit) queries.resize(a.limit);

  auto planner = makePlanner(a.planner, *s.map, s.settings);
  nlohmann::ordered_json out;
  out["queries"] = nlohmann::ordered_json::array();
  std::size_t matched = 0;
  std::size_t total_expansions = 0;
  double total_time = 0.0;
  std::vector<double> times;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    PlanRequest request{grid.cellCenter(io::movingAiCell(q.start_x, q.start_y, grid.height())),
                        grid.cellCenter(io::movingAiCell(q.goal_x, q.goal_y, grid.height())),
                        a.limits, a.seed};
    const PlanResult r = planner->plan(request);
    // The benchmark's length is that of the grid path (1 per straight step, sqrt(2) per diagonal).
    std::optional<double> length;
    if (r.ok()) {
      double l = 0.0;
      for (std::size_t k = 1; k < r.path.cells.size(); ++k) {
        const int dc = std::abs(r.path.cells[k].col - r.path.cells[k - 1].col);
        const int dr = std::abs(r.path.cells[k].row - r.path.cells[k - 1].row);
        l += (dc + dr == 2) ? std::sqrt(2.0) : 1.0;
      }
      length = l;
    }
    // The .scen files print optimal lengths rounded to about 6-8 significant digits.
    const bool ok =
        length && std::abs(*length - q.optimal_length) <= 1e-4 + 5e-6 * q.optimal_length;
    if (ok) ++matched;
    total_expansions += r.stats.expansions;
    total_time += r.stats.time_s;
    times.push_back(r.stats.time_s);
    nlohmann::ordered_json j;
    j["index"] = i;
    j["start"] = {q.start_x, q.start_y};
    j["goal"] = {q.goal_x, q.goal_y};
    j["optimal"] = q.optimal_length;
    j["length"] = length ? nlohmann::ordered_json(*length) : nlohmann::ordered_json(nullptr);
    j["expansions"] = r.stats.expansions;
    j["time_s"] = r.stats.time_s;
    j["status"] = std::string(toString(r.status));
    j["matched"] = ok;
    out["queries"].push_back(std::move(j));
    if (!a.json && !ok) {
      fmt::print("line {}: {} length {} but optimal {} ({})\n", q.line, a.planner,
                 length ? fmt::format("{:.6f}", *length) : "none", q.optimal_length,
                 toString(r.status));
    }
  }
  double median = 0.0;
  if (!times.empty()) {
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  }
  const double mean = times.empty() ? 0.0 : total_time / static_cast<double>(times.size());
  const double eps = total_time > 0.0 ? static_cast<double>(total_expansions) / total_time : 0.0;
  out["summary"] = {{"count", queries.size()}, {"matched", matched},
                    {"skipped", skipped},      {"mean_time_s", mean},
                    {"median_time_s", median}, {"expansions_per_s", eps}};
  if (a.json) {
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("{}: {} of {} queries matched the optimal length (planner {}){}\n", a.scen, matched,
               queries.size(), a.planner,
               skipped ? fmt::format("; {} lines skipped: their start or goal does not fit the map",
                                     skipped)
                       : std::string());
    fmt::print("time per query: mean {:.3f} ms, median {:.3f} ms; {:.3g} expansions/s\n",
               1e3 * mean, 1e3 * median, eps);
  }
  return matched == queries.size() ? kExitOk : kExitFailure;
}

}  // namespace

void registerPlanCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* plan = app.add_subcommand(
      "plan",
      "Plan a global path and print path-quality metrics; or, with --scen, run a Moving AI\n"
      "scenario file and check every query against its optimal length");
  plan->add_option("--map", a->map, "Map file: .yaml (ROS map_server) or .map (Moving AI)")
      ->required();
  plan->add_option("--start", a->start, "Start X,Y in world coordinates [m]");
  plan->add_option("--goal", a->goal, "Goal X,Y in world coordinates [m]");
  plan->add_option("--start-cell", a->start_cell, "Start cell C,R (column, row from the bottom)");
  plan->add_option("--goal-cell", a->goal_cell, "Goal cell C,R (column, row from the bottom)");
  // Every planner of this build (rrt-star only with OMPL; main() registers it first).
  std::vector<std::string> choices = plannerNames();
  std::string listed;
  for (const auto& n : choices) listed += n + " | ";
  choices.push_back("all");
  CLI::Option* planner_option =
      plan->add_option("--planner", a->planner, listed + "all (with --scen the default is astar)")
          ->check(CLI::IsMember(choices))
          ->capture_default_str();
  plan->add_flag("--json", a->json, "Print one JSON object instead of text");
  plan->add_option("--png", a->png, "Write the paper's Fig. 1 for the chosen planners to this PNG");
  plan->add_option("--scen", a->scen, "Moving AI .scen file: batch mode over its queries");
  plan->add_option("--limit", a->limit, "Batch mode: run only the first N queries (0 = all)")
      ->capture_default_str();
  plan->add_flag("--skip-unfit-queries", a->skip_unfit,
                 "Batch mode: skip the lines whose start or goal is on an obstacle or within the "
                 "robot radius of one (otherwise bad input, exit 2)");
  plan->add_option(
          "--robot-radius", a->robot_radius,
          "Robot radius [m]: cells with less clearance are not traversable, and key-turning-node "
          "shortcuts keep this plus --ktn-margin")
      ->check(finiteNumber(0.0))
      ->capture_default_str();
  plan->add_option("--ktn-margin", a->settings.key_turning_nodes.margin_m,
                   "Extra clearance of key-turning-node shortcuts [m]")
      ->check(finiteNumber(0.0))
      ->capture_default_str();
  plan->add_option("--sdm-distance", a->settings.sdm.safety_distance_m,
                   "Safety distance L of the SDM window, eq. (2) [m]")
      ->check(finiteNumber(0.0))
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  plan->add_option("--sdm-weight", a->settings.sdm.weight,
                   "SDM weight a of eq. (1) [m of path per penalised cell]")
      ->check(finiteNumber(0.0))
      ->capture_default_str();
  plan->add_option(
          "--sdm-heuristic-weight", a->settings.sdm.heuristic_weight,
          "w in F = G + w*H for sdm-astar/improved-astar (1 = optimal for the penalised cost)")
      ->check(CLI::Range(1.0, 10.0))
      ->capture_default_str();
  plan->add_option("--sdm-landmarks", a->settings.sdm.landmarks,
                   "Landmarks of the ALT heuristic for sdm-astar/improved-astar (0 = octile only; "
                   "8 for maps of millions of cells)")
      ->check(CLI::Range(0, 32))
      ->capture_default_str();
  plan->add_option("--sdm-mode", a->sdm_mode,
                   "accumulated (a*S added to G) | priority (literal eq. 1: a*S only in F')")
      ->check(CLI::IsMember({"accumulated", "priority"}))
      ->capture_default_str();
  plan->add_option("--connectivity", a->connectivity, "Grid connectivity: 8 or 4")
      ->check(CLI::IsMember({4, 8}))
      ->capture_default_str();
  plan->add_option("--unknown", a->unknown, "Unknown cells count as: occupied | free")
      ->check(CLI::IsMember({"occupied", "free"}))
      ->capture_default_str();
  plan->add_option("--dense-spacing", a->settings.dense_spacing_m,
                   "Spacing of the dense reference polyline [m]")
      ->check(finiteNumber(0.0, false))
      ->check(CLI::Range(1e-3, 100.0))
      ->capture_default_str();
  plan->add_option("--max-expansions", a->limits.max_expansions,
                   "Expansion bound per query (IterationLimit when hit; rrt-star: iterations)")
      ->capture_default_str();
  plan->add_option("--seed", a->seed, "Seed of the randomised planners (rrt-star)")
      ->capture_default_str();
  plan->add_option("--rrt-iterations", a->settings.rrt_star.iterations,
                   "rrt-star: iteration budget, the deterministic stop")
      ->capture_default_str();
  plan->add_option("--rrt-max-time-s", a->settings.rrt_star.max_time_s,
                   "rrt-star: cap on the planning thread's CPU time [s]")
      ->check(finiteNumber(0.0, false))
      ->capture_default_str();
  plan->add_option("--rrt-range", a->settings.rrt_star.range_m,
                   "rrt-star: steering range [m] (0: OMPL's default, 20 % of the map diagonal)")
      ->check(finiteNumber(0.0))
      ->capture_default_str();
  plan->add_option("--max-time-s", a->limits.max_time_s,
                   "Time bound per query [s] (TimeLimit when hit)")
      ->capture_default_str();
  // CLI11 accepts "nan"/"inf" for doubles and wraps "-1" for unsigned options: refuse both,
  // with the option's name in the message.
  for (const char* name : {"--sdm-heuristic-weight", "--max-time-s"}) {
    plan->get_option(name)->check(finiteNumber());
  }
  for (const char* name : {"--limit", "--max-expansions", "--seed", "--rrt-iterations"}) {
    plan->get_option(name)->check(notNegative());
  }
  plan->callback([&action, a, planner_option] {
    a->planner_given = planner_option->count() > 0;
    action = [a]() { return a->scen.empty() ? runSingle(*a) : runBatch(*a); };
  });
}

}  // namespace ofnav::cli
