#include "groundstar/render/profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/planner.hpp"
#include "ticks.hpp"

namespace groundstar::render {
namespace {

// Height of the highest surface of column (x, y) at most `tol` above z; nullopt if none.
std::optional<double> surface_under(const planner::PlanningMap& map, const Vec3& p, double tol) {
  const worlds::GridSpec& g = map.grid();
  const CellIndex c = g.cell_of(p);
  if (c.x < 0 || c.y < 0 || c.x >= g.size_cells[0] || c.y >= g.size_cells[1]) return std::nullopt;
  std::optional<double> best;
  map.surfaces().for_each_surface(c.x, c.y, [&](const planner::Surface& s) {
    const double h = g.origin_m.z() + s.z * g.resolution_m;
    if (h <= p.z() + tol) best = h;
  });
  return best;
}

using detail::format_tick;
using detail::nice_step;

}  // namespace

ProfileData profile_from_path(const std::vector<Vec3>& points,
                              const std::vector<sim::PlannedClimb>& climbs,
                              const planner::PlanningMap* map, double sample_m) {
  ProfileData d;
  d.climbs = climbs;
  double s = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) s += (points[i] - points[i - 1]).norm();
    d.path.emplace_back(s, points[i].z());
  }
  if (!map || points.size() < 2) return d;
  const double res = map->grid().resolution_m;
  const double step = sample_m > 0 ? sample_m : res * 0.5;
  s = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 &a = points[i - 1], &b = points[i];
    const double len = (b - a).norm();
    const double horizontal = std::hypot(b.x() - a.x(), b.y() - a.y());
    const int n = std::max(1, int(std::ceil(horizontal / step)));
    for (int k = 0; k <= n; ++k) {
      if (k == 0 && i > 1) continue;
      const double f = double(k) / n;
      const Vec3 p = a + (b - a) * f;
      // On a vertical change, look from the higher end so the step's top is found.
      const Vec3 probe(p.x(), p.y(), horizontal < 1e-9 ? std::max(a.z(), b.z()) : p.z());
      if (const auto h = surface_under(*map, probe, 0.5 * res))
        d.surface.emplace_back(s + len * f, *h);
    }
    s += len;
  }
  return d;
}

