#include "ofnav/planning/key_turning_nodes.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ofnav/common/validation.hpp"
#include "ofnav/planning/planning_map.hpp"

namespace ofnav {

void KeyTurningNodeOptions::validate() const {
  validateTable(*this, "key_turning_nodes");
  requireInRange(robot_radius_m, 0.0, 100.0, "key_turning_nodes", "robot_radius_m");
}

std::vector<std::size_t> removeCollinear(const std::vector<Cell>& cells) {
  std::vector<std::size_t> kept;
  if (cells.empty()) return kept;
  kept.push_back(0);
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    const Cell a = cells[kept.back()];
    const Cell b = cells[i];
    const Cell c = cells[i + 1];
    // Twice the signed triangle area (the area method), exact in integers.
    const long long cross = static_cast<long long>(b.col - a.col) * (c.row - a.row) -
                            static_cast<long long>(b.row - a.row) * (c.col - a.col);
    if (cross != 0) kept.push_back(i);
  }
  if (cells.size() > 1) kept.push_back(cells.size() - 1);
  return kept;
}

std::vector<Vec2> extractKeyTurningNodes(const std::vector<Vec2>& points, const PlanningMap& map,
                                         const KeyTurningNodeOptions& options) {
  options.validate();
  const double radius = options.robot_radius_m + options.margin_m;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // Nodes are tracked by their index into `points`. A key turning node remembers the pair of
  // neighbours its shortcut failed against: if a later pass sees the same pair, the segment is
  // the same and fails again, so it is not re-checked (on long paths most nodes are key nodes
  // after the first pass, and re-checking them was most of the work).
  struct Node {
    std::size_t id;
    std::size_t failed_left = kNone;
    std::size_t failed_right = kNone;
  };
  std::vector<Node> nodes;
  nodes.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) nodes.push_back({i});
  std::vector<Node> next;
  bool changed = true;
  while (changed && nodes.size() > 2) {
    changed = false;
    next.clear();
    next.push_back(nodes.front());
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k) {
      // P_{k-1} is the last node kept so far, so a run of redundant nodes collapses in one pass.
      const std::size_t left = next.back().id;
      const std::size_t right = nodes[k + 1].id;
      Node node = nodes[k];
      const bool known_key = node.failed_left == left && node.failed_right == right;
      if (!known_key &&
          map.segmentFree(points[left], points[right], radius, options.sample_step_m)) {
        changed = true;  // P_k is redundant
      } else {
        node.failed_left = left;  // key turning node
        node.failed_right = right;
        next.push_back(node);
      }
    }
    next.push_back(nodes.back());
    nodes.swap(next);
  }
  std::vector<Vec2> out;
  out.reserve(nodes.size());
  for (const Node& n : nodes) out.push_back(points[n.id]);
  return out;
}

}  // namespace ofnav
