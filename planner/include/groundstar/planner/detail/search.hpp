#pragma once
// One A* engine for every graph (uniform grid, octree leaves), with the paper's
// ground-aware cost f = g + h + alpha * r(n).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "groundstar/planner/detail/zeroed_array.hpp"
#include "groundstar/planner/search_params.hpp"

namespace groundstar::planner {

template <class NodeId>
struct SearchResult {
  SearchStatus status = SearchStatus::kNoPath;
  std::vector<NodeId> nodes;  // start ... goal when found
  double cost = 0.0;          // g(goal), metres (plus penalty when accumulated)
  std::uint64_t expanded = 0;
  std::uint64_t generated = 0;
  std::size_t search_bytes = 0;
  double search_ms = 0.0;
};

inline float heuristic_distance(Heuristic h, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3f d = (a - b).cwiseAbs();
  switch (h) {
    case Heuristic::kManhattan:
      return d.x() + d.y() + d.z();
    case Heuristic::kEuclidean:
      return d.norm();
    case Heuristic::kOctile: {
      float v[3] = {d.x(), d.y(), d.z()};
      std::sort(v, v + 3);  // v[2] >= v[1] >= v[0]
      return v[2] + (std::sqrt(2.0f) - 1.0f) * v[1] + (std::sqrt(3.0f) - std::sqrt(2.0f)) * v[0];
    }
    case Heuristic::kZero:
      break;
  }
  return 0.0f;
}

/// Per-node A* state (g, parent, reached/closed flags) for ids below a bound that may grow
/// during the search. g and parent are read only where the flags say a node was reached,
/// so they need no initialisation: pages a search never touches are never faulted in.
template <class NodeId>
class NodeStates {
 public:
  static constexpr std::uint8_t kReached = 1, kClosed = 2;

  explicit NodeStates(std::size_t n) { resize(std::max<std::size_t>(n, 1)); }

  /// Makes room for id v (amortised doubling).
  void reserve(std::size_t v) {
    if (v >= n_) resize(grown_size(v));
  }
  /// Bytes the arrays would hold after reserve(v).
  std::size_t bytes_after_reserve(std::size_t v) const {
    return (v >= n_ ? grown_size(v) : n_) * kBytesPerNode;
  }
  float& g(NodeId v) { return g_[v]; }
  NodeId& parent(NodeId v) { return parent_[v]; }
  std::uint8_t& flags(NodeId v) { return flags_[v]; }
  std::size_t size() const { return n_; }
  static constexpr std::size_t kBytesPerNode = sizeof(float) + sizeof(NodeId) + 1;

 private:
  std::size_t grown_size(std::size_t v) const { return std::max(v + 1, 2 * n_); }
  void resize(std::size_t n) {
    std::unique_ptr<float[]> g(new float[n]);
    std::unique_ptr<NodeId[]> parent(new NodeId[n]);
    ZeroedArray<std::uint8_t> flags(n);
    if (n_ > 0) {
      std::copy_n(g_.get(), n_, g.get());
      std::copy_n(parent_.get(), n_, parent.get());
      std::copy_n(&flags_[0], n_, &flags[0]);
    }
    g_ = std::move(g);
    parent_ = std::move(parent);
    flags_ = std::move(flags);
    n_ = n;
  }
  std::size_t n_ = 0;
  std::unique_ptr<float[]> g_;
  std::unique_ptr<NodeId[]> parent_;
  ZeroedArray<std::uint8_t> flags_;
};

/// A* over `graph`. A Graph provides:
///   using NodeId = <unsigned integer>;
///   std::size_t capacity() const;                 // ids emitted so far are < capacity()
///   Eigen::Vector3f point(NodeId) const;          // metres, for h (ids it has emitted)
///   float penalty_r(NodeId) const;                // r(n), metres above the surface
///   void for_each_neighbor(NodeId u, F f);        // f(NodeId v, float edge_length_m)
///   std::size_t cache_bytes() const;              // memory the graph used for this search
/// Ties in f go to the larger g, then to the smaller id, so results are deterministic.
template <class Graph>
SearchResult<typename Graph::NodeId> astar(Graph& graph, typename Graph::NodeId start,
                                           typename Graph::NodeId goal,
                                           const SearchParams& params) {
  using NodeId = typename Graph::NodeId;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SearchResult<NodeId> result;

  // A graph that numbers nodes as it meets them (the octree's) grows its capacity; the grid's
  // is fixed. Either way the state arrays cover every id the graph has emitted.
  NodeStates<NodeId> nodes(std::max<std::size_t>(graph.capacity(), 1024));
  constexpr std::uint8_t kReached = NodeStates<NodeId>::kReached;
  constexpr std::uint8_t kClosed = NodeStates<NodeId>::kClosed;
  nodes.reserve(std::max(start, goal));

  struct Entry {
    float f, g;
    NodeId id;
  };
  const auto worse = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.id > b.id;
  };
  std::vector<Entry> heap;
  std::size_t peak_heap = 0;