Image render_profile(const ProfileData& data, int width, int height) {
  if (width < 200 || height < 150 || width > 8192 || height > 8192) {
    throw InputError("profile size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": must be from 200x150 to 8192x8192");
  }
  Image img(width, height, {255, 255, 255});
  const int scale = std::max(1, height / 300);
  const Rgb ink{30, 30, 30}, grid{225, 225, 225}, surface_fill{200, 200, 200},
      surface_line{120, 120, 120}, path_col{214, 28, 28}, climb_col{255, 140, 0},
      limit_col{30, 90, 200};

  double s_max = 1e-6, z_min = 1e300, z_max = -1e300;
  for (const auto& p : data.path) {
    s_max = std::max(s_max, p.x());
    z_min = std::min(z_min, p.y());
    z_max = std::max(z_max, p.y());
  }
  for (const auto& p : data.surface) {
    z_min = std::min(z_min, p.y());
    z_max = std::max(z_max, p.y());
  }
  if (z_min > z_max) z_min = z_max = 0.0;
  const double z_pad = std::max(0.15 * (z_max - z_min), 0.05);
  z_min -= z_pad;
  z_max += z_pad;

  const int left = 12 * 6 * scale, right = width - 16 * scale;
  const int top = 20 * scale;
  const int mid = top + int((height - top) * 0.62);
  const int lower_top = mid + 22 * scale, bottom = height - 22 * scale;
  const auto X = [&](double s) { return left + (right - left) * s / s_max; };
  const auto Y = [&](double z) { return mid - (mid - top) * (z - z_min) / (z_max - z_min); };

  draw_text(img, left, 5 * scale,
            data.title.empty() ? "elevation profile" : data.title + ": elevation profile", ink,
            scale);
  // Axes, grid, ticks.
  const double sx = nice_step(s_max, 10), sz = nice_step(z_max - z_min, 5);
  for (double s = 0; s <= s_max + 1e-9; s += sx) {
    draw_line(img, X(s), top, X(s), mid, grid);
    const std::string t = format_tick(s, sx);
    draw_text(img, int(X(s)) - text_width(t, scale) / 2, mid + 4 * scale, t, ink, scale);
  }
  for (double z = std::ceil(z_min / sz) * sz; z <= z_max + 1e-9; z += sz) {
    draw_line(img, left, Y(z), right, Y(z), grid);
    const std::string t = format_tick(z, sz);
    draw_text(img, left - text_width(t, scale) - 4 * scale, int(Y(z)) - 3 * scale, t, ink, scale);
  }
  draw_text(img, right - text_width("distance along path [m]", scale), mid + 13 * scale,
            "distance along path [m]", ink, scale);
  draw_text(img, 4 * scale, top - 10 * scale + 2, "height [m]", ink, scale);

  // The surface: filled below, outlined.
  for (std::size_t i = 1; i < data.surface.size(); ++i) {
    const auto &a = data.surface[i - 1], &b = data.surface[i];
    fill_rect(img, int(std::floor(X(a.x()))), int(Y(a.y())), int(std::ceil(X(b.x()))) + 1, mid,
              surface_fill);
  }
  for (std::size_t i = 1; i < data.surface.size(); ++i) {
    const auto &a = data.surface[i - 1], &b = data.surface[i];
    draw_line(img, X(a.x()), Y(a.y()), X(b.x()), Y(a.y()), surface_line, scale);
    draw_line(img, X(b.x()), Y(a.y()), X(b.x()), Y(b.y()), surface_line, scale);
  }
  // The path.
  for (std::size_t i = 1; i < data.path.size(); ++i) {
    const auto &a = data.path[i - 1], &b = data.path[i];
    draw_line(img, X(a.x()), Y(a.y()), X(b.x()), Y(b.y()), path_col, 2.0 * scale);
  }
  // Climbs: a marker and the height.
  for (std::size_t i = 0; i < data.climbs.size(); ++i) {
    const sim::PlannedClimb& c = data.climbs[i];
    double z = 0.0;
    for (std::size_t k = 1; k < data.path.size(); ++k) {
      if (data.path[k].x() >= c.at_m - 1e-9) {
        z = data.path[k - 1].y();
        break;
      }
    }
    const double x = X(c.at_m), y0 = Y(z), y1 = Y(z + c.height_m);
    draw_line(img, x, y0, x, y1, climb_col, 4.0 * scale);
    char buf[48];
    std::snprintf(buf, sizeof buf, "climb %zu: %.2f m", i + 1, c.height_m);
    draw_label(img, int(x) + 4 * scale, int(y1) - 12 * scale - int(i % 2) * 10 * scale, buf, ink,
               {255, 255, 255}, scale, 0.8);
  }
  draw_line(img, left, top, left, mid, ink, scale);
  draw_line(img, left, mid, right, mid, ink, scale);

  // Lower panel: vertical change at each step of the path against the step limit.
  double h_max = data.max_step_m;
  std::vector<Eigen::Vector2d> steps;
  for (std::size_t i = 1; i < data.path.size(); ++i) {
    const auto &a = data.path[i - 1], &b = data.path[i];
    const double dz = std::abs(b.y() - a.y()), ds = b.x() - a.x();
    if (dz > 1e-6 && dz >= 0.9 * ds) steps.emplace_back(a.x(), dz);
  }
  for (const auto& s : steps) h_max = std::max(h_max, s.y());
  h_max = std::max(h_max * 1.25, 1e-3);
  const auto Yl = [&](double h) { return bottom - (bottom - lower_top) * h / h_max; };
  draw_text(img, left, lower_top - 10 * scale, "vertical change at each climb/descent [m]", ink,
            scale);
  for (const auto& s : steps) {
    fill_rect(img, int(X(s.x())) - 2 * scale, int(Yl(s.y())), int(X(s.x())) + 2 * scale, bottom,
              climb_col);
  }
  if (data.max_step_m > 0) {
    draw_dashed_line(img, left, Yl(data.max_step_m), right, Yl(data.max_step_m), limit_col, scale,
                     6.0 * scale);
    char buf[48];
    std::snprintf(buf, sizeof buf, "step limit %.3f m", data.max_step_m);
    draw_text(img, right - text_width(buf, scale), int(Yl(data.max_step_m)) - 10 * scale, buf,
              limit_col, scale);
  }
  draw_line(img, left, lower_top, left, bottom, ink, scale);
  draw_line(img, left, bottom, right, bottom, ink, scale);
  const std::string ht = format_tick(h_max / 1.25, nice_step(h_max, 4));
  draw_text(img, left - text_width(ht, scale) - 4 * scale, int(Yl(h_max / 1.25)) - 3 * scale, ht,
            ink, scale);
  draw_text(img, left - text_width("0", scale) - 4 * scale, bottom - 3 * scale, "0", ink, scale);
  return img;
}

}  // namespace groundstar::render
