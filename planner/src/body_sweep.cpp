#include "groundstar/planner/body_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace groundstar::planner {
namespace {

// Within this many cells a wall column only touches the body (as BodyChecker counts it).
constexpr double kTouch = 1e-6;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) { return std::remainder(a, kTwoPi); }

// Exact Euclidean distance (cells, centre to centre) from every cell of a w x h region to
// the nearest wall cell, from the walls' row prefix sums: the lower envelope of parabolas
// per column, then per row (Felzenszwalb and Huttenlocher, 2012). Far from any: a large value.
std::vector<float> distance_field(const std::vector<std::uint32_t>& prefix, std::int32_t w,
                                  std::int32_t h) {
  constexpr float kFar = 1e12f;
  const std::size_t row = std::size_t(w) + 1;
  std::vector<float> f(std::size_t(w) * std::size_t(h));
  for (std::int32_t j = 0; j < h; ++j) {
    const std::uint32_t* p = prefix.data() + row * std::size_t(j);
    for (std::int32_t i = 0; i < w; ++i) {
      f[std::size_t(j) * std::size_t(w) + std::size_t(i)] = p[i + 1] != p[i] ? 0.0f : kFar;
    }
  }
  // One dimension: squared distances over n samples `stride` apart, in place.
  std::vector<float> d, z;
  std::vector<std::int32_t> v;
  const auto pass = [&](float* a, std::int32_t n, std::size_t stride) {
    d.resize(std::size_t(n));
    v.resize(std::size_t(n));
    z.resize(std::size_t(n) + 1);
    std::int32_t k = 0;
    v[0] = 0;
    z[0] = -kFar;
    z[1] = kFar;
    const auto at = [&](std::int32_t q) { return a[std::size_t(q) * stride]; };
    for (std::int32_t q = 1; q < n; ++q) {
      float sx = 0.0f;
      for (;;) {
        const std::int32_t r = v[std::size_t(k)];
        sx =
            ((at(q) + float(q) * float(q)) - (at(r) + float(r) * float(r))) / (2.0f * float(q - r));
        if (sx > z[std::size_t(k)] || k == 0) break;
        --k;
      }
      if (sx <= z[std::size_t(k)]) {
        v[0] = q;
        z[0] = -kFar;
        z[1] = kFar;
        k = 0;
        continue;
      }
      ++k;
      v[std::size_t(k)] = q;
      z[std::size_t(k)] = sx;
      z[std::size_t(k) + 1] = kFar;
    }
    k = 0;
    for (std::int32_t q = 0; q < n; ++q) {
      while (z[std::size_t(k) + 1] < float(q)) ++k;
      const std::int32_t r = v[std::size_t(k)];
      d[std::size_t(q)] = float(q - r) * float(q - r) + at(r);
    }
    for (std::int32_t q = 0; q < n; ++q) a[std::size_t(q) * stride] = d[std::size_t(q)];
  };
  for (std::int32_t i = 0; i < w; ++i) pass(f.data() + i, h, std::size_t(w));
  for (std::int32_t j = 0; j < h; ++j) pass(f.data() + std::size_t(j) * std::size_t(w), w, 1);
  for (float& x : f) x = std::sqrt(x);
  return f;
}

}  // namespace

BodySweep::BodySweep(const FootprintMask& walls, const worlds::GridSpec& grid,
                     const CellLimits& limits, const BodyShape& body, const Eigen::Array4i& region)
    : walls_(walls), grid_(grid), bands_(limits), body_(body) {
  check_body_inputs(walls, grid, body);
  bands_.footprint = &walls_;
  x0_ = std::max(0, region[0]);
  y0_ = std::max(0, region[1]);
  w_ = std::max(0, std::min(grid.size_cells[0], region[2]) - x0_);
  h_ = std::max(0, std::min(grid.size_cells[1], region[3]) - y0_);
  nx_ = grid.size_cells[0];
  ny_ = grid.size_cells[1];
  // Once: most columns hold no wall at any level (open ground, a hillside), so a level is
  // built from these alone, and one none of them counts on costs nothing more.
  for (std::int32_t j = 0; j < h_; ++j) {
    for (std::int32_t i = 0; i < w_; ++i) {
      if (!walls_.column(x0_ + i, y0_ + j).empty()) {
        wall_columns_.push_back(std::uint32_t(j) * std::uint32_t(w_) + std::uint32_t(i));
      }
    }
  }
}

BodySweep::Level& BodySweep::level(std::int32_t z) const {
  for (Level& l : levels_) {
    if (l.z == z) return l;
  }
  Level l;
  l.z = z;
  l.empty = true;
  const std::size_t row = std::size_t(w_) + 1;
  for (const std::uint32_t k : wall_columns_) {
    const std::uint32_t j = k / std::uint32_t(w_), i = k % std::uint32_t(w_);
    if (bands_.footprint_clear(x0_ + std::int32_t(i), y0_ + std::int32_t(j), z)) continue;
    if (l.empty) l.prefix.assign(row * std::size_t(h_), 0);
    l.empty = false;
    l.prefix[row * j + i + 1] = 1;
  }
  if (!l.empty) {
    for (std::int32_t j = 0; j < h_; ++j) {
      std::uint32_t* p = l.prefix.data() + row * std::size_t(j);
      for (std::int32_t i = 0; i < w_; ++i) p[i + 1] += p[i];
    }
  }
  levels_.push_back(std::move(l));
  return levels_.back();
}

