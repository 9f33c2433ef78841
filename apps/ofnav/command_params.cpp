// `ofnav params`: the parameter tables (common/parameters.hpp) as Markdown: every controller's
// (docs/controllers.md), the other scenario blocks' (docs/scenarios.md) and the training
// configuration's (docs/neural_ofmpc.md) are generated from it.
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "ofnav/control/controller_factory.hpp"
#include "ofnav/io/training_config.hpp"
#include "ofnav/learning/learning_config.hpp"
#include "ofnav/scenario/scenario.hpp"

namespace ofnav::cli {

namespace {

/// One row of a parameter table.
struct Row {
  std::string key, unit, range, value, doc;
  bool operator==(const Row&) const = default;
};

/// One Markdown row per field, nested groups dotted under their name; with `expand_groups`
/// off, a nested table is one row pointing to its own section.
class MarkdownRows {
 public:
  explicit MarkdownRows(std::string prefix, bool expand_groups = true)
      : prefix_(std::move(prefix)), expand_(expand_groups) {}

  void number(const ParamInfo& info, double value) {
    row(info, fmt::format("{}", value), fmt::format("[{}, {}]", info.lo, info.hi));
  }
  template <class T>
  void integer(const ParamInfo& info, T value) {
    // A 0/1 integer held in a bool prints as the number the file takes.
    row(info, fmt::format("{}", static_cast<long long>(value)),
        fmt::format("[{}, {}]", info.lo, info.hi));
  }
  void flag(const ParamInfo& info, bool value) { row(info, value ? "on" : "off", "on, off"); }
  void seed(const ParamInfo& info, std::uint64_t value) {
    row(info, fmt::format("{}", value), "[0, 2^64 - 1]");
  }
  void numbers(const ParamInfo& info, const std::vector<double>& values) {
    row(info, fmt::format("[{}]", fmt::join(values, ", ")),
        fmt::format("non-empty list, each in [{}, {}]", info.lo, info.hi));
  }
  template <class E>
  void choice(const ParamInfo& info, const E& value, std::span<const ParamChoice<E>> choices) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : ", ") + std::string(c.name);
    row(info, std::string(choiceName(value, choices)), names);
  }
  void text(const ParamInfo& info, const std::string& value) {
    row(info, value.empty() ? "—" : value, "text");
  }
  void file(const ParamInfo& info, const std::string& value) {
    row(info, value.empty() ? "—" : value, "file name");
  }
  void range(const ParamInfo& info, double lo, double hi) {
    row(info, lo == hi ? fmt::format("{}", lo) : fmt::format("[{}, {}]", lo, hi),
        fmt::format("a number or [lo, hi] in [{}, {}]", info.lo, info.hi));
  }
  void angle(const ParamInfo& info, double rad) {
    row(info, fmt::format("{:.6g}", rad / kParamDegToRad),
        fmt::format("[{}, {}]", info.lo, info.hi));
  }
  template <class Point>
  void point(const ParamInfo& info, const Point& p) {
    row(info, fmt::format("[{}, {}]", p.x(), p.y()),
        fmt::format("[x, y], each in [{:g}, {:g}]", info.lo, info.hi));
  }
  template <class Point>
  void points(const ParamInfo& info, const std::vector<Point>& ps) {
    row(info, ps.empty() ? "—" : fmt::format("{} points", ps.size()),
        fmt::format("[[x, y], ...], each in [{:g}, {:g}]", info.lo, info.hi));
  }
  template <class Box>
  void box(const ParamInfo& info, const Box& b) {
    const bool empty = b.max.x() < b.min.x() || b.max.y() < b.min.y();
    row(info,
        empty ? "—" : fmt::format("[{}, {}, {}, {}]", b.min.x(), b.min.y(), b.max.x(), b.max.y()),
        fmt::format("[x_min, y_min, x_max, y_max], each in [{:g}, {:g}]", info.lo, info.hi));
  }
  template <class Pose, class Point>
  void pose(const ParamInfo& info, const Pose& p, const Point&) {
    row(info, fmt::format("[{}, {}, {}]", p.x, p.y, p.yaw / kParamDegToRad),
        fmt::format("[x, y] or [x, y, yaw_deg], x and y in [{:g}, {:g}]", info.lo, info.hi));
  }
  template <class Path>
  void files(const ParamInfo& info, const std::vector<Path>&) {
    row(info, "—", "non-empty list of file names");
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    if (!expand_) {
      nested_row(info);
      return;
    }
    MarkdownRows inner(prefix_ + std::string(info.name) + ".");
    nested.describe(inner);
    rows.insert(rows.end(), inner.rows.begin(), inner.rows.end());
  }
  template <class Opt>
  void optional(const ParamInfo& info, Opt&) {
    nested_row(info);
  }

