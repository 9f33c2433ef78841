#include "ofnav/map/map_generators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ofnav/common/validation.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav {

std::string_view toString(MapKind kind) {
  switch (kind) {
    case MapKind::Random:
      return "random";
    case MapKind::Rooms:
      return "rooms";
    case MapKind::Maze:
      return "maze";
    case MapKind::Corridors:
      return "corridors";
    case MapKind::Barn:
      return "barn";
  }
  return "random";
}

MapKind mapKindFromString(std::string_view name) {
  if (name == "random") return MapKind::Random;
  if (name == "rooms") return MapKind::Rooms;
  if (name == "maze") return MapKind::Maze;
  if (name == "corridors") return MapKind::Corridors;
  if (name == "barn") return MapKind::Barn;
  throw std::invalid_argument("unknown map kind '" + std::string(name) +
                              "' (known: random, rooms, maze, corridors, barn)");
}

namespace {

void requireRange(double value, double lo, double hi, const char* field) {
  requireInRange(value, lo, hi, "", field);
}

int toCells(double metres, double res) {
  return std::max(1, static_cast<int>(std::lround(metres / res)));
}

void fillRect(OccupancyGrid& g, int c0, int r0, int c1, int r1, CellState s) {
  c0 = std::max(c0, 0);
  r0 = std::max(r0, 0);
  c1 = std::min(c1, g.width() - 1);
  r1 = std::min(r1, g.height() - 1);
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) g.set({c, r}, s);
}

void addBorder(OccupancyGrid& g) {
  fillRect(g, 0, 0, g.width() - 1, 0, CellState::Occupied);
  fillRect(g, 0, g.height() - 1, g.width() - 1, g.height() - 1, CellState::Occupied);
  fillRect(g, 0, 0, 0, g.height() - 1, CellState::Occupied);
  fillRect(g, g.width() - 1, 0, g.width() - 1, g.height() - 1, CellState::Occupied);
}

// Random clutter: rectangular blocks dropped uniformly until the target density is reached.
void generateRandom(OccupancyGrid& g, const MapGeneratorOptions& o, Rng& rng) {
  const double res = o.resolution;
  const int lo = toCells(o.obstacle_min_m, res);
  const int hi = std::max(lo, toCells(o.obstacle_max_m, res));
  const std::size_t target =
      static_cast<std::size_t>(o.density * static_cast<double>(g.cellCount()));
  std::size_t occupied = g.counts().occupied;
  // Bounded: each attempt occupies at least one new cell or is counted as a miss.
  for (int attempt = 0; attempt < 200000 && occupied < target; ++attempt) {
    const int w = static_cast<int>(rng.uniformInt(lo, hi));
    const int h = static_cast<int>(rng.uniformInt(lo, hi));
    const int c0 = static_cast<int>(rng.uniformInt(0, std::max(0, g.width() - w)));
    const int r0 = static_cast<int>(rng.uniformInt(0, std::max(0, g.height() - h)));
    for (int r = r0; r < std::min(r0 + h, g.height()); ++r) {
      for (int c = c0; c < std::min(c0 + w, g.width()); ++c) {
        if (g.at({c, r}) != CellState::Occupied) {
          g.set({c, r}, CellState::Occupied);
          ++occupied;
        }
      }
    }
  }
}

