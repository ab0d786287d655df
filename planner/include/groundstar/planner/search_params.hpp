#pragma once
// The search's settings and the names of its choices: what a planner user sets, without the
// engine (detail/search.hpp, detail/graphs.hpp) that runs them.

#include <cstdint>
#include <string_view>

#include "groundstar/common/progress.hpp"

namespace groundstar::planner {

enum class Heuristic {
  kManhattan,  ///< the paper's; inadmissible once diagonal moves exist
  kEuclidean,  ///< admissible on any graph whose edge cost is at least its length
  kOctile,     ///< tight and admissible on the 26-connected grid only
  kZero,       ///< Dijkstra
};
enum class PenaltyMode {
  kPriority,     ///< the paper: alpha * r(n) enters f only
  kAccumulated,  ///< alpha * r(v) * edge length is added to g: a true path cost
};
/// Which octree leaves are neighbours: the paper's Algorithm 2 (the 26 points just outside a
/// leaf's centre, which misses leaves smaller than its faces) or every leaf whose box
/// touches it within the vehicle's reach (any size).
enum class NeighborMode { kPaper, kComplete };

/// What a search enforces (docs/design.md, "Constraints").
///  - kHard: the vehicle's limits decide which nodes and moves exist (valid nodes rest on a
///    surface it may stand on, at most a step's height above it; moves join surfaces within a
///    step); alpha r(n) only ranks what is left.
///  - kSoft: the paper's. Every free node with a surface somewhere below it is a node, every
///    move between free neighbours is allowed, and only alpha r(n), r from the node's centre,
///    keeps the route on surfaces and off obstacles too tall to climb.
///  - kSoftHard: the paper's nodes (any height above the surface, r from the centre) with the
///    hard limits on the surfaces beneath them: the route may float, the ground it is draped
///    onto obeys every limit.
enum class Constraints { kHard, kSoft, kSoftHard };

enum class SearchStatus { kFound, kNoPath, kExpansionLimit, kTimeout, kMemoryLimit };

[[nodiscard]] std::string_view to_string(Heuristic h);
[[nodiscard]] std::string_view to_string(PenaltyMode p);
[[nodiscard]] std::string_view to_string(NeighborMode m);
[[nodiscard]] std::string_view to_string(Constraints c);
[[nodiscard]] std::string_view to_string(SearchStatus s);

/// One A* search's cost and limits. The planner's (PlannerParams::search) and the engine's
/// are this one struct, so they share these defaults.
struct SearchParams {
  double alpha = 1.0;  ///< weight of r(n), metres of cost per metre of height above the surface
  Heuristic heuristic = Heuristic::kEuclidean;
  /// f = g + w h (+ alpha r): w > 1 expands fewer nodes and finds paths at most w times the
  /// optimal cost (with an admissible heuristic); 1 is plain A*. Large maps plan much faster
  /// at 1.1-1.5.
  double heuristic_weight = 1.0;
  PenaltyMode penalty = PenaltyMode::kPriority;
  std::uint64_t max_expansions = 50'000'000;  ///< nodes expanded at most (then kExpansionLimit)
  double timeout_ms = 60'000.0;               ///< wall time at most (then kTimeout)
  /// The search stops (kMemoryLimit) rather than grow its state beyond this many bytes:
  /// checked before each growth of the node arrays and the open list. The grid planner
  /// refuses maps whose dense search state would exceed it, the octree planner maps whose
  /// per-leaf slots would.
  std::uint64_t max_bytes = std::uint64_t{8} << 30;
  Progress* progress = nullptr;  ///< expansions, when not null; not owned
};

}  // namespace groundstar::planner
