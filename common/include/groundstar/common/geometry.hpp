#pragma once
// Geometric value types, SI units (metres), z up.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace groundstar {

using Vec3 = Eigen::Vector3d;

/// Axis-aligned box in metres; empty when min > max on any axis.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
  }
  Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// Integer cell coordinates in a grid; x varies fastest in flat storage.
struct CellIndex {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

/// "(x, y, z)" for messages, with `precision` significant digits.
[[nodiscard]] inline std::string format_point(const Vec3& p, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace groundstar
