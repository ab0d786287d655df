#include "groundstar/worlds/primitives.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace groundstar::worlds {
namespace {

struct Point2 {
  double x;
  double z;
};

// Extrudes a simple polygon in the (x, z) plane along y over [-width/2, width/2].
// `profile` must be counter-clockwise in (x, z) and star-shaped from profile[0], so a fan
// from it triangulates the caps without T-junctions: every edge is shared by exactly two
// triangles and all faces point outwards.
TriangleMesh extrude_profile(const std::vector<Point2>& profile, double width) {
  const auto n = static_cast<std::uint32_t>(profile.size());
  const double hw = 0.5 * width;
  TriangleMesh m;
  m.vertices.reserve(2 * n);
  for (const Point2& p : profile) m.vertices.emplace_back(p.x, -hw, p.z);  // index k
  for (const Point2& p : profile) m.vertices.emplace_back(p.x, hw, p.z);   // index n + k
  // A CCW (x, z) polygon has normal -y, so the -y cap keeps the order, the +y cap flips it.
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    m.triangles.push_back({0, k, k + 1});
    m.triangles.push_back({n, n + k + 1, n + k});
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t a = k;
    const std::uint32_t b = (k + 1) % n;
    m.triangles.push_back({a, n + b, b});
    m.triangles.push_back({a, n + a, n + b});
  }
  return m;
}

void place(TriangleMesh& m, const Vec3& origin, double yaw_deg) {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 0) = std::cos(yaw);
  r(0, 1) = -std::sin(yaw);
  r(1, 0) = std::sin(yaw);
  r(1, 1) = std::cos(yaw);
  m.transform(r, origin);
}

}  // namespace

TriangleMesh make_box(const BoxSpec& spec) {
  const Vec3 h = 0.5 * spec.size_m;
  TriangleMesh m = extrude_profile(
      {{-h.x(), -h.z()}, {h.x(), -h.z()}, {h.x(), h.z()}, {-h.x(), h.z()}}, spec.size_m.y());
  place(m, spec.center_m, spec.yaw_deg);
  return m;
}

TriangleMesh make_ramp(const RampSpec& spec) {
  TriangleMesh m = extrude_profile(
      {{0.0, 0.0}, {spec.length_m, 0.0}, {spec.length_m, spec.height_m}}, spec.width_m);
  place(m, spec.origin_m, spec.yaw_deg);
  return m;
}

// One closed solid: the staircase side profile extruded along the width (not a union of
// boxes), so no internal faces confuse inside/outside tests when voxelising. The fan starts
// at the back bottom corner, from which the whole profile is visible.
TriangleMesh make_stairs(const StairsSpec& spec) {
  const int n = spec.steps;
  const double d = spec.step_depth_m;
  const double h = spec.step_height_m;
  std::vector<Point2> profile;
  profile.reserve(static_cast<std::size_t>(2 * n + 2));
  profile.push_back({n * d, 0.0});
  profile.push_back({n * d, n * h});
  // Walk down the steps from the top: step i covers x in [i d, (i+1) d], top at (i+1) h.
  for (int i = n - 1; i >= 0; --i) {
    profile.push_back({i * d, (i + 1) * h});
    if (i > 0) profile.push_back({i * d, i * h});
  }
  profile.push_back({0.0, 0.0});
  TriangleMesh m = extrude_profile(profile, spec.width_m);
  place(m, spec.origin_m, spec.yaw_deg);
  return m;
}

}  // namespace groundstar::worlds
