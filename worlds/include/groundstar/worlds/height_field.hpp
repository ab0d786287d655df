#pragma once
// A height field: a regular grid of ground heights (an elevation raster), solid below. Its
// surface is the triangles between neighbouring samples, split as Bullet's
// btHeightfieldTerrainShape splits them, so the planner's cells and the physics ground are
// the same surface.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "groundstar/common/geometry.hpp"

namespace groundstar::worlds {

struct HeightField {
  std::string source;  ///< file name, for messages
  /// The centre of sample (0, 0), metres; samples step +x by dx_m and +y by dy_m.
  double x0_m = 0.0, y0_m = 0.0;
  double dx_m = 1.0, dy_m = 1.0;  ///< > 0
  std::int32_t nx = 0, ny = 0;    ///< samples along x and y, >= 2 each
  /// Heights (metres), x fastest; NaN where the raster has no data (no ground there).
  std::vector<float> z_m;

  float z(std::int32_t i, std::int32_t j) const {
    return z_m[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
  }
  Vec3 vertex(std::int32_t i, std::int32_t j) const {
    return {x0_m + dx_m * i, y0_m + dy_m * j, double(z(i, j))};
  }
  /// The box of the surface (the samples with data); empty when none has.
  Aabb bounds() const;

  /// The ground's slope at sample (i, j), radians: Horn's 3 x 3 estimate (GDAL's and most
  /// GIS tools' `slope`), with the sample's own height for neighbours off the field or
  /// without data. A step between two samples reads atan(rise / (2 spacing)): a 5 cm kerb on
  /// a 5 cm raster 26.6 deg, not the 45 deg of the facet between the two samples.
  float slope_rad(std::int32_t i, std::int32_t j) const {
    const float c = z(i, j);
    const auto at = [&](std::int32_t di, std::int32_t dj) {
      const std::int32_t u = i + di, v = j + dj;
      if (u < 0 || v < 0 || u >= nx || v >= ny) return c;
      const float h = z(u, v);
      return std::isfinite(h) ? h : c;
    };
    const double gx =
        ((at(1, 1) + 2.0 * at(1, 0) + at(1, -1)) - (at(-1, 1) + 2.0 * at(-1, 0) + at(-1, -1))) /
        (8.0 * dx_m);
    const double gy =
        ((at(1, 1) + 2.0 * at(0, 1) + at(-1, 1)) - (at(1, -1) + 2.0 * at(0, -1) + at(-1, -1))) /
        (8.0 * dy_m);
    return float(std::atan(std::hypot(gx, gy)));
  }

  /// A facet steeper than this is a riser (a kerb, a wall's face between two samples), not
  /// ground to stand on: it counts as vertical, as a mesh's step face does, so the step limit
  /// judges the rise, not the slope limit.
  static constexpr double kRiserRad = 60.0 * 3.14159265358979323846 / 180.0;

  /// Calls f(a, b, c, slope_rad) for each triangle of the quads (i, j) with i in [i0, i1),
  /// j in [j0, j1) (clipped to the field), each quad split along (i + 1, j)-(i, j + 1) as
  /// Bullet's default, with the mean slope_rad() of its corners, or pi/2 for a facet steeper
  /// than kRiserRad; a triangle with a corner without data is left out (a hole).
  template <class F>
  void for_each_triangle(std::int32_t i0, std::int32_t i1, std::int32_t j0, std::int32_t j1,
                         F&& f) const {
    i0 = std::max(i0, 0);
    j0 = std::max(j0, 0);
    i1 = std::min(i1, nx - 1);
    j1 = std::min(j1, ny - 1);
    for (std::int32_t j = j0; j < j1; ++j) {
      for (std::int32_t i = i0; i < i1; ++i) {
        const bool a = std::isfinite(z(i, j)), b = std::isfinite(z(i + 1, j));
        const bool c = std::isfinite(z(i, j + 1)), d = std::isfinite(z(i + 1, j + 1));
        if (!(b && c)) continue;
        const float sb = slope_rad(i + 1, j), sc = slope_rad(i, j + 1);
        const auto emit = [&](const Vec3& p, const Vec3& q, const Vec3& r, float slope) {
          const Vec3 n = (q - p).cross(r - p);
          const bool riser = std::atan2(n.head<2>().norm(), n.z()) > kRiserRad;
          f(p, q, r, riser ? float(std::acos(0.0)) : slope);
        };
        if (a)
          emit(vertex(i, j), vertex(i + 1, j), vertex(i, j + 1), (slope_rad(i, j) + sb + sc) / 3);
        if (d) {
          emit(vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1),
               (sb + slope_rad(i + 1, j + 1) + sc) / 3);
        }
      }
    }
  }

  /// The quads [i0, i1) x [j0, j1) whose cells reach the box [x0, x1] x [y0, y1] (metres),
  /// clipped to the field: {i0, i1, j0, j1}.
  std::array<std::int32_t, 4> quads_over(double x0, double x1, double y0, double y1) const {
    const auto lo = [](double v, std::int32_t n) {
      return std::int32_t(std::clamp(std::floor(v), 0.0, double(n)));
    };
    const auto hi = [](double v, std::int32_t n) {
      return std::int32_t(std::clamp(std::ceil(v), 0.0, double(n)));
    };
    return {lo((x0 - x0_m) / dx_m, nx - 1), hi((x1 - x0_m) / dx_m, nx - 1),
            lo((y0 - y0_m) / dy_m, ny - 1), hi((y1 - y0_m) / dy_m, ny - 1)};
  }
};

}  // namespace groundstar::worlds
