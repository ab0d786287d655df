#pragma once
// Helpers the planner's source files share; not part of the library's interface.

#include <chrono>
#include <optional>
#include <string>

#include "groundstar/planner/planner.hpp"

namespace groundstar::planner::detail {

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// "source: map of 20 x 30 x 10 cells", the start of every size error.
std::string map_of(const std::string& source, const worlds::GridSpec& g);

/// The footprint radius in cells when the vehicle needs a mask: under half a cell it covers
/// only the node's own column, which the clearance check already keeps free.
std::optional<double> footprint_radius_cells(const PlanningMap& map,
                                             const vehicles::PlannerLimits& limits);

}  // namespace groundstar::planner::detail
