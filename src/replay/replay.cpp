#include "ofnav/replay/replay.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "page_template.hpp"

namespace ofnav::replay {

namespace {

using Json = nlohmann::json;

/// Integer deltas of round(value * scale) along a sequence; null for a value that is not
/// finite (the next delta is then taken from the last finite value).
class DeltaColumn {
 public:
  explicit DeltaColumn(double scale) : scale_(scale) {}
  void push(double v, Json& out) {
    if (!std::isfinite(v) || std::abs(v * scale_) > 9e15) {
      out.push_back(nullptr);
      return;
    }
    const auto q = static_cast<long long>(std::llround(v * scale_));
    out.push_back(q - last_);
    last_ = q;
  }

 private:
  double scale_;
  long long last_ = 0;
};

/// A diagnostic value with four significant digits (null when not finite): the inspector's.
Json rounded(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == 0.0) return 0.0;
  const double digits = 3.0 - std::floor(std::log10(std::abs(v)));
  const double f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}

/// Run-length text of the cells, row-major from row 0: "<state><count>" pairs, the state a
/// letter (f free, o occupied, u unknown), e.g. "f120o3f77".
std::string cellRuns(const OccupancyGrid& grid) {
  std::string out;
  const auto cells = grid.cells();
  std::size_t i = 0;
  while (i < cells.size()) {
    std::size_t j = i;
    while (j < cells.size() && cells[j] == cells[i]) ++j;
    out += cells[i] == CellState::Free ? 'f' : cells[i] == CellState::Occupied ? 'o' : 'u';
    out += std::to_string(j - i);
    i = j;
  }
  return out;
}

Json runJson(const ReplayRun& run) {
  if (run.episode == nullptr) {
    throw std::invalid_argument("replay: run '" + run.name + "' has no episode");
  }
  const EpisodeResult& e = *run.episode;
  Json j;
  j["name"] = run.name;
  j["label"] = run.label.empty() ? run.name : run.label;
  j["outcome"] = std::string(toString(e.metrics.outcome));
  j["plan_status"] = std::string(toString(e.metrics.plan_status));
  j["collided_obstacle"] = e.collided_obstacle;
  j["steps"] = e.trace.size();
  Json reference = Json::array();
  for (const Vec2& p : e.reference.waypoints) reference.push_back({p.x(), p.y()});
  j["reference"] = std::move(reference);

  // Pose samples: one a traced step, then the final pose (none when nothing ran).
  const std::size_t n = e.trace.empty() ? 0 : e.trace.size() + 1;
  j["poses"] = n;
  Json x = Json::array(), y = Json::array(), yaw = Json::array(), v = Json::array(),
       w = Json::array(), status = Json::array();
  DeltaColumn cx(1000.0), cy(1000.0), cyaw(10000.0), cv(1000.0), cw(1000.0);
  for (const TraceStep& s : e.trace) {
    cx.push(s.pose.x, x);
    cy.push(s.pose.y, y);
    cyaw.push(s.pose.yaw, yaw);
    cv.push(s.command.v, v);
    cw.push(s.command.omega, w);
    status.push_back(static_cast<int>(s.status));
  }
  if (n > 0) {
    cx.push(e.final_pose.x, x);
    cy.push(e.final_pose.y, y);
    cyaw.push(e.final_pose.yaw, yaw);
  }
  j["x"] = std::move(x);
  j["y"] = std::move(y);
  j["yaw"] = std::move(yaw);
  j["v"] = std::move(v);
  j["w"] = std::move(w);
  j["status"] = std::move(status);

  // The controller's diagnostics: names once (its fixed order), values a step.
  Json fields = Json::array(), diagnostics = Json::array();
  for (const TraceStep& s : e.trace) {
    if (!s.diagnostics.empty()) {
      for (const Diagnostic& d : s.diagnostics) fields.push_back(std::string(d.name));
      break;
    }
  }
  for (const TraceStep& s : e.trace) {
    Json row = Json::array();
    if (s.diagnostics.size() == fields.size()) {
      for (const Diagnostic& d : s.diagnostics) row.push_back(rounded(d.value));
    }
    diagnostics.push_back(std::move(row));
  }
  j["diagnostic_fields"] = std::move(fields);
  j["diagnostics"] = std::move(diagnostics);

  // Obstacles: the same count every step; each column delta-coded along time per obstacle;
  // the spans a recorded track is absent as [obstacle, from, to) in pose samples.
  const std::size_t m = e.trace.empty() ? 0 : e.trace.front().obstacles.size();
  if (m > 0) {
    Json o;
    o["count"] = m;
    Json radius = Json::array(), ox = Json::array(), oy = Json::array(), ovx = Json::array(),
         ovy = Json::array(), absent = Json::array();
    for (const ObstacleState& s : e.trace.front().obstacles) {
      radius.push_back(std::llround(s.radius * 1000.0));
    }
    // Velocities in cm/s: enough for a 2 s prediction (2 cm), and a third shorter than mm/s.
    std::vector<DeltaColumn> px(m, DeltaColumn(1000.0)), py(m, DeltaColumn(1000.0)),
        pvx(m, DeltaColumn(100.0)), pvy(m, DeltaColumn(100.0));
    std::vector<long long> absent_since(m, -1);
    auto sample = [&](const std::vector<ObstacleState>& states, std::size_t k) {
      for (std::size_t i = 0; i < m; ++i) {
        const ObstacleState& s = i < states.size() ? states[i] : ObstacleState{};
        px[i].push(s.position.x(), ox);
        py[i].push(s.position.y(), oy);
        pvx[i].push(s.velocity.x(), ovx);
        pvy[i].push(s.velocity.y(), ovy);
        const bool present = i < states.size() && s.present;
        if (!present && absent_since[i] < 0) absent_since[i] = static_cast<long long>(k);
        if (present && absent_since[i] >= 0) {
          absent.push_back({i, absent_since[i], k});
          absent_since[i] = -1;
        }
      }
    };
    for (std::size_t k = 0; k < e.trace.size(); ++k) sample(e.trace[k].obstacles, k);
    sample(e.final_obstacles.size() == m ? e.final_obstacles : e.trace.back().obstacles,
           e.trace.size());
    for (std::size_t i = 0; i < m; ++i) {
      if (absent_since[i] >= 0) absent.push_back({i, absent_since[i], n});
    }
    o["radius"] = std::move(radius);
    o["x"] = std::move(ox);
    o["y"] = std::move(oy);
    o["vx"] = std::move(ovx);
    o["vy"] = std::move(ovy);
    o["absent"] = std::move(absent);
    j["obstacles"] = std::move(o);
  }
  return j;
}

}  // namespace

