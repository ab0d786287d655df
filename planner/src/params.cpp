// Planner settings: the names of every planner enum and the `planner:` section of scene files.

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/common/yaml_fields.hpp"
#include "groundstar/planner/planner.hpp"

namespace groundstar::planner {

std::string_view to_string(PlannerKind k) {
  switch (k) {
    case PlannerKind::kGrid:
      return "grid";
    case PlannerKind::kOctree:
      return "octree";
    case PlannerKind::kHierarchical:
      return "hierarchical";
  }
  return "?";
}

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kExpansionLimit:
      return "expansion_limit";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kUnsoundPath:
      return "unsound_path";
    case PlanStatus::kMemoryLimit:
      return "memory_limit";
    case PlanStatus::kCoarseNoPath:
      return "coarse_no_path";
  }
  return "?";
}

std::optional<std::string> inadmissible_because(PlannerKind planner, Heuristic heuristic) {
  if (heuristic == Heuristic::kManhattan) {
    return "the manhattan heuristic (the paper's) overestimates diagonal moves: routes may be "
           "longer than the shortest (euclidean is admissible)";
  }
  if (heuristic == Heuristic::kOctile && planner != PlannerKind::kGrid) {
    return "the octile heuristic is admissible on the grid only (the octree's edges run in any "
           "direction): routes may be longer than the shortest (euclidean is admissible)";
  }
  return std::nullopt;
}

std::string_view to_string(Heuristic h) {
  switch (h) {
    case Heuristic::kManhattan:
      return "manhattan";
    case Heuristic::kEuclidean:
      return "euclidean";
    case Heuristic::kOctile:
      return "octile";
    case Heuristic::kZero:
      return "zero";
  }
  return "?";
}

std::string_view to_string(NeighborMode m) {
  return m == NeighborMode::kPaper ? "paper" : "complete";
}

std::string_view to_string(Constraints c) {
  switch (c) {
    case Constraints::kHard:
      return "hard";
    case Constraints::kSoft:
      return "soft";
    case Constraints::kSoftHard:
      return "soft+hard";
  }
  return "?";
}

std::string_view to_string(PenaltyMode p) {
  return p == PenaltyMode::kPriority ? "priority" : "accumulated";
}

std::string_view to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::kFound:
      return "found";
    case SearchStatus::kNoPath:
      return "no_path";
    case SearchStatus::kExpansionLimit:
      return "expansion_limit";
    case SearchStatus::kTimeout:
      return "timeout";
    case SearchStatus::kMemoryLimit:
      return "memory_limit";
  }
  return "?";
}

namespace {

template <class E, std::size_t N>
E parse_enum(std::string_view s, std::string_view what, const std::array<E, N>& values) {
  std::string known;
  for (E v : values) {
    if (to_string(v) == s) return v;
    if (!known.empty()) known += '|';
    known += to_string(v);
  }
  throw InputError(std::string(what) + " = '" + std::string(s) + "': expected " + known);
}

}  // namespace

PlannerKind parse_planner_kind(std::string_view s, std::string_view what) {
  return parse_enum(
      s, what, std::array{PlannerKind::kGrid, PlannerKind::kOctree, PlannerKind::kHierarchical});
}
Heuristic parse_heuristic(std::string_view s, std::string_view what) {
  return parse_enum(s, what,
                    std::array{Heuristic::kManhattan, Heuristic::kEuclidean, Heuristic::kOctile});
}
PenaltyMode parse_penalty(std::string_view s, std::string_view what) {
  return parse_enum(s, what, std::array{PenaltyMode::kPriority, PenaltyMode::kAccumulated});
}
NeighborMode parse_neighbors(std::string_view s, std::string_view what) {
  return parse_enum(s, what, std::array{NeighborMode::kPaper, NeighborMode::kComplete});
}
Constraints parse_constraints(std::string_view s, std::string_view what) {
  return parse_enum(s, what,
                    std::array{Constraints::kHard, Constraints::kSoft, Constraints::kSoftHard});
}