// Rooms: recursive division of the free interior [c0,c1] x [r0,r1] (inclusive, in cells).
void divideRooms(OccupancyGrid& g, int c0, int r0, int c1, int r1, int min_room, int wall, int door,
                 Rng& rng, int depth) {
  const int w = c1 - c0 + 1;
  const int h = r1 - r0 + 1;
  const bool can_split_x = w >= 2 * min_room + wall;
  const bool can_split_y = h >= 2 * min_room + wall;
  if ((!can_split_x && !can_split_y) || depth > 32) return;
  const bool split_x = can_split_x && (!can_split_y || w > h || (w == h && rng.uniform01() < 0.5));
  // A wall position whose two ends do not butt onto a door gap of the enclosing walls.
  auto endsOnWall = [&](int pos) {
    auto blocked = [&](int c, int r) {
      return !g.contains({c, r}) || g.at({c, r}) == CellState::Occupied;
    };
    if (split_x) {
      for (int k = 0; k < wall; ++k)
        if (!blocked(pos + k, r0 - 1) || !blocked(pos + k, r1 + 1)) return false;
    } else {
      for (int k = 0; k < wall; ++k)
        if (!blocked(c0 - 1, pos + k) || !blocked(c1 + 1, pos + k)) return false;
    }
    return true;
  };
  const int lo = (split_x ? c0 : r0) + min_room;
  const int hi = (split_x ? c1 : r1) - min_room - wall + 1;
  int pos = -1;
  for (int attempt = 0; attempt < 16 && pos < 0; ++attempt) {
    const int p = static_cast<int>(rng.uniformInt(lo, hi));
    if (endsOnWall(p)) pos = p;
  }
  if (pos < 0) return;  // every candidate would close a door: leave this room whole
  const int span = split_x ? h : w;
  const int d = std::min(door, span);
  const int door_at = static_cast<int>(rng.uniformInt(0, span - d));
  if (split_x) {
    fillRect(g, pos, r0, pos + wall - 1, r1, CellState::Occupied);
    fillRect(g, pos, r0 + door_at, pos + wall - 1, r0 + door_at + d - 1, CellState::Free);
    divideRooms(g, c0, r0, pos - 1, r1, min_room, wall, door, rng, depth + 1);
    divideRooms(g, pos + wall, r0, c1, r1, min_room, wall, door, rng, depth + 1);
  } else {
    fillRect(g, c0, pos, c1, pos + wall - 1, CellState::Occupied);
    fillRect(g, c0 + door_at, pos, c0 + door_at + d - 1, pos + wall - 1, CellState::Free);
    divideRooms(g, c0, r0, c1, pos - 1, min_room, wall, door, rng, depth + 1);
    divideRooms(g, c0, pos + wall, c1, r1, min_room, wall, door, rng, depth + 1);
  }
}

// Maze: recursive backtracker on a lattice of corridor-sized cells separated by walls.
void generateMaze(OccupancyGrid& g, const MapGeneratorOptions& o, Rng& rng) {
  const int corridor = toCells(o.corridor_width_m, o.resolution);
  const int wall = toCells(o.wall_thickness_m, o.resolution);
  const int pitch = corridor + wall;
  const int nx = (g.width() - wall) / pitch;
  const int ny = (g.height() - wall) / pitch;
  fillRect(g, 0, 0, g.width() - 1, g.height() - 1, CellState::Occupied);
  if (nx < 1 || ny < 1) return;
  auto carveCell = [&](int i, int j) {
    const int c = wall + i * pitch;
    const int r = wall + j * pitch;
    fillRect(g, c, r, c + corridor - 1, r + corridor - 1, CellState::Free);
  };
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(nx) * ny, 0);
  std::vector<std::pair<int, int>> stack;
  const int si = static_cast<int>(rng.uniformInt(0, nx - 1));
  const int sj = static_cast<int>(rng.uniformInt(0, ny - 1));
  stack.emplace_back(si, sj);
  visited[static_cast<std::size_t>(sj) * nx + si] = 1;
  carveCell(si, sj);
  static constexpr int kDi[4] = {1, -1, 0, 0};
  static constexpr int kDj[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    int options[4];
    int count = 0;
    for (int k = 0; k < 4; ++k) {
      const int ni = i + kDi[k], nj = j + kDj[k];
      if (ni >= 0 && nj >= 0 && ni < nx && nj < ny &&
          !visited[static_cast<std::size_t>(nj) * nx + ni])
        options[count++] = k;
    }
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const int k = options[rng.uniformInt(0, count - 1)];
    const int ni = i + kDi[k], nj = j + kDj[k];
    visited[static_cast<std::size_t>(nj) * nx + ni] = 1;
    carveCell(ni, nj);
    // Knock down the wall between (i, j) and (ni, nj).
    const int c = wall + std::min(i, ni) * pitch;
    const int r = wall + std::min(j, nj) * pitch;
    if (kDi[k] != 0) {
      fillRect(g, c + corridor, r, c + pitch - 1, r + corridor - 1, CellState::Free);
    } else {
      fillRect(g, c, r + corridor, c + corridor - 1, r + pitch - 1, CellState::Free);
    }
    stack.emplace_back(ni, nj);
  }
}

// Corridors: a warehouse of rectangular blocks separated by aisles; some blocks are left out
// (open areas) and each block's extent is jittered, so the layout varies with the seed.
void generateCorridors(OccupancyGrid& g, const MapGeneratorOptions& o, Rng& rng) {
  const int aisle = toCells(o.corridor_width_m, o.resolution);
  const int block = toCells(o.block_m, o.resolution);
  const int pitch = aisle + block;
  for (int r = aisle; r + block <= g.height() - 1; r += pitch) {
    for (int c = aisle; c + block <= g.width() - 1; c += pitch) {
      if (rng.uniform01() < 0.15) continue;
      const int jitter = std::max(0, block / 4);
      const int dc0 = static_cast<int>(rng.uniformInt(0, jitter));
      const int dc1 = static_cast<int>(rng.uniformInt(0, jitter));
      const int dr0 = static_cast<int>(rng.uniformInt(0, jitter));
      const int dr1 = static_cast<int>(rng.uniformInt(0, jitter));
      fillRect(g, c + dc0, r + dr0, c + block - 1 - dc1, r + block - 1 - dr1, CellState::Occupied);
    }
  }
}