ReplayScene ReplayScene::of(const EpisodeConfig& episode, std::string title) {
  ReplayScene scene;
  scene.title = std::move(title);
  scene.start = episode.start;
  scene.goal = episode.goal;
  scene.dt = episode.dt;
  scene.robot_radius_m = episode.robot_radius_m;
  scene.goal_tolerance_m = episode.goal_tolerance_m;
  scene.speed_max_mps = episode.limits.v_max;
  return scene;
}

std::string replayJson(const OccupancyGrid& grid, const ReplayScene& scene,
                       const std::vector<ReplayRun>& runs) {
  Json j;
  j["version"] = 1;
  j["title"] = scene.title;
  j["dt"] = scene.dt;
  j["robot_radius"] = scene.robot_radius_m;
  j["goal_tolerance"] = scene.goal_tolerance_m;
  j["v_max"] = scene.speed_max_mps;
  j["horizon_s"] = scene.horizon_s;
  j["start"] = {scene.start.x, scene.start.y, scene.start.yaw};
  j["goal"] = {scene.goal.x(), scene.goal.y()};
  j["map"] = {{"width", grid.width()},
              {"height", grid.height()},
              {"resolution", grid.resolution()},
              {"origin", {grid.origin().x, grid.origin().y, grid.origin().yaw}},
              {"cells", cellRuns(grid)}};
  Json list = Json::array();
  for (const ReplayRun& r : runs) list.push_back(runJson(r));
  j["runs"] = std::move(list);
  return j.dump();
}

std::string replayHtml(const OccupancyGrid& grid, const ReplayScene& scene,
                       const std::vector<ReplayRun>& runs) {
  std::string data = replayJson(grid, scene, runs);
  // Inside a <script> element: "</" would end it, so every '<' is written as an escape (JSON
  // strings hold '<' only in names and titles).
  std::string safe;
  safe.reserve(data.size());
  for (char c : data) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  const std::string_view page = detail::pageTemplate();
  static constexpr std::string_view kPlaceholder = "/*OFNAV_REPLAY_DATA*/";
  const std::size_t at = page.find(kPlaceholder);
  if (at == std::string_view::npos) {
    throw std::logic_error("replay: the page template has no data placeholder");
  }
  std::string out;
  out.reserve(page.size() + safe.size());
  out.append(page.substr(0, at));
  out.append(safe);
  out.append(page.substr(at + kPlaceholder.size()));
  return out;
}

}  // namespace ofnav::replay