bool BodySweep::has_distances(Level& l) const {
  constexpr int kQueriesBeforeDistances = 16;
  if (l.empty) return false;
  if (l.distance.empty()) {
    if (++l.queries < kQueriesBeforeDistances) return false;
    l.distance = distance_field(l.prefix, w_, h_);
  }
  return true;
}

float BodySweep::distance_cells(const Level& l, const Eigen::Vector2d& c) const {
  const auto i = std::int32_t(std::floor(c.x())) - x0_, j = std::int32_t(std::floor(c.y())) - y0_;
  if (i < 0 || j < 0 || i >= w_ || j >= h_) return 0.0f;
  return l.distance[std::size_t(j) * std::size_t(w_) + std::size_t(i)];
}

bool BodySweep::polygon_clear(const Eigen::Vector2d* c, int n, std::int32_t z) const {
  double ymin = c[0].y(), ymax = c[0].y(), xmin = c[0].x(), xmax = c[0].x();
  for (int i = 1; i < n; ++i) {
    ymin = std::min(ymin, c[i].y());
    ymax = std::max(ymax, c[i].y());
    xmin = std::min(xmin, c[i].x());
    xmax = std::max(xmax, c[i].x());
  }
  // Columns it may meet: those whose open square overlaps the polygon's open extent, on
  // the grid (beyond it there are no walls, as BodyChecker counts them).
  const auto cy0 = std::max(0, std::int32_t(std::floor(ymin + kTouch)));
  const auto cy1 = std::min(ny_ - 1, std::int32_t(std::ceil(ymax - kTouch)) - 1);
  const auto cx0 = std::max(0, std::int32_t(std::floor(xmin + kTouch)));
  const auto cx1 = std::min(nx_ - 1, std::int32_t(std::ceil(xmax - kTouch)) - 1);
  if (cx0 > cx1 || cy0 > cy1) return true;
  if (cx0 < x0_ || cy0 < y0_ || cx1 >= x0_ + w_ || cy1 >= y0_ + h_) return false;
  const Level& lv = level(z);
  if (lv.empty) return true;
  const std::size_t row = std::size_t(w_) + 1;
  // The rectangle's boundary as a left and a right chain from its lowest corner to its
  // highest, each two edges through its leftmost (rightmost) corner: x along a chain is
  // piecewise linear in y, so over a strip its extreme lies at the strip's ends or at that
  // corner.
  int lo = 0;
  for (int i = 1; i < n; ++i) {
    if (c[i].y() < c[lo].y() || (c[i].y() == c[lo].y() && c[i].x() < c[lo].x())) lo = i;
  }
  const Eigen::Vector2d& bottom = c[lo];
  const Eigen::Vector2d& top = c[(lo + 2) % n];
  const Eigen::Vector2d& right_v = c[(lo + 1) % n];  // counter-clockwise: after the lowest
  const Eigen::Vector2d& left_v = c[(lo + 3) % n];
  struct Side {
    Eigen::Vector2d a, m, b;  // from the bottom through the side's corner to the top
    double s1 = 0.0, s2 = 0.0;
    double x_at(double y) const {
      return y <= m.y() ? (s1 == 0.0 ? m.x() : a.x() + (y - a.y()) * s1)
                        : (s2 == 0.0 ? m.x() : m.x() + (y - m.y()) * s2);
    }
  };
  const auto side = [](const Eigen::Vector2d& a, const Eigen::Vector2d& m,
                       const Eigen::Vector2d& b) {
    Side sd{a, m, b};
    const double d1 = m.y() - a.y(), d2 = b.y() - m.y();
    sd.s1 = d1 > 1e-12 ? (m.x() - a.x()) / d1 : 0.0;
    sd.s2 = d2 > 1e-12 ? (b.x() - m.x()) / d2 : 0.0;
    return sd;
  };
  const Side left = side(bottom, left_v, top), right = side(bottom, right_v, top);
  for (std::int32_t y = cy0; y <= cy1; ++y) {
    // The rectangle's x extent within the strip (y, y + 1), touching excluded.
    const double ya = std::max(double(y) + kTouch, ymin),
                 yb = std::min(double(y + 1) - kTouch, ymax);
    if (ya > yb) continue;
    double xl = std::min(left.x_at(ya), left.x_at(yb));
    if (left.m.y() > ya && left.m.y() < yb) xl = std::min(xl, left.m.x());
    double xr = std::max(right.x_at(ya), right.x_at(yb));
    if (right.m.y() > ya && right.m.y() < yb) xr = std::max(xr, right.m.x());
    const auto x_lo = std::max(cx0, std::int32_t(std::floor(xl + kTouch)));
    const auto x_hi = std::min(cx1, std::int32_t(std::ceil(xr - kTouch)) - 1);
    if (x_lo > x_hi) continue;
    const std::uint32_t* p = lv.prefix.data() + row * std::size_t(y - y0_);
    if (p[x_hi - x0_ + 1] != p[x_lo - x0_]) return false;
  }
  return true;
}