// BARN (Perille et al., SSRR 2020): the two lateral edge columns always hold cylinders (the
// containment walls); the other cells start filled with probability fill_fraction, then
// smoothBarnField runs smoothing_iterations times.
std::vector<std::uint8_t> barnField(const MapGeneratorOptions& o, Rng& rng) {
  const int n = o.field_cells;
  std::vector<std::uint8_t> f(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      f[static_cast<std::size_t>(j) * n + i] =
          (i == 0 || i == n - 1 || rng.uniform(0.0, 1.0) < o.fill_fraction) ? 1 : 0;
    }
  }
  for (int pass = 0; pass < o.smoothing_iterations; ++pass) smoothBarnField(f, n);
  return f;
}

/// True when a disc of `radius` can move from `from` to `to` over cells whose centres are
/// clear by `radius` (8-connected; a diagonal step needs both cells beside it clear).
bool pathExists(const OccupancyGrid& g, const Vec2& from, const Vec2& to, double radius) {
  const DistanceField field(g, {UnknownCells::Occupied, true});
  const auto cellOf = g.worldToCell(from);
  const auto goalCell = g.worldToCell(to);
  if (!cellOf || !goalCell) return false;
  const int w = g.width(), h = g.height();
  const auto index = [w](int c, int r) { return static_cast<std::size_t>(r) * w + c; };
  std::vector<std::uint8_t> clear(static_cast<std::size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      clear[index(c, r)] = field.isClear(g.cellCenter({c, r}), radius) ? 1 : 0;
    }
  }
  if (!clear[index(cellOf->col, cellOf->row)] || !clear[index(goalCell->col, goalCell->row)]) {
    return false;
  }
  std::vector<std::uint8_t> seen(clear.size(), 0);
  std::vector<Cell> stack{*cellOf};
  seen[index(cellOf->col, cellOf->row)] = 1;
  while (!stack.empty()) {
    const Cell cell = stack.back();
    stack.pop_back();
    if (cell.col == goalCell->col && cell.row == goalCell->row) return true;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dc == 0 && dr == 0) continue;
        const int c = cell.col + dc, r = cell.row + dr;
        if (c < 0 || c >= w || r < 0 || r >= h || seen[index(c, r)] || !clear[index(c, r)]) {
          continue;
        }
        if (dc != 0 && dr != 0 &&
            (!clear[index(cell.col + dc, cell.row)] || !clear[index(cell.col, cell.row + dr)])) {
          continue;
        }
        seen[index(c, r)] = 1;
        stack.push_back({c, r});
      }
    }
  }
  return false;
}

OccupancyGrid generateBarn(const MapGeneratorOptions& o, Rng& rng) {
  const BarnTask task = barnTask(o);
  const int w = std::max(1, static_cast<int>(std::lround(task.width_m / o.resolution)));
  const int h = std::max(1, static_cast<int>(std::lround(task.height_m / o.resolution)));
  const int n = o.field_cells;
  const double r = 0.5 * o.cell_m;
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    const std::vector<std::uint8_t> f = barnField(o, rng);
    OccupancyGrid g(w, h, o.resolution);
    addBorder(g);
    // Each cylinder: the cells whose centres are within its radius.
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (!f[static_cast<std::size_t>(j) * n + i]) continue;
        const Vec2 centre((i + 0.5) * o.cell_m, task.field_y0_m + (j + 0.5) * o.cell_m);
        const int c0 = static_cast<int>(std::floor((centre.x() - r) / o.resolution));
        const int r0 = static_cast<int>(std::floor((centre.y() - r) / o.resolution));
        const int c1 = static_cast<int>(std::floor((centre.x() + r) / o.resolution));
        const int r1 = static_cast<int>(std::floor((centre.y() + r) / o.resolution));
        for (int rr = std::max(r0, 0); rr <= std::min(r1, h - 1); ++rr) {
          for (int cc = std::max(c0, 0); cc <= std::min(c1, w - 1); ++cc) {
            if ((g.cellCenter({cc, rr}) - centre).norm() <= r + 1e-9) {
              g.set({cc, rr}, CellState::Occupied);
            }
          }
        }
      }
    }
    if (pathExists(g, task.start, task.goal, o.path_radius_m)) return g;
  }
  throw MapGenerationFailed("barn: no field with a start-goal path for a robot of radius " +
                            std::to_string(o.path_radius_m) + " m in " +
                            std::to_string(o.max_attempts) + " attempts (fill_fraction " +
                            std::to_string(o.fill_fraction) + ", seed " + std::to_string(o.seed) +
                            ")");
}

}  // namespace

