#pragma once
// The elevation profile of a plan: the draped path's height against distance along it, the
// surface under its track, every climb marked, and the vehicle's step limit against the
// height of each vertical change.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "groundstar/render/image.hpp"
#include "groundstar/sim/mission.hpp"

namespace groundstar::planner {
class PlanningMap;
}

namespace groundstar::render {

struct ProfileData {
  std::vector<Eigen::Vector2d> path;     // (arc length m, height m), in order
  std::vector<Eigen::Vector2d> surface;  // (arc length m, surface height m) under the track
  std::vector<sim::PlannedClimb> climbs;
  double max_step_m = 0.0;  // the vehicle's step limit; 0: not drawn
  std::string title;
};

/// Arc lengths (3D, as the planner's climbs count them) and heights of `points`; with a
/// map, the surface under the path's x-y track every `sample_m` metres: the highest
/// surface at most half a cell above the path there.
[[nodiscard]] ProfileData profile_from_path(const std::vector<Vec3>& points,
                                            const std::vector<sim::PlannedClimb>& climbs,
                                            const planner::PlanningMap* map, double sample_m = 0.0);

/// Plots the profile: an upper panel of heights and a lower panel of the vertical change at
/// each climb or descent against the step limit (a dashed line). Throws InputError for a
/// bad size.
[[nodiscard]] Image render_profile(const ProfileData& data, int width = 1200, int height = 600);

}  // namespace groundstar::render
