#pragma once
// Self-checks (`groundstar plan --check`): invariants a correct map and plan always satisfy,
// verified independently of how they were computed, so a wrong answer is never silent.

#include <cstddef>
#include <string>
#include <vector>

#include "groundstar/planner/planner.hpp"

namespace groundstar::planner {

struct CheckReport {
  std::size_t checked = 0;              // invariants verified
  std::vector<std::string> violations;  // one line each, at most kMaxViolations
  bool ok() const { return violations.empty(); }
  static constexpr std::size_t kMaxViolations = 20;
};

/// The octree's leaves tile its cube exactly (their volumes add up to it, in Morton order
/// without overlap) and each is uniform: a free leaf lies inside the grid and holds no
/// occupied cell, an occupied one holds no free cell. Costs a column scan per leaf column.
[[nodiscard]] CheckReport check_octree(const Octree& tree, const worlds::ColumnOccupancy& columns);

/// For a plan with status ok: every draped point stands on a surface the vehicle may stand
/// on (free, supported, within the slope and clearance limits, no wall in its footprint);
/// consecutive points are joined by a drivable straight line (the surface walk from one
/// reaches the other's level, with no step above the limit); vertical segments are within a
/// step; every vertical segment is labelled by its height (a climb above the step limit
/// exceeds it, a descent beyond it is a drop) and listed; the path starts and ends at the
/// resolved endpoints. A soft plan (Constraints::kSoft) is held to the ground only: its
/// points rest on surfaces of the vehicle's body space (body_space(map, limits), built here
/// unless `map` is one; any slope or clearance) and its climbs and drops may exceed the
/// step, labelled.
[[nodiscard]] CheckReport check_plan(const PlanningMap& map, const PlanResult& result,
                                     const vehicles::PlannerLimits& limits);

}  // namespace groundstar::planner