void smoothBarnField(std::vector<std::uint8_t>& f, int n) {
  const auto at = [n](int i, int j) { return static_cast<std::size_t>(j) * n + i; };
  std::vector<std::uint8_t> next(f.size());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      int filled = 0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          const int a = i + di, b = j + dj;
          if (a < 0 || a >= n) {
            ++filled;  // beyond a lateral edge: wall
          } else if (b >= 0 && b < n) {
            filled += f[at(a, b)];  // beyond an end: open
          }
        }
      }
      next[at(i, j)] = filled > 4 ? 1 : (filled < 2 ? 0 : f[at(i, j)]);
    }
  }
  f.swap(next);
}

BarnTask barnTask(const MapGeneratorOptions& o) {
  BarnTask t;
  t.width_m = o.field_cells * o.cell_m;
  t.field_y0_m = 2.0;
  t.start = Vec2(0.5 * t.width_m, 1.0);
  t.start_yaw = 0.5 * M_PI;
  t.goal = Vec2(0.5 * t.width_m, 11.0);
  t.height_m = 12.0;  // 1 m beyond the goal; the field (at most 8.5 m) ends before it
  return t;
}

void MapGeneratorOptions::validate() const {
  validateTable(*this, "");
  // Every size at least one cell.
  requireRange(width_m, resolution, 1e5, "width_m");
  requireRange(height_m, resolution, 1e5, "height_m");
  requireRange(obstacle_min_m, resolution, 1e4, "obstacle_min_m");
  requireRange(obstacle_max_m, obstacle_min_m, 1e4, "obstacle_max_m");
  requireRange(room_min_m, resolution, 1e4, "room_min_m");
  requireRange(door_width_m, resolution, 1e4, "door_width_m");
  requireRange(corridor_width_m, resolution, 1e4, "corridor_width_m");
  requireRange(wall_thickness_m, resolution, 1e4, "wall_thickness_m");
  requireRange(block_m, resolution, 1e4, "block_m");
  if (kind == MapKind::Barn) {
    // The cylinders must be resolved, and the field must end before the goal, 11 m up.
    requireRange(resolution, 1e-3, 0.5 * cell_m, "resolution");
    requireRange(field_cells * cell_m, 0.2, 8.5, "field_cells * cell_m");
  }
  const double cells = (width_m / resolution) * (height_m / resolution);
  if (cells > static_cast<double>(kMaxGridCells)) {
    throw std::invalid_argument("width_m / resolution x height_m / resolution = " +
                                std::to_string(std::llround(cells)) +
                                " cells exceeds the limit of " + std::to_string(kMaxGridCells) +
                                " cells");
  }
}

OccupancyGrid generateMap(const MapGeneratorOptions& o) {
  o.validate();
  const int w = std::max(1, static_cast<int>(std::lround(o.width_m / o.resolution)));
  const int h = std::max(1, static_cast<int>(std::lround(o.height_m / o.resolution)));
  OccupancyGrid g(w, h, o.resolution);
  // One independent stream per kind, so adding a kind never changes another kind's maps.
  Rng rng = Rng(o.seed).split(static_cast<std::uint64_t>(o.kind));
  switch (o.kind) {
    case MapKind::Random:
      if (o.border_walls) addBorder(g);
      generateRandom(g, o, rng);
      break;
    case MapKind::Rooms: {
      addBorder(g);  // rooms are closed by construction
      const int wall = toCells(o.wall_thickness_m, o.resolution);
      divideRooms(g, 1, 1, w - 2, h - 2, toCells(o.room_min_m, o.resolution), wall,
                  toCells(o.door_width_m, o.resolution), rng, 0);
      break;
    }
    case MapKind::Maze:
      generateMaze(g, o, rng);
      break;
    case MapKind::Corridors:
      if (o.border_walls) addBorder(g);
      generateCorridors(g, o, rng);
      break;
    case MapKind::Barn:
      return generateBarn(o, rng);  // its own size; walls contain it by construction
  }
  return g;
}

}  // namespace ofnav
