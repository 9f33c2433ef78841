// `ofnav params`: the parameter tables (common/parameters.hpp) as Markdown: every controller's
// (docs/controllers.md), the other scenario blocks' (docs/scenarios.md) and the training
// configuration's (docs/neural_ofmpc.md) are generated from it.
#include <fmt/core.h>
#include <fmt/format.h>

#include <string>
#include <vector>

#include "cli_common.hpp"
#include "ofnav/control/controller_factory.hpp"
#include "ofnav/learning/learning_config.hpp"
#include "ofnav/scenario/scenario.hpp"

namespace ofnav::cli {

namespace {

/// One Markdown row per field, nested groups dotted under their name.
class MarkdownRows {
 public:
  explicit MarkdownRows(std::string prefix) : prefix_(std::move(prefix)) {}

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
  void choice(const ParamInfo& info, E value, std::span<const ParamChoice<E>> choices) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : ", ") + std::string(c.name);
    row(info, std::string(choiceName(value, choices)), names);
  }
  template <class P>
  void group(const ParamInfo& info, P& nested) {
    MarkdownRows inner(prefix_ + std::string(info.name) + ".");
    nested.describe(inner);
    text += inner.text;
  }

  std::string text;

 private:
  void row(const ParamInfo& info, const std::string& value, const std::string& range) {
    // A '|' in the text (|beta - 1|) would end the cell: escaped as Markdown does.
    std::string doc;
    for (char ch : info.doc) doc += ch == '|' ? std::string("\\|") : std::string(1, ch);
    text += fmt::format("| `{}{}` | {} | {} | {} | {} |\n", prefix_, info.name,
                        info.unit.empty() ? "" : info.unit, range, value, doc);
  }
  std::string prefix_;
};

template <class P>
std::string table(const std::string& prefix, P params) {
  MarkdownRows rows(prefix);
  params.describe(rows);
  return "| key | unit | range | default | what it does |\n|---|---|---|---|---|\n" + rows.text;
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
          {"oracle", "`oracle` (evaluation only)", table("controller.oracle.", d.oracle)}};
}

std::vector<Section> scenarioTables() {
  const ScenarioSpec s;
  return {
      {"robot", "`robot`", table("robot.", RobotBlock{s.robot_radius_m, s.limits})},
      {"map.generator", "`map.generator`", table("map.generator.", MapGeneratorOptions{})},
      {"start_goal", "`start_goal` (mode: sampled)", table("start_goal.", s.start_goal.sampling)},
      {"random_walk", "`obstacles[i].random_walk`",
       table("obstacles[i].random_walk.", RandomWalkParams{})},
      {"perception", "`perception`", table("perception.", s.perception)},
      {"planner.sdm", "`planner.sdm`", table("planner.sdm.", s.planner.sdm)},
      {"planner.key_turning_nodes", "`planner.key_turning_nodes`",
       table("planner.key_turning_nodes.", s.planner.key_turning_nodes)},
      {"planner.rrt_star", "`planner.rrt_star`", table("planner.rrt_star.", s.planner.rrt_star)},
      {"recovery", "`recovery`", table("recovery.", s.recovery)}};
}

std::vector<Section> trainingTables() {
  const LearningConfig c;
  return {{"expert", "`expert`", table("expert.", c.expert)},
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
                "rpp, mppi, oracle) or a block of --tables scenario or training")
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