bool BodySweep::clear(const Pose2& pose, std::int32_t level) const {
  return straight_clear(pose.xy_m, pose.xy_m, pose.heading_rad, level);
}

bool BodySweep::straight_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               double heading_rad, std::int32_t level_z) const {
  const double res = grid_.resolution_m;
  const Eigen::Vector2d u(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d v(-u.y(), u.x());
  const Eigen::Vector2d ca = (a - grid_.origin_m.head<2>()) / res;
  const Eigen::Vector2d cb = (b - grid_.origin_m.head<2>()) / res;
  // Along the heading, from behind a's rear to ahead of b's front.
  const double along = (cb - ca).dot(u);
  const double hl = body_.half_length_m / res, hw = body_.half_width_m / res;
  // Distances first, where the level has them: the sweep is the union of the body at positions no
  // more than its half-length apart along it; a wall cell nearer one of them than the inscribed
  // circle reaches is inside, one farther from all than the circumscribed circle is outside.
  if (w_ > 0 && h_ > 0 && has_distances(level(level_z))) {
    const Level& lv = level(level_z);
    const int n = std::max(1, int(std::ceil(std::abs(along) / hl)));
    const double outer = std::hypot(hl, hw) + std::numbers::sqrt2;
    bool all_far = true;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d q = ca + (double(k) / n) * along * u;
      if (q.x() < x0_ || q.y() < y0_ || q.x() >= x0_ + w_ || q.y() >= y0_ + h_) {
        all_far = false;
        break;
      }
      const double dc = distance_cells(lv, q);
      if (dc + 0.5 * std::numbers::sqrt2 < hw - kTouch) return false;
      all_far = all_far && dc >= outer;
    }
    if (all_far) return true;
  }
  const Eigen::Vector2d rear = ca - hl * u + std::min(0.0, along) * u;
  const Eigen::Vector2d front = ca + hl * u + std::max(0.0, along) * u;
  const std::array<Eigen::Vector2d, 4> corners = {rear - hw * v, front - hw * v, front + hw * v,
                                                  rear + hw * v};
  return polygon_clear(corners.data(), 4, level_z);
}

bool BodySweep::turn_clear(const Eigen::Vector2d& xy, double from_rad, double to_rad,
                           std::int32_t level) const {
  const double turn = wrap(to_rad - from_rad);
  if (std::abs(turn) < 1e-9) return clear({xy, from_rad}, level);
  if (disc_clear(xy, body_.circumradius_m(), level)) return true;
  const int steps = std::max(1, int(std::ceil(std::abs(turn) / BodyChecker::kTurnStepRad)));
  for (int i = 0; i <= steps; ++i) {
    if (!clear({xy, from_rad + turn * double(i) / double(steps)}, level)) return false;
  }
  return true;
}

bool BodySweep::disc_clear(const Eigen::Vector2d& xy, double radius_m, std::int32_t z) const {
  const double res = grid_.resolution_m;
  const Eigen::Vector2d c = (xy - grid_.origin_m.head<2>()) / res;
  const double r = radius_m / res;
  const auto cy0 = std::max(0, std::int32_t(std::floor(c.y() - r + kTouch)));
  const auto cy1 = std::min(ny_ - 1, std::int32_t(std::ceil(c.y() + r - kTouch)) - 1);
  const auto cx0 = std::max(0, std::int32_t(std::floor(c.x() - r + kTouch)));
  const auto cx1 = std::min(nx_ - 1, std::int32_t(std::ceil(c.x() + r - kTouch)) - 1);
  if (cx0 > cx1 || cy0 > cy1) return true;
  if (cx0 < x0_ || cy0 < y0_ || cx1 >= x0_ + w_ || cy1 >= y0_ + h_) return false;
  Level& lv = level(z);
  if (lv.empty) return true;
  if (has_distances(lv)) {
    const double dc = distance_cells(lv, c);
    if (dc - std::numbers::sqrt2 >= r) return true;
    if (dc + 0.5 * std::numbers::sqrt2 < r - kTouch) return false;
  }
  const std::size_t row = std::size_t(w_) + 1;
  for (std::int32_t y = cy0; y <= cy1; ++y) {
    const double dy = std::max({0.0, double(y) - c.y(), c.y() - double(y + 1)});
    if (dy >= r) continue;
    const double half = std::sqrt(r * r - dy * dy);
    const auto xl = std::max(cx0, std::int32_t(std::floor(c.x() - half + kTouch)));
    const auto xh = std::min(cx1, std::int32_t(std::ceil(c.x() + half - kTouch)) - 1);
    if (xl > xh) continue;
    const std::uint32_t* p = lv.prefix.data() + row * std::size_t(y - y0_);
    if (p[xh - x0_ + 1] != p[xl - x0_]) return false;
  }
  return true;
}

}  // namespace groundstar::planner
