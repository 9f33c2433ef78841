// `ofnav params`: every controller's parameter table (common/parameters.hpp) as Markdown, the
// reference docs/controllers.md is generated from.
#include <fmt/core.h>

#include <string>
#include <vector>

#include "cli_common.hpp"
#include "ofnav/control/controller_factory.hpp"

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
    row(info, fmt::format("{}", value), fmt::format("[{}, {}]", info.lo, info.hi));
  }
  void flag(const ParamInfo& info, bool value) { row(info, value ? "on" : "off", "on, off"); }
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
    text += fmt::format("| `{}{}` | {} | {} | {} | {} |\n", prefix_, info.name,
                        info.unit.empty() ? "" : info.unit, range, value, info.doc);
  }
  std::string prefix_;
};

template <class P>
std::string table(const std::string& name, P params) {
  MarkdownRows rows("controller." + name + ".");
  params.describe(rows);
  return "| key | unit | range | default | what it does |\n|---|---|---|---|---|\n" + rows.text;
}

}  // namespace

void registerParamsCommand(CLI::App& app, Action& action) {
  auto only = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "params",
      "Print every controller's parameters (scenario keys controller.NAME.*) as "
      "Markdown tables: unit, range, default, what each does (docs/controllers.md)");
  c->add_option("--controller", *only, "Only this controller")
      ->check(CLI::IsMember({"ofmpc", "neural-ofmpc", "dwa", "rpp", "mppi"}));
  c->callback([&action, only] {
    action = [only] {
      const ControllerSettings d;
      const std::vector<std::pair<std::string, std::string>> tables{
          {"ofmpc", table("ofmpc", d.ofmpc)},
          {"neural-ofmpc", table("neural-ofmpc", d.neural)},
          {"dwa", table("dwa", d.dwa)},
          {"rpp", table("rpp", d.rpp)},
          {"mppi", table("mppi", d.mppi)}};
      bool first = true;
      for (const auto& [name, text] : tables) {
        if (!only->empty() && *only != name) continue;
        fmt::print("{}### `{}`\n\n{}", first ? "" : "\n", name, text);
        first = false;
      }
      return kExitOk;
    };
  });
}

}  // namespace ofnav::cli