double check_heuristic_weight(double w, std::string_view what) {
  if (!(w >= 1.0 && w <= kMaxHeuristicWeight)) {
    std::ostringstream os;
    os << what << " = " << w << ": must be in [1, " << kMaxHeuristicWeight << "]";
    throw InputError(os.str());
  }
  return w;
}

PlannerParams parse_planner_params(const std::string& yaml_text, const std::string& source,
                                   PlannerParams p) {
  const YAML::Node node = yaml::load_section(yaml_text, source, "planner");
  if (node.IsNull()) return p;
  const yaml::Context ctx{source, "planner"};
  yaml::require_keys(node, ctx,
                     {"planner", "constraints", "alpha", "heuristic", "heuristic_weight", "penalty",
                      "neighbors", "max_expansions", "timeout_ms", "snap_tolerance_m", "shortcut",
                      "coarse_resolution_m", "corridor_m", "window_m", "heading"});
  const auto field = [&](std::string_view key) { return ctx.where(key); };
  if (node["planner"]) {
    p.planner = parse_planner_kind(yaml::get_string(node, ctx, "planner"), field("planner"));
  }
  if (node["constraints"]) {
    p.constraints =
        parse_constraints(yaml::get_string(node, ctx, "constraints"), field("constraints"));
  }
  p.search.alpha = yaml::get_double(node, ctx, "alpha", p.search.alpha);
  yaml::require_non_negative(p.search.alpha, ctx, "alpha");
  if (p.search.alpha > kMaxAlpha) {
    std::ostringstream os;
    os << ctx.where("alpha") << " = " << p.search.alpha << ": must be at most " << kMaxAlpha;
    throw InputError(os.str());
  }
  if (node["heuristic"]) {
    p.search.heuristic =
        parse_heuristic(yaml::get_string(node, ctx, "heuristic"), field("heuristic"));
  }
  if (node["heuristic_weight"]) {
    p.search.heuristic_weight = check_heuristic_weight(
        yaml::get_double(node, ctx, "heuristic_weight", p.search.heuristic_weight),
        ctx.where("heuristic_weight"));
  }
  if (node["penalty"]) {
    p.search.penalty = parse_penalty(yaml::get_string(node, ctx, "penalty"), field("penalty"));
  }
  if (node["neighbors"]) {
    p.neighbors = parse_neighbors(yaml::get_string(node, ctx, "neighbors"), field("neighbors"));
  }
  const double max_exp =
      yaml::get_double(node, ctx, "max_expansions", double(p.search.max_expansions));
  if (!(max_exp >= 1.0 && max_exp <= 1e15 && max_exp == std::floor(max_exp))) {
    std::ostringstream os;
    os << ctx.where("max_expansions") << " = " << max_exp
       << ": must be a whole number in [1, 1e15]";
    throw InputError(os.str());
  }
  p.search.max_expansions = std::uint64_t(max_exp);
  p.search.timeout_ms = yaml::get_double(node, ctx, "timeout_ms", p.search.timeout_ms);
  yaml::require_positive(p.search.timeout_ms, ctx, "timeout_ms");
  p.snap_tolerance_m = yaml::get_double(node, ctx, "snap_tolerance_m", p.snap_tolerance_m);
  yaml::require_non_negative(p.snap_tolerance_m, ctx, "snap_tolerance_m");
  p.shortcut = yaml::get_bool(node, ctx, "shortcut", p.shortcut);
  p.heading.enabled = yaml::get_bool(node, ctx, "heading", p.heading.enabled);
  for (const auto& [key, value] : {std::pair{"coarse_resolution_m", &p.coarse_resolution_m},
                                   {"corridor_m", &p.corridor_m},
                                   {"window_m", &p.window_m}}) {
    *value = yaml::get_double(node, ctx, key, *value);
    yaml::require_non_negative(*value, ctx, key);
    if (*value > kMaxHierarchyLength) {
      std::ostringstream os;
      os << ctx.where(key) << " = " << *value << ": must be at most " << kMaxHierarchyLength
         << " m";
      throw InputError(os.str());
    }
  }
  return p;
}

}  // namespace groundstar::planner
