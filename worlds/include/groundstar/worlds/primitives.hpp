#pragma once
// Closed triangle meshes of simple solids, for scene files and generators.

#include "groundstar/worlds/mesh.hpp"

namespace groundstar::worlds {

/// A box, optionally turned about z by yaw around its centre.
struct BoxSpec {
  Vec3 center_m = Vec3::Zero();
  Vec3 size_m = Vec3::Ones();
  double yaw_deg = 0.0;
};

/// A wedge rising along +x (before yaw) from height 0 at its start edge to `height_m`
/// at its far edge. `origin_m` is the low edge's midpoint on the ground.
struct RampSpec {
  Vec3 origin_m = Vec3::Zero();
  double length_m = 2.0;
  double width_m = 1.0;
  double height_m = 0.5;
  double yaw_deg = 0.0;
};

/// A flight of `steps` solid steps rising along +x (before yaw); `origin_m` is the
/// midpoint of the first step's front edge on the ground.
struct StairsSpec {
  Vec3 origin_m = Vec3::Zero();
  int steps = 3;
  double step_height_m = 0.15;
  double step_depth_m = 0.3;
  double width_m = 1.0;
  double yaw_deg = 0.0;
};

/// Outward-facing, closed (watertight) meshes. Preconditions: sizes > 0, steps >= 1.
[[nodiscard]] TriangleMesh make_box(const BoxSpec& spec);
[[nodiscard]] TriangleMesh make_ramp(const RampSpec& spec);
[[nodiscard]] TriangleMesh make_stairs(const StairsSpec& spec);

}  // namespace groundstar::worlds
