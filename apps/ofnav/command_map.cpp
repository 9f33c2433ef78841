// `ofnav map generate` and `ofnav map info`.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "cli_common.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/io/ros_map.hpp"
#include "ofnav/map/map_generators.hpp"

namespace ofnav::cli {

namespace {

char cellChar(CellState s) {
  switch (s) {
    case CellState::Occupied:
      return '#';
    case CellState::Unknown:
      return '?';
    case CellState::Free:
      return '.';
  }
  return '.';
}

/// One string per row, top row first.
std::vector<std::string> cellRows(const OccupancyGrid& g) {
  std::vector<std::string> rows;
  rows.reserve(static_cast<std::size_t>(g.height()));
  for (int r = g.height() - 1; r >= 0; --r) {
    std::string line(static_cast<std::size_t>(g.width()), '.');
    for (int c = 0; c < g.width(); ++c) line[static_cast<std::size_t>(c)] = cellChar(g.at({c, r}));
    rows.push_back(std::move(line));
  }
  return rows;
}

/// The numeric `map generate` flags: each is the MapGeneratorOptions field of that name with
/// '-' for '_', so a field's validation message can name its flag.
constexpr std::array<const char*, 14> kGenerateNumberFlags = {
    "--width-m",          "--height-m",         "--resolution", "--density",
    "--obstacle-min-m",   "--obstacle-max-m",   "--room-min-m", "--door-width-m",
    "--corridor-width-m", "--wall-thickness-m", "--block-m",    "--fill-fraction",
    "--cell-m",           "--path-radius-m"};
/// The integer ones, validated the same way.
constexpr std::array<const char*, 3> kGenerateIntegerFlags = {"--smoothing-iterations",
                                                              "--field-cells", "--max-attempts"};

bool isGenerateNumberFlag(const std::string& flag) {
  const auto is = [&](const char* f) { return flag == f; };
  return std::any_of(kGenerateNumberFlags.begin(), kGenerateNumberFlags.end(), is) ||
         std::any_of(kGenerateIntegerFlags.begin(), kGenerateIntegerFlags.end(), is);
}

}  // namespace

void registerMapCommands(CLI::App& app, Action& action) {
  CLI::App* map =
      app.add_subcommand("map", "Map tools: generate procedural maps, inspect map files");
  map->require_subcommand(1);

  // --- map generate ---------------------------------------------------------------------
  auto gen_opts = std::make_shared<MapGeneratorOptions>();
  auto kind = std::make_shared<std::string>("random");
  auto out = std::make_shared<std::string>();
  auto no_border = std::make_shared<bool>(false);
  CLI::App* gen = map->add_subcommand(
      "generate", "Generate a seeded map and write it as ROS map_server YAML + PGM");
  gen->add_option("--kind", *kind, "Map kind: random | rooms | maze | corridors | barn")
      ->check(CLI::IsMember({"random", "rooms", "maze", "corridors", "barn"}))
      ->capture_default_str();
  gen->add_option("--width-m", gen_opts->width_m, "Map width [m]")->capture_default_str();
  gen->add_option("--height-m", gen_opts->height_m, "Map height [m]")->capture_default_str();
  gen->add_option("--resolution", gen_opts->resolution, "Cell size [m/cell] (barn: 0.05)")
      ->capture_default_str();
  gen->add_option("--seed", gen_opts->seed, "Random seed (same seed, same map)")
      ->capture_default_str();
  gen->add_option("--out", *out, "Output YAML path; the PGM is written beside it")->required();
  gen->add_flag("--no-border", *no_border, "random/corridors: no wall around the map");
  gen->add_option("--density", gen_opts->density, "random: target occupied fraction (0..0.9)")
      ->capture_default_str();
  gen->add_option("--obstacle-min-m", gen_opts->obstacle_min_m, "random: smallest block side [m]")
      ->capture_default_str();
  gen->add_option("--obstacle-max-m", gen_opts->obstacle_max_m, "random: largest block side [m]")
      ->capture_default_str();
  gen->add_option("--room-min-m", gen_opts->room_min_m, "rooms: smallest room side [m]")
      ->capture_default_str();
  gen->add_option("--door-width-m", gen_opts->door_width_m, "rooms: door width [m]")
      ->capture_default_str();
  gen->add_option("--corridor-width-m", gen_opts->corridor_width_m,
                  "maze/corridors: corridor (aisle) width [m]")
      ->capture_default_str();
  gen->add_option("--wall-thickness-m", gen_opts->wall_thickness_m,
                  "rooms/maze: wall thickness [m]")
      ->capture_default_str();
  gen->add_option("--block-m", gen_opts->block_m, "corridors: block side between aisles [m]")
      ->capture_default_str();
  gen->add_option("--fill-fraction", gen_opts->fill_fraction,
                  "barn: initial fill probability of a cell (BARN: 0.10-0.30)")
      ->capture_default_str();
  gen->add_option("--smoothing-iterations", gen_opts->smoothing_iterations,
                  "barn: cellular-automaton smoothing passes")
      ->capture_default_str();
  gen->add_option("--cell-m", gen_opts->cell_m, "barn: cylinder diameter and spacing [m]")
      ->capture_default_str();
  gen->add_option("--field-cells", gen_opts->field_cells, "barn: field side in cylinder cells")
      ->capture_default_str();
  gen->add_option("--path-radius-m", gen_opts->path_radius_m,
                  "barn: keep only worlds with a start-goal path for this robot radius [m]")
      ->capture_default_str();
  gen->add_option("--max-attempts", gen_opts->max_attempts,
                  "barn: fields drawn before giving up (exit 1)")
      ->capture_default_str();
  for (const char* name : kGenerateNumberFlags) gen->get_option(name)->check(finiteNumber());
  gen->get_option("--seed")->check(notNegative());
  gen->callback([&action, gen, gen_opts, kind, out, no_border] {
    action = [gen, gen_opts, kind, out, no_border]() {
      MapGeneratorOptions o = *gen_opts;
      o.kind = mapKindFromString(*kind);
      o.border_walls = !*no_border;
      if (o.kind == MapKind::Barn && gen->count("--resolution") == 0) o.resolution = 0.05;
      const std::filesystem::path yaml(*out);
      if (yaml.extension() != ".yaml") {
        throw InputError("--out: expected a path ending in .yaml, got '" + *out + "'");
      }
      // MapGeneratorOptions names its fields (density = 2 ...); say which flag was wrong.
      try {
        o.validate();
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        const std::size_t eq = what.find(" = ");
        std::string flag = "--" + what.substr(0, eq);
        std::replace(flag.begin(), flag.end(), '_', '-');
        if (eq == std::string::npos || !isGenerateNumberFlag(flag)) throw InputError(what);
        throw InputError(flag + ": " + what.substr(eq + 3));
      }
      OccupancyGrid grid(1, 1, o.resolution);
      try {
        grid = generateMap(o);
      } catch (const MapGenerationFailed& e) {
        fmt::print(stderr, "ofnav: {}\n", e.what());
        return static_cast<int>(kExitFailure);
      }
      io::saveRosMap(grid, yaml);
      const CellCounts c = grid.counts();
      fmt::print("wrote {} ({} x {} cells at {} m/cell, {} occupied, seed {})\n", yaml.string(),
                 grid.width(), grid.height(), grid.resolution(), c.occupied, o.seed);
      if (o.kind == MapKind::Barn) {
        const BarnTask t = barnTask(o);
        fmt::print("barn task: start [{}, {}, 90] (facing +y), goal [{}, {}]\n", t.start.x(),
                   t.start.y(), t.goal.x(), t.goal.y());
      }
      return static_cast<int>(kExitOk);
    };
  });

  // --- map info -------------------------------------------------------------------------
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto cells = std::make_shared<bool>(false);
  CLI::App* info = map->add_subcommand(
      "info", "Print a map's size, resolution, origin and cell counts (.yaml or Moving AI .map)");
  info->add_option("file", *file, "Map file (.yaml ROS map_server, or .map Moving AI)")->required();
  info->add_flag("--json", *json, "Print one JSON object instead of text");
  info->add_flag(
      "--cells", *cells,
      "Also print the cells, one string per row, top row first: # occupied, . free, ? unknown");
  info->callback([&action, file, json, cells] {
    action = [file, json, cells]() {
      const OccupancyGrid g = io::loadMap(*file);
      const CellCounts c = g.counts();
      if (*json) {
        nlohmann::ordered_json j;
        j["file"] = *file;
        j["width"] = g.width();
        j["height"] = g.height();
        j["resolution"] = g.resolution();
        j["origin"] = {g.origin().x, g.origin().y, g.origin().yaw};
        j["free"] = c.free;
        j["occupied"] = c.occupied;
        j["unknown"] = c.unknown;
        if (*cells) j["rows"] = cellRows(g);
        fmt::print("{}\n", j.dump(2));
      } else {
        fmt::print("map:        {}\n", *file);
        fmt::print("size:       {} x {} cells ({} m x {} m)\n", g.width(), g.height(),
                   g.width() * g.resolution(), g.height() * g.resolution());
        fmt::print("resolution: {} m/cell\n", g.resolution());
        fmt::print("origin:     x {} m, y {} m, yaw {} rad\n", g.origin().x, g.origin().y,
                   g.origin().yaw);
        fmt::print("cells:      {} free, {} occupied, {} unknown\n", c.free, c.occupied, c.unknown);
        if (*cells) {
          for (const auto& row : cellRows(g)) fmt::print("{}\n", row);
        }
      }
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace ofnav::cli
