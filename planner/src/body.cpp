#include "groundstar/planner/body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "groundstar/common/contracts.hpp"

namespace groundstar::planner {

BodyShape BodyShape::of(const vehicles::PlannerLimits& limits) {
  if (limits.body_length_m <= 0.0 || limits.body_width_m <= 0.0) return {};
  return {0.5 * limits.body_length_m + limits.body_margin_m,
          0.5 * limits.body_width_m + limits.body_margin_m, limits.body_margin_m};
}

double BodyShape::circumradius_m() const { return std::hypot(half_length_m, half_width_m); }

BodyChecker::BodyChecker(const FootprintMask& walls, const worlds::GridSpec& grid,
                         const CellLimits& limits, const BodyShape& body)
    : walls_(walls), grid_(grid), bands_(limits), body_(body) {
  check_body_inputs(walls, grid, body);
  bands_.footprint = &walls_;
}

void check_body_inputs(const FootprintMask& walls, const worlds::GridSpec& grid,
                       const BodyShape& body) {
  GS_CHECK(!body.empty(), "half extents " + std::to_string(body.half_length_m) + " x " +
                              std::to_string(body.half_width_m) + " m");
  GS_CHECK(walls.nx() == grid.size_cells[0] && walls.ny() == grid.size_cells[1],
           "walls of " + std::to_string(walls.nx()) + " x " + std::to_string(walls.ny()) +
               " columns on a grid of " + std::to_string(grid.size_cells[0]) + " x " +
               std::to_string(grid.size_cells[1]));
}

std::optional<BodyChecker::Hit> BodyChecker::hit(const Pose2& pose, std::int32_t level) const {
  // In cells, relative to the grid's origin.
  const double res = grid_.resolution_m;
  const Eigen::Vector2d c = (pose.xy_m - grid_.origin_m.head<2>()) / res;
  const Eigen::Vector2d u(std::cos(pose.heading_rad), std::sin(pose.heading_rad));
  const Eigen::Vector2d v(-u.y(), u.x());
  const double a = body_.half_length_m / res, b = body_.half_width_m / res;
  // Separating axes: x, y (the column's sides) and u, v (the body's). A column square of
  // half side 1/2 centred q overlaps the rectangle's interior iff no axis separates them;
  // within kTouch cells they only touch (metres / res is not exact: 0.7 / 0.1 = 6.99...).
  constexpr double kTouch = 1e-6;
  const double ext_x = a * std::abs(u.x()) + b * std::abs(v.x());
  const double ext_y = a * std::abs(u.y()) + b * std::abs(v.y());
  const double sq_u = 0.5 * (std::abs(u.x()) + std::abs(u.y()));
  const double sq_v = 0.5 * (std::abs(v.x()) + std::abs(v.y()));
  const std::int32_t nx = grid_.size_cells[0], ny = grid_.size_cells[1];
  const auto x0 = std::max(0, std::int32_t(std::floor(c.x() - ext_x)));
  const auto x1 = std::min(nx - 1, std::int32_t(std::floor(c.x() + ext_x)));
  const auto y0 = std::max(0, std::int32_t(std::floor(c.y() - ext_y)));
  const auto y1 = std::min(ny - 1, std::int32_t(std::floor(c.y() + ext_y)));
  std::optional<Hit> deepest;
  for (std::int32_t y = y0; y <= y1; ++y) {
    const double dy = y + 0.5 - c.y();
    if (std::abs(dy) >= 0.5 + ext_y - kTouch) continue;
    for (std::int32_t x = x0; x <= x1; ++x) {
      if (walls_.column(x, y).empty()) continue;
      const double dx = x + 0.5 - c.x();
      if (std::abs(dx) >= 0.5 + ext_x - kTouch) continue;
      const double du = dx * u.x() + dy * u.y(), dv = dx * v.x() + dy * v.y();
      if (std::abs(du) >= a + sq_u - kTouch || std::abs(dv) >= b + sq_v - kTouch) continue;
      if (bands_.footprint_clear(x, y, level)) continue;
      const double depth = res * std::min(a + sq_u - std::abs(du), b + sq_v - std::abs(dv));
      if (!deepest || depth > deepest->depth_m) deepest = Hit{{x, y, level}, depth};
    }
  }
  return deepest;
}

std::optional<BodyChecker::Hit> BodyChecker::turn_hit(const Eigen::Vector2d& xy_m, double from_rad,
                                                      double to_rad, std::int32_t level) const {
  const double turn = std::remainder(to_rad - from_rad, 2.0 * std::numbers::pi);
  const int steps = std::max(1, int(std::ceil(std::abs(turn) / kTurnStepRad)));
  std::optional<Hit> deepest;
  for (int i = 0; i <= steps; ++i) {
    const double heading = from_rad + turn * double(i) / double(steps);
    const auto h = hit({xy_m, heading}, level);
    if (h && (!deepest || h->depth_m > deepest->depth_m)) deepest = h;
  }
  return deepest;
}

std::vector<double> path_headings(const DrapedPath& path) {
  const auto& p = path.points;
  std::vector<double> out(p.size(), 0.0);
  if (p.empty()) return out;
  // Segment i (p[i] -> p[i+1]) heading, or none when vertical.
  std::vector<std::optional<double>> seg(p.size() > 1 ? p.size() - 1 : 0);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d d = (p[i + 1] - p[i]).head<2>();
    if (d.norm() > 1e-9) seg[i] = std::atan2(d.y(), d.x());
  }
  // Vertical segments take the heading before them, then (at the start) the one after.
  std::optional<double> last;
  for (auto& s : seg) {
    if (s) {
      last = s;
    } else {
      s = last;
    }
  }
  last.reset();
  for (auto it = seg.rbegin(); it != seg.rend(); ++it) {
    if (*it) {
      last = *it;
    } else {
      *it = last;
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t s = std::min(i, seg.empty() ? 0 : seg.size() - 1);
    out[i] = seg.empty() ? 0.0 : seg[s].value_or(0.0);
  }
  return out;
}

BodyReport check_body(const DrapedPath& path, const BodyChecker& checker) {
  BodyReport r;
  const auto& p = path.points;
  if (p.empty()) return r;
  // Levels from the points' heights, as check_plan reads them; the grid is the checker's.
  const worlds::GridSpec& g = checker.grid();
  const double res = g.resolution_m;
  const auto level_of = [&](const Vec3& q) {
    return std::int32_t(std::lround((q.z() - g.origin_m.z()) / res));
  };
  const double margin = checker.body().margin_m;
  bool first_deep = false;
  const auto note = [&](const Vec3& at, const BodyChecker::Hit& h) {
    const bool deep = h.depth_m > margin + 1e-9;
    r.deep_hits += deep;
    r.max_depth_m = std::max(r.max_depth_m, h.depth_m);
    if (!r.first_hit_at || (deep && !first_deep)) {
      r.first_hit_at = at;
      r.first_hit_wall = h.wall;
      first_deep = deep;
    }
  };
  const std::vector<double> heading = path_headings(path);
  // In path order, so the first hit is the first the vehicle meets: the turn in place at a
  // segment's start, then the poses along it.
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double turn =
        i == 0 ? 0.0 : std::remainder(heading[i] - heading[i - 1], 2.0 * std::numbers::pi);
    if (std::abs(turn) >= 1e-6) {
      ++r.turns;
      if (auto h = checker.turn_hit(p[i].head<2>(), heading[i - 1], heading[i], level_of(p[i]))) {
        ++r.turn_hits;
        note(p[i], *h);
      }
    }
    const Eigen::Vector2d a = p[i].head<2>(), b = p[i + 1].head<2>();
    const double len = (b - a).norm();
    if (len <= 1e-9) continue;  // vertical: the poses at its ends are checked
    // On the segment the vehicle stands on the level of its start until the segment's end.
    const int n = std::max(1, int(std::ceil(len / (0.5 * res))));
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / double(n);
      const Vec3 at = p[i] + t * (p[i + 1] - p[i]);
      ++r.poses;
      const std::int32_t lv = level_of(k == n ? p[i + 1] : p[i]);
      if (auto h = checker.hit({a + t * (b - a), heading[i]}, lv)) {
        ++r.straight_hits;
        note(at, *h);
      }
    }
  }
  return r;
}

}  // namespace groundstar::planner