  std::vector<Row> rows;

 private:
  void nested_row(const ParamInfo& info) {
    Row r = make(info, "—", "a block of keys");
    r.key = fmt::format("`{}{}.*`", prefix_, info.name);
    rows.push_back(std::move(r));
  }
  Row make(const ParamInfo& info, const std::string& value, const std::string& range) const {
    std::string doc = escape(std::string(info.doc));
    // A required key has no default.
    if (info.required) doc = "required: " + doc;
    return {fmt::format("`{}{}`", prefix_, info.name), std::string(info.unit), range,
            info.required ? "—" : escape(value), doc};
  }
  /// A '|' in the text (|beta - 1|) would end the cell: escaped as Markdown does.
  static std::string escape(const std::string& text) {
    std::string out;
    for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  }
  void row(const ParamInfo& info, const std::string& value, const std::string& range) {
    rows.push_back(make(info, value, range));
  }
  std::string prefix_;
  bool expand_ = true;
};

constexpr const char* kHeader =
    "| key | unit | range | default | what it does |\n|---|---|---|---|---|\n";

std::string render(const std::vector<Row>& rows) {
  std::string text = kHeader;
  for (const Row& r : rows) {
    text += fmt::format("| {} | {} | {} | {} | {} |\n", r.key, r.unit, r.range, r.value, r.doc);
  }
  return text;
}

template <class P>
std::string table(const std::string& prefix, P params, bool expand_groups = true) {
  MarkdownRows rows(prefix, expand_groups);
  params.describe(rows);
  return render(rows.rows);
}

/// The rows of a table for every variant of the choice its rows depend on (an obstacle
/// group's model, start_goal's mode): a row shared by several variants listed once, with them.
/// `selector` is the choice's key; its default is the first variant's.
template <class E, class Make>
std::string variantTable(const std::string& prefix, std::span<const ParamChoice<E>> choices,
                         Make make, std::string_view selector, std::string_view column) {
  std::vector<std::pair<Row, std::string>> merged;
  const std::string selector_key = fmt::format("`{}{}`", prefix, selector);
  std::string selector_default;
  for (const auto& c : choices) {
    MarkdownRows rows(prefix, false);
    auto spec = make(c.value);
    spec.describe(rows);
    for (Row r : rows.rows) {
      if (r.key == selector_key) {
        if (selector_default.empty()) selector_default = r.value;
        r.value = selector_default;
      }
      auto it =
          std::find_if(merged.begin(), merged.end(), [&](const auto& e) { return e.first == r; });
      if (it == merged.end()) {
        merged.emplace_back(r, std::string(c.name));
      } else {
        it->second += ", " + std::string(c.name);
      }
    }
  }
  std::string text = fmt::format(
      "| key | {} | unit | range | default | what it does |\n|---|---|---|---|---|---|\n", column);
  for (const auto& [r, names] : merged) {
    const auto commas = static_cast<std::size_t>(std::count(names.begin(), names.end(), ','));
    text +=
        fmt::format("| {} | {} | {} | {} | {} | {} |\n", r.key,
                    commas + 1 == choices.size() ? "all" : names, r.unit, r.range, r.value, r.doc);
  }
  return text;
}

struct Section {
  std::string name;   ///< what --controller / --block selects
  std::string title;  ///< the heading
  std::string text;
};

std::vector<Section> controllerTables() {
  const ControllerSettings d;
  return {{"ofmpc", "`ofmpc`", table("controller.ofmpc.", d.ofmpc)},
          {"neural-ofmpc", "`neural-ofmpc`", table("controller.neural-ofmpc.", d.neural)},
          {"dwa", "`dwa`", table("controller.dwa.", d.dwa)},
          {"rpp", "`rpp`", table("controller.rpp.", d.rpp)},
          {"mppi", "`mppi`", table("controller.mppi.", d.mppi)},
          {"ofnav-mpc", "`ofnav-mpc`", table("controller.ofnav-mpc.", d.ofnav_mpc)},
          {"oracle", "`oracle` (evaluation only)", table("controller.oracle.", d.oracle)}};
}

