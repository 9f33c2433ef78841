// The Boost Graph Library's A* on an ofnav grid, for the planner benchmarks' side-by-side
// anchors (bench_planners.cpp, bench_large_maps.cpp): the same 8-connected move rule, the same
// octile heuristic (or none: Dijkstra), property maps reset in O(touched) between queries.
#pragma once

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/two_bit_color_map.hpp>
#include <boost/property_map/property_map.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "ofnav/planning/planning_map.hpp"

namespace ofnav::bench {

using ofnav::PlanningMap;
inline constexpr double kSqrt2 = 1.41421356237309504880;  // the same constant as grid_astar.cpp

// ---------------------------------------------------------------------------------------------
// BGL: the same 8-connected grid as a compressed_sparse_row_graph (BGL's fastest static graph).
// ---------------------------------------------------------------------------------------------
struct EdgeWeight {
  double w;
};
using BglGraph =
    boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeWeight,
                                       boost::no_property, std::uint32_t, std::uint32_t>;
using Vertex = boost::graph_traits<BglGraph>::vertex_descriptor;

// Vertex i is cell i (row-major), blocked cells are isolated vertices. Edges: the 4 orthogonal
// then the 4 diagonal neighbours (ofnav's order), a diagonal only when both orthogonal cells it
// passes are traversable (no corner cutting), weights res and res * sqrt(2).
inline BglGraph buildBglGraph(const PlanningMap& map) {
  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int w = map.grid().width();
  const int h = map.grid().height();
  const double res = map.grid().resolution();
  const auto& t = map.traversableMask();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<EdgeWeight> weights;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const auto u = static_cast<std::uint32_t>(r * w + c);
      if (!t[u]) continue;
      for (int k = 0; k < 8; ++k) {
        const int nc = c + kDc[k], nr = r + kDr[k];
        if (nc < 0 || nr < 0 || nc >= w || nr >= h) continue;
        const auto v = static_cast<std::uint32_t>(nr * w + nc);
        if (!t[v]) continue;
        if (k >= 4 && (!t[static_cast<std::size_t>(r * w + nc)] ||
                       !t[static_cast<std::size_t>(nr * w + c)])) {
          continue;
        }
        edges.emplace_back(u, v);
        weights.push_back({k >= 4 ? res * kSqrt2 : res});
      }
    }
  }
  return BglGraph(boost::edges_are_sorted, edges.begin(), edges.end(), weights.begin(),
                  static_cast<std::uint32_t>(map.grid().cellCount()));
}

// The octile heuristic, computed exactly as GridAStar computes it.
class OctileHeuristic : public boost::astar_heuristic<BglGraph, double> {
 public:
  /// res = 0 gives the zero heuristic: BGL's A* is then Dijkstra.
  OctileHeuristic(int width, double res, Vertex goal)
      : w_(width),
        res_(res),
        gc_(static_cast<int>(goal % width)),
        gr_(static_cast<int>(goal / width)) {}
  double operator()(Vertex v) const {
    const int dx = std::abs(static_cast<int>(v % static_cast<std::uint32_t>(w_)) - gc_);
    const int dy = std::abs(static_cast<int>(v / static_cast<std::uint32_t>(w_)) - gr_);
    const int lo = std::min(dx, dy), hi = std::max(dx, dy);
    return res_ * (hi + (kSqrt2 - 1.0) * lo);
  }

 private:
  int w_;
  double res_;
  int gc_, gr_;
};

struct FoundGoal {};

// Stops the search when the goal is popped (the standard BGL idiom), counts expansions the way
// GridAStar does (the goal's own pop is not an expansion) and records every vertex the search
// writes to, so the property maps can be reset in O(touched) rather than O(V).
class EarlyExitVisitor : public boost::default_astar_visitor {
 public:
  EarlyExitVisitor(Vertex goal, std::size_t* expansions, std::vector<Vertex>* touched)
      : goal_(goal), expansions_(expansions), touched_(touched) {}
  void discover_vertex(Vertex v, const BglGraph&) { touched_->push_back(v); }
  void examine_vertex(Vertex v, const BglGraph&) {
    if (v == goal_) throw FoundGoal{};
    ++*expansions_;
  }

 private:
  Vertex goal_;
  std::size_t* expansions_;
  std::vector<Vertex>* touched_;
};

struct BglResult {
  bool found = false;
  double distance = 0.0;
  std::size_t expansions = 0;
  std::vector<Vertex> path;  // goal -> start
};

// boost::astar_search_no_init on property maps sized once and reused across queries and reset in
// O(touched) after each. The colour map is BGL's two_bit_color_map (a default_color_type vector
// measured the same within 3 %). Only the 4-ary heap's index-in-heap map is allocated inside
// BGL on each call: astar_search_no_init owns it and offers no way to pass one in.
class BglAStar {
 public:
  /// dijkstra: no heuristic (the wavefront NavFn computes, stopped at the goal).
  explicit BglAStar(const BglGraph& g, int width, double res, bool dijkstra = false)
      : g_(g),
        width_(width),
        res_(res),
        dijkstra_(dijkstra),
        color_(boost::num_vertices(g), boost::typed_identity_property_map<Vertex>()) {
    const std::size_t n = boost::num_vertices(g_);
    const double inf = std::numeric_limits<double>::infinity();
    dist_.assign(n, inf);
    cost_.assign(n, inf);
    pred_.resize(n);
    for (std::size_t i = 0; i < n; ++i) pred_[i] = static_cast<Vertex>(i);
    touched_.reserve(n);
  }

  BglResult run(Vertex s, Vertex t) {
    BglResult result;
    const OctileHeuristic h(width_, dijkstra_ ? 0.0 : res_, t);
    const auto index = boost::get(boost::vertex_index, g_);
    dist_[s] = 0.0;
    cost_[s] = h(s);
    touched_.push_back(s);
    try {
      boost::astar_search_no_init(g_, s, h, EarlyExitVisitor(t, &result.expansions, &touched_),
                                  boost::make_iterator_property_map(pred_.data(), index),
                                  boost::make_iterator_property_map(cost_.data(), index),
                                  boost::make_iterator_property_map(dist_.data(), index),
                                  boost::get(&EdgeWeight::w, g_), color_, index,
                                  std::less<double>(), std::plus<double>(),
                                  std::numeric_limits<double>::infinity(), 0.0);
    } catch (const FoundGoal&) {
      result.found = true;
    }
    if (result.found) {
      result.distance = dist_[t];
      for (Vertex v = t;; v = pred_[v]) {
        result.path.push_back(v);
        if (v == s) break;
      }
    }
    const double inf = std::numeric_limits<double>::infinity();
    for (Vertex v : touched_) {
      dist_[v] = inf;
      cost_[v] = inf;
      pred_[v] = v;
      put(color_, v, boost::two_bit_white);
    }
    touched_.clear();
    return result;
  }

 private:
  const BglGraph& g_;
  int width_;
  double res_;
  bool dijkstra_;
  std::vector<double> dist_;
  std::vector<double> cost_;
  std::vector<Vertex> pred_;
  boost::two_bit_color_map<boost::typed_identity_property_map<Vertex>> color_{0};
  std::vector<Vertex> touched_;
};

}  // namespace ofnav::bench