  const Eigen::Vector3f goal_p = graph.point(goal);
  const float alpha = float(params.alpha);
  const float weight = float(params.heuristic_weight);
  const bool accumulate = params.penalty == PenaltyMode::kAccumulated;
  const auto priority = [&](NodeId v, float gv) {
    const float h = weight * heuristic_distance(params.heuristic, graph.point(v), goal_p);
    return accumulate ? gv + h : gv + h + alpha * graph.penalty_r(v);
  };

  ProgressStage progress(params.progress, "search", 0, "expansions");
  nodes.g(start) = 0.0f;
  nodes.parent(start) = start;
  nodes.flags(start) = kReached;
  heap.push_back({priority(start, 0.0f), 0.0f, start});
  result.status = SearchStatus::kNoPath;

  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), worse);
    const Entry e = heap.back();
    heap.pop_back();
    if ((nodes.flags(e.id) & kClosed) || e.g > nodes.g(e.id)) continue;  // stale entry
    nodes.flags(e.id) |= kClosed;
    if (e.id == goal) {
      result.status = SearchStatus::kFound;
      break;
    }
    if (result.expanded == params.max_expansions) {
      result.status = SearchStatus::kExpansionLimit;
      break;
    }
    ++result.expanded;
    if ((result.expanded & 1023u) == 0) {
      progress.advance(1024);
      if (std::chrono::duration<double, std::milli>(Clock::now() - t0).count() >
          params.timeout_ms) {
        result.status = SearchStatus::kTimeout;
        break;
      }
    }
    const NodeId u = e.id;
    const float gu = e.g;
    bool over_budget = false;
    // What the state would hold if the node arrays or the open list grew now (both double).
    const auto grown_bytes = [&](NodeId v) {
      const std::size_t heap_cap = heap.size() < heap.capacity()
                                       ? heap.capacity()
                                       : std::max<std::size_t>(2 * heap.capacity(), 16);
      return double(nodes.bytes_after_reserve(v)) + double(heap_cap) * sizeof(Entry) +
             double(graph.cache_bytes());
    };
    graph.for_each_neighbor(u, [&](NodeId v, float length) {
      if (over_budget) return;
      if ((v >= nodes.size() || heap.size() == heap.capacity()) &&
          grown_bytes(v) > double(params.max_bytes)) {
        over_budget = true;
        return;
      }
      nodes.reserve(v);
      const std::uint8_t fv = nodes.flags(v);
      if (fv & kClosed) return;
      const float gv = gu + (accumulate ? length * (1.0f + alpha * graph.penalty_r(v)) : length);
      if ((fv & kReached) && gv >= nodes.g(v)) return;
      nodes.g(v) = gv;
      nodes.parent(v) = u;
      nodes.flags(v) = fv | kReached;
      heap.push_back({priority(v, gv), gv, v});
      std::push_heap(heap.begin(), heap.end(), worse);
      ++result.generated;
      peak_heap = std::max(peak_heap, heap.size());
    });
    if (over_budget) {
      result.status = SearchStatus::kMemoryLimit;
      break;
    }
  }

  if (result.status == SearchStatus::kFound) {
    result.cost = nodes.g(goal);
    for (NodeId v = goal;; v = nodes.parent(v)) {
      result.nodes.push_back(v);
      if (v == start) break;
    }
    std::reverse(result.nodes.begin(), result.nodes.end());
  }
  result.search_bytes = nodes.size() * NodeStates<NodeId>::kBytesPerNode +
                        peak_heap * sizeof(Entry) + graph.cache_bytes();
  result.search_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return result;
}

}  // namespace groundstar::planner