std::vector<Section> scenarioTables() {
  const ScenarioSpec s;
  const ObstacleGroupSpec recorded = ObstacleGroupSpec::forModel(MotionModel::Recorded);
  return {
      {"top-level", "Top-level keys", table("", s)},
      {"map", "`map`", table("map.", s.map)},
      {"map.generator", "`map.generator`", table("map.generator.", MapGeneratorOptions{})},
      {"robot", "`robot`", table("robot.", RobotBlock{s.robot_radius_m, s.limits})},
      {"start_goal", "`start_goal`",
       variantTable("start_goal.",
                    std::span<const ParamChoice<StartGoalMode>>(StartGoalSpec::kModes),
                    StartGoalSpec::forMode, "mode", "modes")},
      {"obstacles", "`obstacles[i]`",
       variantTable("obstacles[i].", std::span<const ParamChoice<MotionModel>>(kMotionModels),
                    ObstacleGroupSpec::forModel, "model", "models")},
      {"spawn", "`obstacles[i].spawn`", table("obstacles[i].spawn.", SpawnSpec{})},
      {"random_walk", "`obstacles[i].random_walk`",
       table("obstacles[i].random_walk.", RandomWalkParams{})},
      {"recorded", "`obstacles[i].recorded`", table("obstacles[i].recorded.", recorded.recorded)},
      {"perception", "`perception`", table("perception.", s.perception)},
      {"planner", "`planner`", table("planner.", PlannerBlock{s.planner, s.plan_limits}, false)},
      {"planner.sdm", "`planner.sdm`", table("planner.sdm.", s.planner.sdm)},
      {"planner.key_turning_nodes", "`planner.key_turning_nodes`",
       table("planner.key_turning_nodes.", s.planner.key_turning_nodes)},
      {"planner.rrt_star", "`planner.rrt_star`", table("planner.rrt_star.", s.planner.rrt_star)},
      {"controller", "`controller`", table("controller.", s.controller, false)},
      {"recovery", "`recovery`", table("recovery.", s.recovery)}};
}

std::vector<Section> trainingTables() {
  const LearningConfig c;
  return {{"training", "Top-level keys", table("", io::TrainingConfigFile{}, false)},
          {"expert", "`expert`", table("expert.", c.expert)},
          {"weights", "`weights`", table("weights.", c.weights)},
          {"trainer", "`trainer`", table("trainer.", c.trainer)}};
}

std::vector<std::string> names(const std::vector<Section>& sections) {
  std::vector<std::string> out;
  for (const auto& s : sections) out.push_back(s.name);
  return out;
}

}  // namespace

void registerParamsCommand(CLI::App& app, Action& action) {
  auto only = std::make_shared<std::string>();
  auto file = std::make_shared<std::string>("controllers");
  CLI::App* c = app.add_subcommand(
      "params",
      "Print parameter tables as Markdown: unit, range, default, what each key does. By "
      "default every controller's (scenario keys controller.NAME.*, docs/controllers.md); "
      "--tables scenario: the other scenario blocks (docs/scenarios.md); --tables training: "
      "the training configuration's blocks (docs/neural_ofmpc.md)");
  c->add_option("--tables", *file, "Which file's tables: controllers, scenario or training")
      ->check(CLI::IsMember({"controllers", "scenario", "training"}));
  std::vector<std::string> known = names(controllerTables());
  for (const auto& n : names(scenarioTables())) known.push_back(n);
  for (const auto& n : names(trainingTables())) known.push_back(n);
  c->add_option("--controller,--block", *only,
                "Only this table, from any of the three: a controller (ofmpc, neural-ofmpc, dwa, "
                "rpp, mppi, ofnav-mpc, oracle) or a block of --tables scenario or training")
      ->check(CLI::IsMember(known));
  c->callback([&action, only, file] {
    action = [only, file]() -> int {
      std::vector<Section> sections = *file == "scenario"   ? scenarioTables()
                                      : *file == "training" ? trainingTables()
                                                            : controllerTables();
      if (!only->empty()) {  // --block looks in every file's tables
        sections = controllerTables();
        for (auto& s : scenarioTables()) sections.push_back(std::move(s));
        for (auto& s : trainingTables()) sections.push_back(std::move(s));
      }
      std::string out;
      for (const auto& s : sections) {
        if (!only->empty() && *only != s.name) continue;
        out += (out.empty() ? "" : "\n") + fmt::format("### {}\n\n{}", s.title, s.text);
      }
      fmt::print("{}", out);
      return kExitOk;
    };
  });
}

}  // namespace ofnav::cli
