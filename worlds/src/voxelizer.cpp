#include "groundstar/worlds/voxelizer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <list>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "groundstar/common/error.hpp"
#include "groundstar/common/parallel.hpp"
#include "groundstar/common/progress.hpp"

namespace groundstar::worlds {
namespace {

// --- Akenine-Moeller triangle/box overlap, in box-centred coordinates -------------------

bool axis_separates(const Vec3& axis, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                    const Vec3& half) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r =
      half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) + half.z() * std::abs(axis.z());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

// Whether the plane through `p` (box-centred) with normal `n` misses the box.
bool plane_separates(const Vec3& n, const Vec3& p, const Vec3& half) {
  const double r =
      half.x() * std::abs(n.x()) + half.y() * std::abs(n.y()) + half.z() * std::abs(n.z());
  return std::abs(n.dot(p)) > r;
}

}  // namespace

bool triangle_box_overlap(const Vec3& box_center, const Vec3& box_half, const Vec3& a,
                          const Vec3& b, const Vec3& c) {
  const Vec3 v0 = a - box_center, v1 = b - box_center, v2 = c - box_center;
  // Box face normals: the triangle's bounds against the box.
  for (int i = 0; i < 3; ++i) {
    if (std::min({v0[i], v1[i], v2[i]}) > box_half[i] ||
        std::max({v0[i], v1[i], v2[i]}) < -box_half[i]) {
      return false;
    }
  }
  const Vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  // Triangle normal: plane against the box.
  const Vec3 n = e0.cross(e1);
  if (axis_separates(n, v0, v1, v2, box_half)) return false;
  // Nine edge cross products.
  const Vec3 units[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& u : units) {
    for (const Vec3* e : {&e0, &e1, &e2}) {
      const Vec3 axis = u.cross(*e);
      if (axis.squaredNorm() == 0.0) continue;
      if (axis_separates(axis, v0, v1, v2, box_half)) return false;
    }
  }
  return true;
}

namespace {

// floor/ceil of a cell coordinate as an int, clamped to [-1, n] first so geometry far off
// the grid cannot overflow the conversion; NaN counts as below the grid.
double clamp_cell(double v, int n) { return v >= -1.0 ? std::min(v, double(n)) : -1.0; }
int cell_floor(double v, int n) { return static_cast<int>(std::floor(clamp_cell(v, n))); }
int cell_ceil(double v, int n) { return static_cast<int>(std::ceil(clamp_cell(v, n))); }

// Slopes below this are flat (rounding of horizontal faces).
constexpr float kFlatRad = 1e-4f;
constexpr float kHalfPi = 1.5707963267948966f;

// A touching triangle's part in a cell's flattest up-facing slope (infinity: not up-facing)
// and in its steepest face (down-facing counts as vertical).
float flattest_of(float tilt) {
  return tilt < kHalfPi ? tilt : std::numeric_limits<float>::infinity();
}
float steepest_of(float tilt) { return std::min(tilt, kHalfPi); }

// The columns [x0, x1) x [y0, y1) one pass voxelises: the whole grid, or one tile.
struct Window {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

Vec3 to_grid(const GridSpec& spec, const Vec3& p) {
  return (p - spec.origin_m) / spec.resolution_m;
}

// Calls cell(x, y, z, tilt) for every cell inside the window the triangle (grid units)
// overlaps, except cells it only touches on their boundary, so a box whose faces lie on grid
// planes occupies exactly the cells inside it. Columns in row order, z ascending in each.
// `tilt` is the angle of the triangle's normal from +z: its slope when up-facing (< pi/2).
template <class F>
void for_each_surface_cell(const GridSpec& spec, const Window& win, const Vec3& a, const Vec3& b,
                           const Vec3& c, F&& cell) {
  const Vec3 lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const int lim[3][2] = {{win.x0, win.x1}, {win.y0, win.y1}, {0, spec.size_cells[2]}};
  int i0[3], i1[3];
  for (int k = 0; k < 3; ++k) {
    i0[k] = std::max(lim[k][0], cell_floor(lo[k], spec.size_cells[k]));
    i1[k] = std::min(lim[k][1] - 1, cell_floor(hi[k], spec.size_cells[k]));
    if (i0[k] > i1[k]) return;
  }
  const Vec3 normal = (b - a).cross(c - a);
  const double nn = normal.norm();
  if (nn == 0.0) return;  // degenerate: no area, no surface
  // Up-facing triangles carry a slope the planner can test against the vehicle; steep and
  // down-facing ones tell a wall's edge from a ramp's voxel step.
  const bool up_facing = normal.z() > 1e-9 * nn;
  const float tilt = up_facing ? static_cast<float>(std::acos(std::min(1.0, normal.z() / nn)))
                               : static_cast<float>(std::acos(std::max(-1.0, normal.z() / nn)));
  // Cells the triangle only touches on their faces stay free (shrunk box).
  const Vec3 half = Vec3::Constant(0.5 - 1e-7);
  // A cell can only overlap the triangle where the triangle's plane passes through the
  // cell's column, so each column tests just the z range the plane spans over its square
  // (padded for rounding) rather than the whole bounding box: the same cells, found much
  // faster for large sloped triangles (ramps). Steep planes test the whole range.
  const bool use_plane = std::abs(normal.z()) > 1e-3 * nn;
  const double dzdx = use_plane ? -normal.x() / normal.z() : 0.0;
  const double dzdy = use_plane ? -normal.y() / normal.z() : 0.0;
  const double reach = 0.5 * (std::abs(dzdx) + std::abs(dzdy)) + 1e-6;
  // Seen from above, a column's square lies strictly inside the triangle, strictly outside
  // one of its edges, or across an edge. Inside, the triangle fills the column's section of
  // its plane, so a cell overlaps it exactly when the plane (and the triangle's z range)
  // passes through the cell: two of the thirteen separating axes. Outside, no cell can
  // overlap. Only columns across an edge need the full test. (Non-steep triangles only.)
  enum class Column { kInside, kOutside, kEdge };
  const double orient = normal.z() > 0.0 ? 1.0 : -1.0;
  const Vec3* v[3] = {&a, &b, &c};
  const auto classify = [&](int x, int y) {
    if (!use_plane) return Column::kEdge;
    bool inside = true;
    for (int e = 0; e < 3; ++e) {
      const Vec3& p = *v[e];
      const Vec3& q = *v[(e + 1) % 3];
      const double dx = orient * (q.x() - p.x()), dy = orient * (q.y() - p.y());
      // The edge function at the square's corner (x, y), and its least and greatest over
      // the four corners.
      const double w = dx * (y - p.y()) - dy * (x - p.x());
      const double w_min = w + std::min(0.0, -dy) + std::min(0.0, dx);
      const double w_max = w + std::max(0.0, -dy) + std::max(0.0, dx);
      const double eps = 1e-9 * (std::abs(dx) + std::abs(dy));
      if (w_max < -eps) return Column::kOutside;
      inside = inside && w_min > eps;
    }
    return inside ? Column::kInside : Column::kEdge;
  };
  const double zmin = lo.z(), zmax = hi.z();
  for (int y = i0[1]; y <= i1[1]; ++y) {
    for (int x = i0[0]; x <= i1[0]; ++x) {
      int z0 = i0[2], z1 = i1[2];
      // The plane's height at the column's centre; it moves by `reach` within the square.
      const double zc = a.z() + dzdx * (x + 0.5 - a.x()) + dzdy * (y + 0.5 - a.y());
      if (use_plane && std::isfinite(zc)) {
        z0 = std::max(z0, static_cast<int>(std::floor(std::max(zc - reach, double(z0)))));
        z1 = std::min(z1, static_cast<int>(std::floor(std::min(zc + reach, double(z1)))));
      }
      const Column kind = classify(x, y);
      if (kind == Column::kOutside) continue;
      if (kind == Column::kInside) {
        for (int z = z0; z <= z1; ++z) {
          const Vec3 center(x + 0.5, y + 0.5, z + 0.5);
          if (zmin > center.z() + half.z() || zmax < center.z() - half.z()) continue;
          if (!plane_separates(normal, a - center, half)) cell(x, y, z, tilt);
        }
        continue;
      }
      for (int z = z0; z <= z1; ++z) {
        const Vec3 center(x + 0.5, y + 0.5, z + 0.5);
        if (triangle_box_overlap(center, half, a, b, c)) cell(x, y, z, tilt);
      }
    }
  }
}

// Top-left rule for a counter-clockwise triangle (y up): a point exactly on an edge belongs
// to the triangle only for left edges (going down) and top edges (horizontal, going left),
// so two triangles sharing an edge never both count a column centre on it.
bool edge_includes(double w, double dx, double dy) {
  if (w > 0.0) return true;
  if (w < 0.0) return false;
  return dy < 0.0 || (dy == 0.0 && dx < 0.0);
}

// Calls hit(x, y, z) for every column centre inside the window that the triangle (grid
// units) covers seen from above, z its height there: the crossings of the ray parity fill.
template <class F>
void for_each_crossing(const GridSpec& spec, const Window& win, Vec3 a, Vec3 b, Vec3 c, F&& hit) {
  double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  if (area2 == 0.0) return;  // vertical: no column crosses its interior
  if (area2 < 0.0) {
    std::swap(b, c);
    area2 = -area2;
  }
  const double xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
  const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
  // Column centres x + 0.5 within [xmin, xmax].
  const int nx = spec.size_cells[0], ny = spec.size_cells[1];
  const int x0 = std::max(win.x0, cell_ceil(xmin - 0.5, nx));
  const int x1 = std::min(win.x1 - 1, cell_floor(xmax - 0.5, nx));
  const int y0 = std::max(win.y0, cell_ceil(ymin - 0.5, ny));
  const int y1 = std::min(win.y1 - 1, cell_floor(ymax - 0.5, ny));
  const Vec3* v[3] = {&a, &b, &c};
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      double w[3];
      bool inside = true;
      for (int e = 0; e < 3 && inside; ++e) {
        const Vec3& p = *v[e];
        const Vec3& q = *v[(e + 1) % 3];
        const double dx = q.x() - p.x(), dy = q.y() - p.y();
        // From the edge's lower endpoint (x, then y), whichever way the triangle runs it: the
        // two triangles sharing an edge compute the same number with opposite signs, so a
        // centre on (or within rounding of) a long shared edge is counted exactly once.
        const bool flip = q.x() < p.x() || (q.x() == p.x() && q.y() < p.y());
        const Vec3& s = flip ? q : p;
        const Vec3& t = flip ? p : q;
        const double wc = (t.x() - s.x()) * (py - s.y()) - (t.y() - s.y()) * (px - s.x());
        w[e] = flip ? -wc : wc;
        inside = edge_includes(w[e], dx, dy);
      }
      if (!inside) continue;
      // Barycentric weights: w[e] is opposite the vertex after the edge's end.
      hit(x, y, (w[1] * a.z() + w[2] * b.z() + w[0] * c.z()) / area2);
    }
  }
}

struct Crossing {
  std::uint64_t column;  // an index of the column, in any order consistent per pass
  double z;              // in cells, relative to the grid origin
  bool operator<(const Crossing& o) const {
    return column != o.column ? column < o.column : z < o.z;
  }
};

// Sorts a solid part's crossings and calls fill(column, z0, z1) for the cells [z0, z1] of
// each column that lie inside it: crossings paired from the top, cells whose centre lies
// strictly between a pair; an odd one left over means solid down to the bottom.
template <class F>
void fill_from_crossings(std::vector<Crossing>& crossings, int nz, F&& fill) {
  std::sort(crossings.begin(), crossings.end());
  std::size_t i = 0;
  while (i < crossings.size()) {
    std::size_t j = i;
    while (j < crossings.size() && crossings[j].column == crossings[i].column) ++j;
    std::size_t k = j;
    while (k > i) {
      const double top = crossings[k - 1].z;
      const double bottom = (k - 1 > i) ? crossings[k - 2].z : -1e300;
      const double lo = std::max(bottom, -1.0);
      int z0 = std::max(0, cell_floor(lo + 0.5, nz));
      int z1 = std::min(nz - 1, cell_ceil(top - 0.5, nz) - 1);
      while (z0 <= z1 && !(z0 + 0.5 > bottom)) ++z0;
      while (z1 >= z0 && !(z1 + 0.5 < top)) --z1;
      if (z0 <= z1) fill(crossings[i].column, z0, z1);
      k = (k - 1 > i) ? k - 2 : i;
    }
    i = j;
  }
}

// The cell of a cloud point on grid `g`, or nothing when it lies outside the grid. A point on
// a surface marks the cell under it: one exactly on a cell's top face (a floor at 0.05 m on
// 0.05 m cells) marks that cell, not the one above, as a mesh face on a grid plane does; one
// within `tolerance_m` above a face counts as on it (the cloud's noise).
// A height field's vertex in grid units. Its height is a float (0.3 is 0.30000001): one within
// a float's rounding (and a micrometre) of a cell's face lies on it, so a raster of a ground on
// the grid's planes makes the cells the ground's mesh makes, not a cell more.
Vec3 field_to_grid(const GridSpec& g, const Vec3& p) {
  Vec3 q = to_grid(g, p);
  const double face = std::round(q.z());
  if (std::abs(q.z() - face) <= (1e-6 + 2.4e-7 * std::abs(p.z())) / g.resolution_m) q.z() = face;
  return q;
}

// The column (x, y) of a cloud point on grid `g`, or nothing off the grid's columns.
std::optional<std::array<int, 2>> point_column(const GridSpec& g, const Eigen::Vector3f& p) {
  std::array<int, 2> c{};
  for (int k = 0; k < 2; ++k) {
    const double v = std::floor((double(p[k]) - g.origin_m[k]) / g.resolution_m);
    if (!(v >= 0.0 && v < double(g.size_cells[std::size_t(k)]))) return std::nullopt;
    c[std::size_t(k)] = int(v);
  }
  return c;
}

std::optional<std::array<int, 3>> point_cell(const GridSpec& g, const Eigen::Vector3f& p,
                                             double tolerance_m) {
  const auto column = point_column(g, p);
  if (!column) return std::nullopt;
  // A float holds 0.1 as 0.10000000149: a point written on a face would lie above it and mark
  // the cell over the face. Heights within a tenth of a millimetre and float rounding of a
  // face count as on it.
  const double slack_m = tolerance_m + 1e-4 + 2.4e-7 * std::abs(double(p.z()));
  const double z = std::ceil((double(p.z()) - g.origin_m.z() - slack_m) / g.resolution_m) - 1.0;
  if (!(z >= 0.0 && z < double(g.size_cells[2]))) return std::nullopt;
  return std::array<int, 3>{(*column)[0], (*column)[1], int(z)};
}

// The cells [lo, hi) per axis a voxel-map block covers on grid `g` (clipped to it), or nothing
// when it covers none. A block that only reaches into a cell by float rounding (an OctoMap's
// leaf on the same lattice, a float off at 1 km) does not cover it: a thousandth of a cell
// and the float's precision at that coordinate count as on the face.
std::optional<std::array<int, 6>> block_cells(const GridSpec& g, const VoxelBlock& b) {
  std::array<int, 6> r{};
  for (int k = 0; k < 3; ++k) {
    const auto cells = [&](float v, double sign) {
      const double slack = 1e-3 + 2.4e-7 * std::abs(double(v)) / g.resolution_m;
      return (double(v) - g.origin_m[k]) / g.resolution_m + sign * slack;
    };
    const double n = double(g.size_cells[std::size_t(k)]);
    const double lo = std::clamp(std::floor(cells(b.min_m[k], 1.0)), 0.0, n);
    const double hi = std::clamp(std::ceil(cells(b.max_m[k], -1.0)), 0.0, n);
    if (!(hi > lo)) return std::nullopt;
    r[std::size_t(2 * k)] = int(lo);
    r[std::size_t(2 * k + 1)] = int(hi);
  }
  return r;
}

constexpr int kRampWindow = 8;  // columns around a voxel map's rise that tell a ramp (below)

// block_cells() on `g` widened by kRampWindow columns each way, in g's own columns (x and y
// from -kRampWindow to n + kRampWindow): the blocks a tile's ramps look at past g's edge.
std::optional<std::array<int, 6>> block_cells_widened(const GridSpec& g, const VoxelBlock& b) {
  GridSpec wide = g;
  for (int k = 0; k < 2; ++k) {
    wide.origin_m[k] -= kRampWindow * g.resolution_m;
    wide.size_cells[std::size_t(k)] += 2 * kRampWindow;
  }
  auto c = block_cells(wide, b);
  if (c) {
    for (int i = 0; i < 4; ++i) (*c)[std::size_t(i)] -= kRampWindow;
  }
  return c;
}

// The columns whose tops a ramp on grid `g` may look at, in g's columns: those of the world's
// grid when `g` is a crop of it (same lattice, resolution and z; a planner's window), so a
// crop reads the slopes the whole map reads; else g's own.
Window ramp_columns(const GridSpec& world_grid, const GridSpec& g) {
  const Window own{0, 0, g.size_cells[0], g.size_cells[1]};
  if (g.resolution_m != world_grid.resolution_m || g.origin_m.z() != world_grid.origin_m.z() ||
      g.size_cells[2] != world_grid.size_cells[2]) {
    return own;
  }
  std::array<int, 2> o{};
  for (int k = 0; k < 2; ++k) {
    const double at = (g.origin_m[k] - world_grid.origin_m[k]) / g.resolution_m;
    o[std::size_t(k)] = int(std::lround(at));
    if (!(std::abs(at - o[std::size_t(k)]) < 1e-6)) return own;
  }
  return {-o[0], -o[1], world_grid.size_cells[0] - o[0], world_grid.size_cells[1] - o[1]};
}

// A plane z = a x + b y + c fitted by least squares to the points `use` marks among p[0, n)
// (noise_m: the scatter to expect at least); nothing with fewer than three or when they do
// not span a plane in x-y.
struct PlaneFit {
  double a = 0.0, b = 0.0, c = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  float slope() const { return float(std::atan(std::hypot(a, b))); }
};

std::optional<PlaneFit> fit_plane(const World& world,
                                  const std::pair<std::uint64_t, std::uint32_t>* p, std::size_t n,
                                  const std::vector<std::uint8_t>& use, double noise_m) {
  std::size_t k = 0;
  PlaneFit f;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d q = world.points[p[i].second].cast<double>();
    if (k == 0) f.origin = q;
    mean += q - f.origin;
    ++k;
  }
  if (k < 3) return std::nullopt;
  mean /= double(k);
  double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d d = world.points[p[i].second].cast<double>() - f.origin - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
    sxz += d.x() * d.z();
    syz += d.y() * d.z();
  }
  const double det = sxx * syy - sxy * sxy, scale = (sxx + syy) * (sxx + syy);
  if (!(scale > 0.0) || !(det > 1e-6 * scale)) return std::nullopt;
  f.a = (sxz * syy - syz * sxy) / det;
  f.b = (syz * sxx - sxz * sxy) / det;
  f.c = mean.z() - f.a * mean.x() - f.b * mean.y();
  // A tilt the points' scatter explains is no tilt: the gradient is kept only where it
  // stands three standard errors clear of zero (the scatter from the residuals, and at least
  // the cloud's noise), so a noisy floor reads flat and a ramp keeps its slope.
  double rss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d d = world.points[p[i].second].cast<double>() - f.origin - mean;
    const double r = d.z() - (f.a * d.x() + f.b * d.y());
    rss += r * r;
  }
  const double sigma2 = std::max(k > 3 ? rss / double(k - 3) : 0.0, noise_m * noise_m);
  const double var_a = sigma2 * syy / det, var_b = sigma2 * sxx / det;
  if (sigma2 > 0.0 && f.a * f.a / var_a + f.b * f.b / var_b < 9.0) {
    f.a = 0.0;
    f.b = 0.0;
  }
  return f;
}

// The slopes (radians) of a column's surface from its points p[0, n) (the top cell's and the
// one's under it). Where the points reach further down than the top envelope's tilt (the
// plane through the points within the height tolerance of the highest of each quarter of
// the column) explains, by a quarter of a
// cell and the cloud's height tolerance, a face stands under an edge: `flattest` is the envelope's
// (the edge's top) and `steepest` vertical, as a mesh's wall. Otherwise all lie on one surface:
// both are the plane through them all. 0 where no plane fits (fewer than three points or quarters).
std::pair<float, float> point_slopes(const World& world, const GridSpec& g,
                                     const std::pair<std::uint64_t, std::uint32_t>* p,
                                     std::size_t n, double tolerance_m,
                                     std::vector<std::uint8_t>& use) {
  use.assign(n, 1);
  const auto all = fit_plane(world, p, n, use, 0.5 * tolerance_m);
  // The quarter of the column each point lies in (cells of a column share x-y), and the
  // highest point of each quarter.
  const auto quarter = [&](const Eigen::Vector3f& q) {
    int part[2];
    for (int k = 0; k < 2; ++k) {
      const double u = (double(q[k]) - g.origin_m[k]) / g.resolution_m;
      part[k] = std::clamp(int(std::floor((u - std::floor(u)) * 2.0)), 0, 1);
    }
    return std::uint8_t(part[1] * 2 + part[0]);
  };
  std::array<std::size_t, 4> best;
  best.fill(n);
  double top = -std::numeric_limits<double>::infinity(), bottom = -top;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& q = world.points[p[i].second];
    top = std::max(top, double(q.z()));
    bottom = std::min(bottom, double(q.z()));
    use[i] = quarter(q);  // kept until the envelope below replaces it
    std::size_t& b = best[use[i]];
    if (b == n || q.z() > world.points[p[b].second].z()) b = i;
  }
  // Each quarter's points within the height tolerance (the noise) of its highest.
  for (std::size_t i = 0; i < n; ++i) {
    const double z = double(world.points[p[i].second].z());
    use[i] = z >= double(world.points[p[best[use[i]]].second].z()) - tolerance_m;
  }
  const auto envelope = fit_plane(world, p, n, use, 0.5 * tolerance_m);
  const float on_top = envelope ? envelope->slope() : 0.0f;
  const double across = std::tan(double(on_top)) * g.resolution_m * std::numbers::sqrt2;
  if (top - bottom > across + 0.25 * g.resolution_m + tolerance_m) {
    // A face under an edge: the edge's top is the envelope's, its steepest a wall's.
    return {on_top, float(std::numbers::pi / 2)};
  }
  // One surface: every point is on it, and the plane through them all is the better fit.
  const float flattest = all ? all->slope() : on_top;
  const float steepest = flattest;
  return {flattest, steepest};
}

// A cloud part's points as (cell key, point index), sorted: scratch of for_each_point_cell.
using PointKeys = std::vector<std::pair<std::uint64_t, std::uint32_t>>;

// The cells one cloud part's points (`indices` into world.points, all of that part) make on
// grid `g`: each cell holding at least part.min_points of them, and the cells below it down
// to the part's fill depth (in whole cells, rounded); calls emit(x, y, z0, z1, flattest,
// steepest) for the cells [z0, z1] of a column (point_slopes of the points in cell z1 and the
// cell under it), columns
// in (y, x) order. The points of a cell are taken in index order, so the dense and the
// tiled voxelisers fit the same numbers.
template <class Emit>
void for_each_point_cell(const World& world, const GridSpec& g, const PointPart& part,
                         std::span<const std::uint32_t> indices, PointKeys& keys, Emit&& emit) {
  const std::uint64_t nx = std::uint64_t(g.size_cells[0]), nz = std::uint64_t(g.size_cells[2]);
  keys.clear();
  for (const std::uint32_t i : indices) {
    const auto c = point_cell(g, world.points[i], part.height_tolerance_m);
    if (!c) continue;
    keys.emplace_back(
        (std::uint64_t((*c)[1]) * nx + std::uint64_t((*c)[0])) * nz + std::uint64_t((*c)[2]), i);
  }
  std::sort(keys.begin(), keys.end());
  const double depth_cells = part.fill_depth_m / g.resolution_m;
  const int fill = std::isfinite(depth_cells) && depth_cells < double(nz)
                       ? int(std::lround(depth_cells))
                       : int(nz);
  // A surface tilted across a column crosses cell faces: the plane is fitted to the points of
  // the cell and of the one under it, which hold the column's whole patch of surface.
  std::vector<std::uint8_t> use;
  std::size_t below = keys.size();  // where the previous cell's points start, if just under
  for (std::size_t a = 0; a < keys.size();) {
    std::size_t b = a + 1;
    while (b < keys.size() && keys[b].first == keys[a].first) ++b;
    const bool under =
        below < a && keys[below].first + 1 == keys[a].first && keys[a].first % nz != 0;
    if (b - a >= part.min_points) {
      const int z = int(keys[a].first % nz);
      const std::uint64_t col = keys[a].first / nz;
      const std::size_t from = under ? below : a;
      const auto [flattest, steepest] =
          point_slopes(world, g, keys.data() + from, b - from, part.height_tolerance_m, use);
      emit(int(col % nx), int(col / nx), std::max(0, z - fill), z, flattest, steepest);
    }
    below = a;
    a = b;
  }
}

// The points of `world` per tile of kTile x kTile columns of grid `g`, in index order (so by
// part): tile t's are index[start[t] .. start[t + 1]). Points off the grid are in none.
struct PointBins {
  std::vector<std::uint32_t> start, index;
  std::span<const std::uint32_t> of(std::size_t tile) const {
    if (start.empty()) return {};
    return {index.data() + start[tile], start[tile + 1] - start[tile]};
  }
};

constexpr int kTileSide = 64;  // kTile, declared before it

PointBins bin_points(const World& world, const GridSpec& g) {
  PointBins bins;
  if (world.points.empty()) return bins;
  const std::size_t tiles_x = std::size_t((g.size_cells[0] + kTileSide - 1) / kTileSide);
  const std::size_t tiles_y = std::size_t((g.size_cells[1] + kTileSide - 1) / kTileSide);
  std::vector<std::uint32_t> tile(world.points.size(), std::numeric_limits<std::uint32_t>::max());
  bins.start.assign(tiles_x * tiles_y + 1, 0);
  for (std::size_t i = 0; i < world.points.size(); ++i) {
    // By column only: a point above or below the grid is left out by for_each_point_cell.
    const auto c = point_column(g, world.points[i]);
    if (!c) continue;
    tile[i] = std::uint32_t(std::size_t((*c)[1] / kTileSide) * tiles_x +
                            std::size_t((*c)[0] / kTileSide));
    ++bins.start[tile[i] + 1];
  }
  for (std::size_t t = 1; t < bins.start.size(); ++t) bins.start[t] += bins.start[t - 1];
  bins.index.resize(bins.start.back());
  std::vector<std::uint32_t> at(bins.start.begin(), bins.start.end() - 1);
  for (std::size_t i = 0; i < world.points.size(); ++i) {
    if (tile[i] != std::numeric_limits<std::uint32_t>::max()) {
      bins.index[at[tile[i]]++] = std::uint32_t(i);
    }
  }
  return bins;
}

// The voxel-map blocks of `world` per tile, as PointBins: a block is in every tile it covers
// or comes within kRampWindow columns of (a tile's ramps look that far, past g's edge within
// the world's grid: ramp_columns).
PointBins bin_blocks(const World& world, const GridSpec& g) {
  PointBins bins;
  if (world.blocks.empty()) return bins;
  const std::size_t tiles_x = std::size_t((g.size_cells[0] + kTileSide - 1) / kTileSide);
  const std::size_t tiles_y = std::size_t((g.size_cells[1] + kTileSide - 1) / kTileSide);
  bins.start.assign(tiles_x * tiles_y + 1, 0);
  const Window seen = ramp_columns(world.grid, g);
  const auto for_tiles = [&](const VoxelBlock& b, auto&& f) {
    const auto c = block_cells_widened(g, b);
    if (!c) return;
    // Its columns that exist, then the tiles within kRampWindow of them.
    const int x0 = std::max((*c)[0], seen.x0), x1 = std::min((*c)[1], seen.x1);
    const int y0 = std::max((*c)[2], seen.y0), y1 = std::min((*c)[3], seen.y1);
    if (x1 <= x0 || y1 <= y0 || x1 + kRampWindow <= 0 || y1 + kRampWindow <= 0 ||
        x0 - kRampWindow >= g.size_cells[0] || y0 - kRampWindow >= g.size_cells[1]) {
      return;
    }
    const int tx0 = std::max(x0 - kRampWindow, 0) / kTileSide;
    const int tx1 = std::min(x1 - 1 + kRampWindow, g.size_cells[0] - 1) / kTileSide;
    const int ty0 = std::max(y0 - kRampWindow, 0) / kTileSide;
    const int ty1 = std::min(y1 - 1 + kRampWindow, g.size_cells[1] - 1) / kTileSide;
    for (int ty = ty0; ty <= ty1; ++ty) {
      for (int tx = tx0; tx <= tx1; ++tx) {
        f(std::size_t(ty) * tiles_x + std::size_t(tx));
      }
    }
  };
  for (const VoxelBlock& b : world.blocks)
    for_tiles(b, [&](std::size_t t) { ++bins.start[t + 1]; });
  for (std::size_t t = 1; t < bins.start.size(); ++t) bins.start[t] += bins.start[t - 1];
  bins.index.resize(bins.start.back());
  std::vector<std::uint32_t> at(bins.start.begin(), bins.start.end() - 1);
  for (std::size_t i = 0; i < world.blocks.size(); ++i) {
    for_tiles(world.blocks[i], [&](std::size_t t) { bins.index[at[t]++] = std::uint32_t(i); });
  }
  return bins;
}

// What a tile voxelises beside the triangles: the indices of its points and its blocks.
struct TileCells {
  std::span<const std::uint32_t> points, blocks;
};

// Calls f(part, its indices) for each cloud part with points among `indices` (index order).
template <class F>
void for_each_point_part(const World& world, std::span<const std::uint32_t> indices, F&& f) {
  auto next = indices.begin();
  for (const PointPart& part : world.point_parts) {
    const auto first = std::lower_bound(next, indices.end(), std::uint32_t(part.first_point));
    const auto last =
        std::lower_bound(first, indices.end(), std::uint32_t(part.first_point + part.point_count));
    if (first != last) f(part, std::span<const std::uint32_t>(first, last));
    next = last;
  }
}

void check_grid(const std::string& source, const GridSpec& g) {
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    throw InputError(source + ": map resolution " + std::to_string(g.resolution_m) +
                     " m must be > 0");
  }
  for (int k = 0; k < 3; ++k) {
    if (g.size_cells[k] < 1) {
      throw InputError(source + ": map size_cells must be >= 1 on every axis");
    }
  }
}

// A column mask must have its grid's columns (a caller's bug otherwise).
void check_mask(const ColumnMask* mask, const GridSpec& g, const char* who) {
  if (mask && (mask->nx != g.size_cells[0] || mask->ny != g.size_cells[1] ||
               mask->open.size() != std::size_t(mask->nx) * std::size_t(mask->ny))) {
    throw std::logic_error(std::string(who) + ": the column mask is not the grid's size");
  }
}

std::string gib(double bytes) {
  std::ostringstream os;
  os.precision(3);
  os << bytes / double(1ull << 30) << " GiB";
  return os.str();
}

// Cells [z0, z1) of one column, and the triangles touching the top cell (flattest_of and
// steepest_of over them; none: infinity and 0). A run's top cell is the top of every interval
// that touches it, so keeping each interval's top is enough to know every run's top.
struct Interval {
  std::uint32_t column;  // tile-local
  std::uint32_t z0, z1;
  float flattest, steepest;
  bool operator<(const Interval& o) const {
    return column != o.column ? column < o.column : z0 < o.z0;
  }
};

// Sorts a tile's intervals by column, then z0: counting sort over the tile's columns, then
// insertion sort within each, which holds a handful (std::sort of the tile took a tenth of
// voxelising terrain-1km). Intervals of one column with equal z0 may end in either order:
// the merge into runs does not depend on it.
void sort_by_column(std::vector<Interval>& cells, std::size_t columns) {
  std::vector<std::uint32_t> start(columns + 1, 0);
  for (const Interval& c : cells) ++start[c.column + 1];
  for (std::size_t k = 0; k < columns; ++k) start[k + 1] += start[k];
  std::vector<Interval> sorted(cells.size());
  {
    std::vector<std::uint32_t> at(start.begin(), start.end() - 1);
    for (const Interval& c : cells) sorted[at[c.column]++] = c;
  }
  for (std::size_t k = 0; k < columns; ++k) {
    const auto first = sorted.begin() + std::ptrdiff_t(start[k]);
    const auto last = sorted.begin() + std::ptrdiff_t(start[k + 1]);
    for (auto i = first; i != last; ++i) {
      const Interval v = *i;
      auto j = i;
      for (; j != first && v.z0 < (j - 1)->z0; --j) *j = *(j - 1);
      *j = v;
    }
  }
  cells.swap(sorted);
}

// --- Ramps in voxel maps ----------------------------------------------------------------
// A voxel map (an OctoMap) has flat cells only, so a ramp arrives as a staircase of one-cell
// rises, each of which the planner would count as a climb (the yard's 11 degree ramp: six).
// A plane fit alone cannot tell a quantised ramp from a one-cell kerb (both leave about 0.29
// cell of scatter); the number of levels can: a rise is a ramp's when the tops around it
// (kRampWindow columns each way, or the half of them on one side: ramp_slope) step by at most
// a cell between side neighbours, take three levels or more (a kerb takes two) and lie on one
// plane to within a quantised plane's scatter. The tops beside such a rise take the plane's slope,
// so the planner drives it as a slope, as on the mesh the map was made from. kRampWindow: 8 columns
// each way (two rises of a ramp down to 7 degrees).
constexpr double kRampMaxRms = 0.4;  // cells; a plane cut into cells leaves 0.29

// The runs of the voxel-map blocks over a window of columns of grid `g` (a tile and its halo):
// z [z0, z1) per column, merged where they touch; columns outside `seen` (ramp_columns) have
// none.
class BlockRuns {
 public:
  BlockRuns(const World& world, const GridSpec& g, const Window& win, const Window& seen,
            std::span<const std::uint32_t> blocks)
      : win_(win),
        seen_{std::max(win.x0, seen.x0), std::max(win.y0, seen.y0), std::min(win.x1, seen.x1),
              std::min(win.y1, seen.y1)},
        floor_(world.floor) {
    const std::size_t w = std::size_t(win.x1 - win.x0), h = std::size_t(win.y1 - win.y0);
    std::vector<Interval> cells;
    for (const std::uint32_t i : blocks) {
      const auto c = block_cells_widened(g, world.blocks[i]);
      if (!c) continue;
      for (int y = std::max((*c)[2], seen_.y0); y < std::min((*c)[3], seen_.y1); ++y) {
        for (int x = std::max((*c)[0], seen_.x0); x < std::min((*c)[1], seen_.x1); ++x) {
          cells.push_back({std::uint32_t(std::size_t(y - win.y0) * w + std::size_t(x - win.x0)),
                           std::uint32_t((*c)[4]), std::uint32_t((*c)[5]), 0.0f, 0.0f});
        }
      }
    }
    sort_by_column(cells, w * h);
    offsets_.assign(w * h + 1, 0);
    for (std::size_t i = 0; i < cells.size();) {
      const std::uint32_t col = cells[i].column;
      const std::uint32_t z0 = cells[i].z0;
      std::uint32_t z1 = cells[i].z1;
      std::size_t j = i + 1;
      for (; j < cells.size() && cells[j].column == col && cells[j].z0 <= z1; ++j) {
        z1 = std::max(z1, cells[j].z1);
      }
      runs_.push_back({int(z0), int(z1)});
      ++offsets_[col + 1];
      i = j;
    }
    for (std::size_t k = 0; k < w * h; ++k) offsets_[k + 1] += offsets_[k];
    // Most columns hold one surface: its height, looked up without a scan.
    top_.resize(w * h);
    for (std::size_t k = 0; k < w * h; ++k) {
      const std::uint32_t n = offsets_[k + 1] - offsets_[k];
      const bool on_floor = floor_ && (n == 0 || runs_[offsets_[k]][0] > 0);
      top_[k] = n == 0                ? (on_floor ? 0 : kNoTop)
                : n == 1 && !on_floor ? runs_[offsets_[k]][1]
                                      : kManyTops;
    }
  }

  /// The runs [z0, z1) of column (x, y) of the window.
  std::span<const std::array<int, 2>> column(int x, int y) const {
    const std::size_t k = index(x, y);
    return {runs_.data() + offsets_[k], offsets_[k + 1] - offsets_[k]};
  }

  /// The top of column (x, y) nearest z within kRampWindow cells (the floor's at 0, where no
  /// run stands on it), or nothing (none, or (x, y) outside the window or `seen`).
  std::optional<int> top_near(int x, int y, int z) const {
    if (x < seen_.x0 || y < seen_.y0 || x >= seen_.x1 || y >= seen_.y1) return std::nullopt;
    const std::size_t k = index(x, y);
    const int t = top_[k];
    if (t >= 0) return std::abs(t - z) <= kRampWindow ? std::optional<int>(t) : std::nullopt;
    if (t == kNoTop) return std::nullopt;
    const auto runs = column(x, y);
    std::optional<int> best;
    if (floor_ && z <= kRampWindow && (runs.empty() || runs.front()[0] > 0)) best = 0;
    for (const auto& r : runs) {
      if (std::abs(r[1] - z) <= kRampWindow &&
          (!best || std::abs(r[1] - z) < std::abs(*best - z))) {
        best = r[1];
      }
    }
    return best;
  }

 private:
  static constexpr int kNoTop = -1, kManyTops = -2;
  std::size_t index(int x, int y) const {
    return std::size_t(y - win_.y0) * std::size_t(win_.x1 - win_.x0) + std::size_t(x - win_.x0);
  }

  Window win_, seen_;  // seen_: the window's columns that exist
  bool floor_;         // World::floor: a surface at the grid's bottom under every column
  std::vector<std::uint32_t> offsets_;
  std::vector<std::array<int, 2>> runs_;
  std::vector<int> top_;  // per column: its one surface's height, or kNoTop / kManyTops
};

// The slope (radians) of the ramp whose one-cell rise the top z of column (x, y) stands
// beside, or 0: no rise there, or not a ramp's (see kRampWindow). Needs the columns
// kRampWindow around (x, y) in `runs`.
float ramp_slope(const BlockRuns& runs, int x, int y, int z) {
  constexpr int kR = kRampWindow, kSide = 2 * kR + 1;
  constexpr int kNone = std::numeric_limits<int>::min(), kUnread = kNone + 1;
  bool rise = false;
  for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    const auto t = runs.top_near(x + dx, y + dy, z);
    rise = rise || (t && std::abs(*t - z) == 1);
  }
  if (!rise) return 0.0f;
  std::array<int, kSide * kSide> dz;
  dz.fill(kUnread);
  const auto at = [&](int i, int j) {  // window coordinates [0, kSide)
    int& v = dz[std::size_t(j * kSide + i)];
    if (v == kUnread) {
      const auto t = runs.top_near(x + i - kR, y + j - kR, z);
      v = t ? *t - z : kNone;
    }
    return v;
  };
  // A step of more than a cell between side neighbours: a kerb, a wall or rubble, not a
  // ramp. Beside the column itself it is an edge (a mesh's side face makes that cell steep
  // too); rough ground shows one there, so that is looked at first.
  const auto step_right = [&](int i, int j) {
    const int v = at(i, j), w = i + 1 < kSide ? at(i + 1, j) : kNone;
    return v != kNone && w != kNone && std::abs(w - v) > 1;
  };
  const auto step_up = [&](int i, int j) {
    const int v = at(i, j), w = j + 1 < kSide ? at(i, j + 1) : kNone;
    return v != kNone && w != kNone && std::abs(w - v) > 1;
  };
  for (int j = kR - 1; j <= kR + 1; ++j) {
    for (int i = kR - 1; i <= kR + 1; ++i) {
      if ((i <= kR && step_right(i, j)) || (j <= kR && step_up(i, j))) return 0.0f;
    }
  }
  // The plane through the whole window, or else through the half (then the quarter) of it on
  // one side of the column: at a ramp's foot or brow (a kink) or near its side (a drop) the
  // whole fits no plane, the part beyond does. Each region must hold no step, three levels or more,
  // tops in at least half its columns, and a plane to within kRampMaxRms.
  struct Region {
    int i0, i1, j0, j1;  // window columns [i0, i1) x [j0, j1)
  };
  constexpr Region kRegions[] = {
      {0, kSide, 0, kSide},                            // the whole
      {kR, kSide, 0, kSide},  {0, kR + 1, 0, kSide},   // halves
      {0, kSide, kR, kSide},  {0, kSide, 0, kR + 1},   //
      {kR, kSide, kR, kSide}, {0, kR + 1, kR, kSide},  // quarters (a foot's corner)
      {kR, kSide, 0, kR + 1}, {0, kR + 1, 0, kR + 1}};
  for (const Region& r : kRegions) {
    int n = 0, lo = 0, hi = 0;
    bool stepped = false;
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double tt = 0.0;
    for (int j = r.j0; j < r.j1 && !stepped; ++j) {
      for (int i = r.i0; i < r.i1; ++i) {
        if ((i + 1 < r.i1 && step_right(i, j)) || (j + 1 < r.j1 && step_up(i, j))) {
          stepped = true;
          break;
        }
        const int v = at(i, j);
        if (v == kNone) continue;
        ++n;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        const Eigen::Vector3d p(i - kR, j - kR, 1.0);
        a += p * p.transpose();
        b += p * double(v);
        tt += double(v) * double(v);
      }
    }
    // A kerb (two levels), or too little ground.
    if (stepped || hi - lo < 2 || 2 * n < (r.i1 - r.i0) * (r.j1 - r.j0)) continue;
    const Eigen::Vector3d plane = a.ldlt().solve(b);
    // The least-squares residual: sum v^2 - plane . b.
    if (!(tt - plane.dot(b) <= kRampMaxRms * kRampMaxRms * n)) continue;
    return float(std::atan(std::hypot(plane[0], plane[1])));
  }
  return 0.0f;
}

// Calls f(x, y, z0, z1, slope) for each block run of the columns of `win` (z1 its top; slope
// ramp_slope's, 0 for flat), from `runs` (which holds kRampWindow columns around `win`).
template <class F>
void for_each_block_run(const BlockRuns& runs, const Window& win, F&& f) {
  for (int y = win.y0; y < win.y1; ++y) {
    for (int x = win.x0; x < win.x1; ++x) {
      for (const auto& r : runs.column(x, y)) f(x, y, r[0], r[1], ramp_slope(runs, x, y, r[1]));
    }
  }
}

// The reference: every cell a bit of a dense grid.
class DenseVoxelizer {
 public:
  DenseVoxelizer(const World& world, VoxelizedWorld& out)
      : world_(world), spec_(world.grid), out_(out) {}

  void run() {
    const Window all{0, 0, spec_.size_cells[0], spec_.size_cells[1]};
    const std::uint64_t nx = std::uint64_t(spec_.size_cells[0]);
    const std::uint64_t ny = std::uint64_t(spec_.size_cells[1]);
    std::vector<Crossing> crossings;
    for (const MeshPart& part : world_.parts) {
      crossings.clear();
      const std::uint32_t end = part.first_triangle + part.triangle_count;
      for (std::uint32_t t = part.first_triangle; t < end; ++t) {
        const auto& tri = world_.mesh.triangles[t];
        const Vec3 a = to_grid(spec_, world_.mesh.vertices[tri[0]]);
        const Vec3 b = to_grid(spec_, world_.mesh.vertices[tri[1]]);
        const Vec3 c = to_grid(spec_, world_.mesh.vertices[tri[2]]);
        for_each_surface_cell(spec_, all, a, b, c, [&](int x, int y, int z, float tilt) {
          out_.occupancy.set({x, y, z});
          out_.slopes.push_back({std::uint64_t(x) + nx * (std::uint64_t(y) + ny * std::uint64_t(z)),
                                 flattest_of(tilt), steepest_of(tilt)});
        });
        if (part.solid) {
          for_each_crossing(spec_, all, a, b, c, [&](int x, int y, double z) {
            crossings.push_back({std::uint64_t(x) + nx * std::uint64_t(y), z});
          });
        }
      }
      if (part.solid) {
        fill_from_crossings(crossings, spec_.size_cells[2], [&](std::uint64_t col, int z0, int z1) {
          const auto x = std::int32_t(col % nx), y = std::int32_t(col / nx);
          for (int z = z0; z <= z1; ++z) out_.occupancy.set({x, y, z});
        });
      }
    }
    for (const HeightField& f : world_.fields) {
      crossings.clear();
      f.for_each_triangle(
          0, f.nx, 0, f.ny, [&](const Vec3& p, const Vec3& q, const Vec3& r, float tilt) {
            const Vec3 a = field_to_grid(spec_, p), b = field_to_grid(spec_, q),
                       c = field_to_grid(spec_, r);
            for_each_surface_cell(spec_, all, a, b, c, [&](int x, int y, int z, float) {
              out_.occupancy.set({x, y, z});
              out_.slopes.push_back(
                  {std::uint64_t(x) + nx * (std::uint64_t(y) + ny * std::uint64_t(z)),
                   flattest_of(tilt), steepest_of(tilt)});
            });
            for_each_crossing(spec_, all, a, b, c, [&](int x, int y, double z) {
              crossings.push_back({std::uint64_t(x) + nx * std::uint64_t(y), z});
            });
          });
      fill_from_crossings(crossings, spec_.size_cells[2], [&](std::uint64_t col, int z0, int z1) {
        const auto x = std::int32_t(col % nx), y = std::int32_t(col / nx);
        for (int z = z0; z <= z1; ++z) out_.occupancy.set({x, y, z});
      });
    }
    std::vector<std::uint32_t> all_points(world_.points.size());
    for (std::size_t i = 0; i < all_points.size(); ++i) all_points[i] = std::uint32_t(i);
    PointKeys keys;
    for_each_point_part(world_, all_points, [&](const PointPart& part, auto indices) {
      for_each_point_cell(world_, spec_, part, indices, keys,
                          [&](int x, int y, int z0, int z1, float flattest, float steepest) {
                            for (int z = z0; z <= z1; ++z) out_.occupancy.set({x, y, z});
                            out_.slopes.push_back({std::uint64_t(x) + nx * (std::uint64_t(y) +
                                                                            ny * std::uint64_t(z1)),
                                                   flattest, steepest});
                          });
    });
    std::vector<std::uint32_t> all_blocks(world_.blocks.size());
    for (std::size_t i = 0; i < all_blocks.size(); ++i) all_blocks[i] = std::uint32_t(i);
    if (!all_blocks.empty()) {  // else a whole-grid array for nothing
      for_each_block_run(
          BlockRuns(world_, spec_, all, ramp_columns(world_.grid, spec_), all_blocks), all,
          [&](int x, int y, int z0, int z1, float slope) {
            for (int z = z0; z < z1; ++z) out_.occupancy.set({x, y, z});
            if (slope > 0.0f) {
              out_.slopes.push_back(
                  {std::uint64_t(x) + nx * (std::uint64_t(y) + ny * std::uint64_t(z1 - 1)), slope,
                   slope});
            }
          });
    }
    finish_slopes();
  }

 private:
  // One entry per cell: its flattest up-facing and its steepest triangle. Cells that are
  // flat both ways are the default and not stored.
  void finish_slopes() {
    auto& s = out_.slopes;
    std::sort(s.begin(), s.end(),
              [](const CellSlope& l, const CellSlope& r) { return l.cell < r.cell; });
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size();) {
      CellSlope c = s[i];
      std::size_t j = i + 1;
      for (; j < s.size() && s[j].cell == c.cell; ++j) {
        c.slope_rad = std::min(c.slope_rad, s[j].slope_rad);
        c.steepest_rad = std::max(c.steepest_rad, s[j].steepest_rad);
      }
      if (!std::isfinite(c.slope_rad)) c.slope_rad = 0.0f;  // no up-facing triangle
      if (c.slope_rad >= kFlatRad || c.steepest_rad >= kFlatRad) s[n++] = c;
      i = j;
    }
    s.resize(n);
    s.shrink_to_fit();
  }

  const World& world_;
  const GridSpec& spec_;
  VoxelizedWorld& out_;
};

// Sparse: one tile of kTile x kTile columns at a time, its cells as z intervals per column,
// merged into runs. Tiles are independent, so they run in parallel and are joined in order.
constexpr int kTile = kTileSide;

struct TileRuns {
  std::vector<std::uint32_t> counts;  // runs per column, tile-local row-major
  std::vector<ColumnRun> runs;        // in that column order
};

// Triangles in grid units with the columns their bounding box reaches (clipped).
struct GridTriangle {
  Vec3 a, b, c;
  int x0, y0, x1, y1;  // columns [x0, x1] x [y0, y1]; x0 > x1 when off the grid
};

// The world's triangles in grid units of `g`, with the columns they reach (clipped).
std::vector<GridTriangle> grid_triangles(const World& world, const GridSpec& g) {
  const int nx = g.size_cells[0], ny = g.size_cells[1], nz = g.size_cells[2];
  std::vector<GridTriangle> tris(world.mesh.triangles.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const auto& tri = world.mesh.triangles[i];
    GridTriangle& t = tris[i];
    t.a = to_grid(g, world.mesh.vertices[tri[0]]);
    t.b = to_grid(g, world.mesh.vertices[tri[1]]);
    t.c = to_grid(g, world.mesh.vertices[tri[2]]);
    const Vec3 lo = t.a.cwiseMin(t.b).cwiseMin(t.c), hi = t.a.cwiseMax(t.b).cwiseMax(t.c);
    t.x0 = std::max(0, cell_floor(lo.x(), nx));
    t.x1 = std::min(nx - 1, cell_floor(hi.x(), nx));
    t.y0 = std::max(0, cell_floor(lo.y(), ny));
    t.y1 = std::min(ny - 1, cell_floor(hi.y(), ny));
    if (!(cell_floor(hi.z(), nz) >= 0 && cell_floor(lo.z(), nz) < nz)) t.x0 = nx;  // off the grid
  }
  return tris;
}

// A closed column: occupied bottom to top, with a wall's steep top, so nothing stands in it.
ColumnRun closed_run(int nz) { return {0, std::uint16_t(nz), 0, 9000}; }

// Replaces the runs of the tile's closed columns by one closed run each.
void close_columns(TileRuns& t, const ColumnMask& mask, const Window& win, int nz) {
  const int w = win.x1 - win.x0;
  TileRuns out;
  out.counts.assign(t.counts.size(), 0);
  out.runs.reserve(t.runs.size());
  std::size_t next = 0;
  for (int y = win.y0; y < win.y1; ++y) {
    for (int x = win.x0; x < win.x1; ++x) {
      const std::size_t col = std::size_t((y - win.y0) * w + (x - win.x0));
      if (mask.is_open(x, y)) {
        out.runs.insert(out.runs.end(), t.runs.begin() + std::ptrdiff_t(next),
                        t.runs.begin() + std::ptrdiff_t(next + t.counts[col]));
        out.counts[col] = t.counts[col];
      } else {
        out.runs.push_back(closed_run(nz));
        out.counts[col] = 1;
      }
      next += t.counts[col];
    }
  }
  t = std::move(out);
}

TileRuns voxelize_tile(const World& world, const GridSpec& spec,
                       const std::vector<GridTriangle>& tris,
                       std::span<const std::uint32_t> candidates, const Window& win,
                       const ColumnMask* mask, const TileCells& given, bool meshes = true) {
  const int w = win.x1 - win.x0;
  const std::size_t tile_columns = std::size_t(w) * std::size_t(win.y1 - win.y0);
  if (mask) {
    // A tile with no open column is all closed: nothing to voxelise.
    bool any_open = false;
    for (int y = win.y0; y < win.y1 && !any_open; ++y) {
      for (int x = win.x0; x < win.x1 && !any_open; ++x) any_open = mask->is_open(x, y);
    }
    if (!any_open) {
      return {std::vector<std::uint32_t>(tile_columns, 1),
              std::vector<ColumnRun>(tile_columns, closed_run(spec.size_cells[2]))};
    }
  }
  const auto local = [&](int x, int y) { return std::uint32_t((y - win.y0) * w + (x - win.x0)); };
  constexpr float kNone = std::numeric_limits<float>::infinity();
  std::vector<Interval> cells;
  std::vector<Crossing> crossings;
  // A triangle (grid units): the cells it touches, and its crossings of the columns' centre
  // lines when its part is solid.
  // `slope` (>= 0) stands for the triangle's tilt where the slope comes from elsewhere (a
  // height field's).
  const auto triangle = [&](const Vec3& a, const Vec3& b, const Vec3& c, bool solid,
                            float slope = -1.0f) {
    for_each_surface_cell(spec, win, a, b, c, [&](int x, int y, int z, float tilt) {
      if (slope >= 0.0f) tilt = slope;
      const std::uint32_t col = local(x, y);
      // Consecutive cells of one column make one interval; its top is the newest cell.
      if (!cells.empty() && cells.back().column == col && cells.back().z1 == std::uint32_t(z)) {
        Interval& i = cells.back();
        ++i.z1;
        i.flattest = flattest_of(tilt);
        i.steepest = steepest_of(tilt);
      } else {
        cells.push_back(
            {col, std::uint32_t(z), std::uint32_t(z) + 1, flattest_of(tilt), steepest_of(tilt)});
      }
    });
    if (solid) {
      for_each_crossing(spec, win, a, b, c, [&](int x, int y, double z) {
        crossings.push_back({local(x, y), z});
      });
    }
  };
  const auto fill = [&] {
    fill_from_crossings(crossings, spec.size_cells[2], [&](std::uint64_t col, int z0, int z1) {
      cells.push_back({std::uint32_t(col), std::uint32_t(z0), std::uint32_t(z1) + 1, kNone, 0.0f});
    });
  };
  auto next = candidates.begin();
  for (const MeshPart& part : world.parts) {
    if (!meshes) break;
    const std::uint32_t end = part.first_triangle + part.triangle_count;
    next = std::lower_bound(next, candidates.end(), part.first_triangle);
    crossings.clear();
    for (; next != candidates.end() && *next < end; ++next) {
      const GridTriangle& t = tris[*next];
      if (t.x1 < win.x0 || t.x0 >= win.x1 || t.y1 < win.y0 || t.y0 >= win.y1) continue;
      triangle(t.a, t.b, t.c, part.solid);
    }
    if (part.solid) fill();
  }
  // Height fields: the triangles over the tile (and a column around it), made here, solid
  // below: memory per tile, never per field.
  for (const HeightField& f : world.fields) {
    if (!meshes) break;
    crossings.clear();
    const double r = spec.resolution_m;
    const auto q =
        f.quads_over(spec.origin_m.x() + r * (win.x0 - 1), spec.origin_m.x() + r * (win.x1 + 1),
                     spec.origin_m.y() + r * (win.y0 - 1), spec.origin_m.y() + r * (win.y1 + 1));
    f.for_each_triangle(q[0], q[1], q[2], q[3],
                        [&](const Vec3& a, const Vec3& b, const Vec3& c, float slope) {
                          triangle(field_to_grid(spec, a), field_to_grid(spec, b),
                                   field_to_grid(spec, c), true, slope);
                        });
    fill();
  }
  // Cloud points: their cells, filled below, sloped as the plane through each cell's points.
  PointKeys keys;
  for_each_point_part(world, given.points, [&](const PointPart& part, auto indices) {
    for_each_point_cell(world, spec, part, indices, keys,
                        [&](int x, int y, int z0, int z1, float flattest, float steepest) {
                          cells.push_back({local(x, y), std::uint32_t(z0), std::uint32_t(z1) + 1,
                                           flattest, steepest});
                        });
  });
  // Voxel-map blocks: the cells they cover, flat (a block's top is a face on the lattice) but
  // where a ramp's staircase is read (ramp_slope).
  if (!given.blocks.empty()) {
    const Window halo{win.x0 - kRampWindow, win.y0 - kRampWindow, win.x1 + kRampWindow,
                      win.y1 + kRampWindow};
    for_each_block_run(BlockRuns(world, spec, halo, ramp_columns(world.grid, spec), given.blocks),
                       win, [&](int x, int y, int z0, int z1, float slope) {
                         cells.push_back({local(x, y), std::uint32_t(z0), std::uint32_t(z1),
                                          slope > 0.0f ? slope : kNone, slope});
                       });
  }
  sort_by_column(cells, tile_columns);
  TileRuns out;
  out.counts.assign(tile_columns, 0);
  for (std::size_t i = 0; i < cells.size();) {
    // Overlapping or touching intervals of one column make one run; the flattest up-facing
    // and the steepest triangle touching its top cell come from the intervals ending there.
    const std::uint32_t col = cells[i].column;
    std::uint32_t z0 = cells[i].z0, z1 = cells[i].z1;
    float flattest = cells[i].flattest, steepest = cells[i].steepest;
    std::size_t j = i + 1;
    for (; j < cells.size() && cells[j].column == col && cells[j].z0 <= z1; ++j) {
      const Interval& c = cells[j];
      if (c.z1 > z1) {
        z1 = c.z1;
        flattest = c.flattest;
        steepest = c.steepest;
      } else if (c.z1 == z1) {
        flattest = std::min(flattest, c.flattest);
        steepest = std::max(steepest, c.steepest);
      }
    }
    out.runs.push_back({std::uint16_t(z0), std::uint16_t(z1),
                        std::isfinite(flattest) ? slope_cdeg(flattest) : std::uint16_t(0),
                        slope_cdeg(steepest)});
    ++out.counts[col];
    i = j;
  }
  if (mask) close_columns(out, *mask, win, spec.size_cells[2]);
  return out;
}

}  // namespace

std::uint64_t open_capsules(ColumnMask& mask, const GridSpec& grid, std::span<const Vec3> pts,
                            double reach, bool open) {
  const double res = grid.resolution_m;
  std::uint64_t opened = 0;
  const auto capsule = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d lo = a.cwiseMin(b).array() - reach, hi = a.cwiseMax(b).array() + reach;
    const Eigen::Vector2d o = grid.origin_m.head<2>();
    const std::int32_t x0 = std::max(0, std::int32_t(std::floor((lo.x() - o.x()) / res)));
    const std::int32_t y0 = std::max(0, std::int32_t(std::floor((lo.y() - o.y()) / res)));
    const std::int32_t x1 = std::min(mask.nx - 1, std::int32_t(std::floor((hi.x() - o.x()) / res)));
    const std::int32_t y1 = std::min(mask.ny - 1, std::int32_t(std::floor((hi.y() - o.y()) / res)));
    const Eigen::Vector2d d = b - a;
    const double dd = d.squaredNorm();
    for (std::int32_t y = y0; y <= y1; ++y) {
      for (std::int32_t x = x0; x <= x1; ++x) {
        if (mask.is_open(x, y) == open) continue;
        const Eigen::Vector2d c = o + res * Eigen::Vector2d(x + 0.5, y + 0.5);
        const double t = dd > 0.0 ? std::clamp((c - a).dot(d) / dd, 0.0, 1.0) : 0.0;
        if ((c - (a + t * d)).norm() <= reach) {
          mask.open[std::size_t(y) * std::size_t(mask.nx) + std::size_t(x)] = open ? 1 : 0;
          ++opened;
        }
      }
    }
  };
  if (pts.size() == 1) capsule(pts[0].head<2>(), pts[0].head<2>());
  for (std::size_t i = 1; i < pts.size(); ++i) capsule(pts[i - 1].head<2>(), pts[i].head<2>());
  return opened;
}

std::uint16_t slope_cdeg(float slope_rad) {
  if (!(slope_rad >= kFlatRad)) return 0;  // flat, as the dense voxeliser drops it
  return std::uint16_t(std::lround(double(slope_rad) * 18000.0 / 3.14159265358979));
}

VoxelizedWorld voxelize(const World& world, const VoxelizeOptions& options) {
  check_grid(world.source, world.grid);
  const GridSpec& g = world.grid;
  const std::uint64_t bytes = ((std::uint64_t(g.size_cells[0]) + 63) / 64) * 8u *
                              std::uint64_t(g.size_cells[1]) * std::uint64_t(g.size_cells[2]);
  if (bytes > options.max_dense_bytes) {
    std::ostringstream os;
    os << world.source << ": map of " << g.size_cells[0] << " x " << g.size_cells[1] << " x "
       << g.size_cells[2] << " cells needs " << gib(double(bytes))
       << " as a dense grid; the limit is " << gib(double(options.max_dense_bytes))
       << " (use a coarser resolution)";
    throw InputError(os.str());
  }
  VoxelizedWorld out{VoxelGrid(g), {}};
  DenseVoxelizer(world, out).run();
  return out;
}

ColumnOccupancy voxelize_columns(const World& world, const VoxelizeOptions& options) {
  return voxelize_columns(world, world.grid, nullptr, options);
}

ColumnOccupancy voxelize_columns(const World& world, const GridSpec& g, const ColumnMask* mask,
                                 const VoxelizeOptions& options) {
  check_grid(world.source, g);
  check_mask(mask, g, "voxelize_columns");
  const int nx = g.size_cells[0], ny = g.size_cells[1], nz = g.size_cells[2];
  const std::uint64_t columns = std::uint64_t(nx) * std::uint64_t(ny);
  const auto too_large = [&](double bytes) {
    std::ostringstream os;
    os << world.source << ": map of " << nx << " x " << ny << " x " << nz
       << " cells needs more than " << gib(bytes) << " as column runs; the limit is "
       << gib(double(options.max_sparse_bytes)) << " (use a coarser resolution)";
    return InputError(os.str());
  };
  if (nz > 65535) {
    throw InputError(world.source + ": map of " + std::to_string(nz) +
                     " cells high is taller than 65535 cells; use a coarser resolution");
  }
  const std::uint64_t offset_bytes = (columns + 1) * sizeof(std::uint32_t);
  if (offset_bytes > options.max_sparse_bytes) throw too_large(double(offset_bytes));

  const std::vector<GridTriangle> tris =
      options.meshes ? grid_triangles(world, g) : std::vector<GridTriangle>();
  // Triangles per band of kTile rows, in index order (so by part).
  const int bands = (ny + kTile - 1) / kTile, tiles_x = (nx + kTile - 1) / kTile;
  std::vector<std::vector<std::uint32_t>> band_tris(static_cast<std::size_t>(bands));
  const PointBins point_bins = bin_points(world, g);
  const PointBins block_bins = bin_blocks(world, g);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const GridTriangle& t = tris[i];
    if (t.x0 > t.x1 || t.y0 > t.y1) continue;
    for (int b = t.y0 / kTile; b <= t.y1 / kTile; ++b) {
      band_tris[std::size_t(b)].push_back(std::uint32_t(i));
    }
  }

  std::vector<std::uint32_t> offsets;
  offsets.reserve(columns + 1);
  offsets.push_back(0);
  // Each band's runs in a vector of its exact size, joined once at the end: one copy of the
  // runs, where a growing vector copied them at every doubling and again to shrink.
  std::vector<std::vector<ColumnRun>> band_runs(static_cast<std::size_t>(bands));
  std::uint64_t total = 0;  // runs so far
  const int threads = resolve_threads(options.threads);
  ProgressStage progress(options.progress, "voxelise", std::uint64_t(ny), "rows");
  std::vector<TileRuns> band(static_cast<std::size_t>(tiles_x));
  for (int b = 0; b < bands; ++b) {
    const int y0 = b * kTile, y1 = std::min(ny, y0 + kTile);
    parallel_for(std::size_t(tiles_x), threads, [&](std::size_t tx) {
      const int x0 = int(tx) * kTile;
      band[tx] = voxelize_tile(world, g, tris, band_tris[std::size_t(b)],
                               {x0, y0, std::min(nx, x0 + kTile), y1}, mask,
                               {point_bins.of(std::size_t(b) * std::size_t(tiles_x) + tx),
                                block_bins.of(std::size_t(b) * std::size_t(tiles_x) + tx)},
                               options.meshes);
    });
    band_tris[std::size_t(b)] = {};
    std::vector<ColumnRun>& runs = band_runs[std::size_t(b)];
    std::size_t band_size = 0;
    for (const TileRuns& t : band) band_size += t.runs.size();
    runs.reserve(band_size);
    // Rows of the band in order, each across its tiles; a tile's row of columns is one
    // contiguous block of its runs.
    std::vector<std::size_t> next(band.size(), 0);
    for (int y = y0; y < y1; ++y) {
      for (std::size_t tx = 0; tx < band.size(); ++tx) {
        const int w = std::min(nx, int(tx + 1) * kTile) - int(tx) * kTile;
        const TileRuns& t = band[tx];
        const std::uint32_t* counts = t.counts.data() + std::size_t((y - y0) * w);
        std::uint64_t end = total + runs.size();
        for (int x = 0; x < w; ++x) {
          end += counts[x];
          if (end > std::numeric_limits<std::uint32_t>::max() - 1u) {
            throw too_large(double(end) * sizeof(ColumnRun));
          }
          offsets.push_back(std::uint32_t(end));
        }
        const std::size_t n = std::size_t(end - total) - runs.size();
        runs.insert(runs.end(), t.runs.begin() + std::ptrdiff_t(next[tx]),
                    t.runs.begin() + std::ptrdiff_t(next[tx] + n));
        next[tx] += n;
      }
    }
    total += runs.size();
    if (double(total) * sizeof(ColumnRun) + double(offset_bytes) >
        double(options.max_sparse_bytes)) {
      throw too_large(double(total) * sizeof(ColumnRun) + double(offset_bytes));
    }
    progress.advance(std::uint64_t(y1 - y0));
  }
  band = {};
  std::vector<ColumnRun> runs;
  runs.reserve(std::size_t(total));
  for (auto& r : band_runs) {
    runs.insert(runs.end(), r.begin(), r.end());
    r = {};
  }
  return ColumnOccupancy(g, std::move(offsets), std::move(runs));
}

// --- Tiled, cached voxelisation -------------------------------------------------------------

static_assert(TiledVoxelizer::kTileColumns == kTile);

struct TiledVoxelizer::Impl {
  // A voxelised tile: its runs, and where each column's start (tile-local row-major).
  struct Tile {
    Window win;
    std::vector<std::uint32_t> start;  // columns + 1
    std::vector<ColumnRun> runs;
    std::size_t bytes() const {
      return start.size() * sizeof(std::uint32_t) + runs.size() * sizeof(ColumnRun) + 64;
    }
  };
  using TilePtr = std::shared_ptr<const Tile>;

  const World& world;
  VoxelizeOptions options;
  std::size_t max_bytes;
  std::vector<GridTriangle> tris;
  std::int32_t tiles_x = 0, tiles_y = 0;
  // Triangles per tile, in index order: tile t's are bins[bin_start[t] .. bin_start[t + 1]).
  std::vector<std::uint32_t> bin_start, bins;
  PointBins point_bins;  // the cloud points per tile
  PointBins block_bins;  // the voxel-map blocks per tile
  // The cache, least recently used at the front of `order`.
  std::list<std::uint64_t> order;
  std::unordered_map<std::uint64_t, std::pair<TilePtr, std::list<std::uint64_t>::iterator>> cache;
  std::size_t bytes = 0;
  std::uint64_t voxelized = 0, reused = 0;

  Impl(const World& w, const VoxelizeOptions& o, std::size_t max)
      : world(w), options(o), max_bytes(max) {
    const GridSpec& g = world.grid;
    check_grid(world.source, g);
    if (g.size_cells[2] > 65535) {
      throw InputError(world.source + ": map of " + std::to_string(g.size_cells[2]) +
                       " cells high is taller than 65535 cells; use a coarser resolution");
    }
    if (options.meshes) tris = grid_triangles(world, g);
    tiles_x = (g.size_cells[0] + kTile - 1) / kTile;
    tiles_y = (g.size_cells[1] + kTile - 1) / kTile;
    bin_start.assign(std::size_t(tiles_x) * std::size_t(tiles_y) + 1, 0);
    const auto for_tiles = [&](const GridTriangle& t, auto&& f) {
      if (t.x0 > t.x1 || t.y0 > t.y1) return;
      for (int ty = t.y0 / kTile; ty <= t.y1 / kTile; ++ty) {
        for (int tx = t.x0 / kTile; tx <= t.x1 / kTile; ++tx) {
          f(std::size_t(ty) * std::size_t(tiles_x) + std::size_t(tx));
        }
      }
    };
    for (const GridTriangle& t : tris) for_tiles(t, [&](std::size_t k) { ++bin_start[k + 1]; });
    for (std::size_t k = 1; k < bin_start.size(); ++k) bin_start[k] += bin_start[k - 1];
    bins.resize(bin_start.back());
    std::vector<std::uint32_t> at(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t i = 0; i < tris.size(); ++i) {
      for_tiles(tris[i], [&](std::size_t k) { bins[at[k]++] = std::uint32_t(i); });
    }
    point_bins = bin_points(world, g);
    block_bins = bin_blocks(world, g);
  }

  Window tile_window(std::size_t k) const {
    const int tx = int(k % std::size_t(tiles_x)), ty = int(k / std::size_t(tiles_x));
    const auto& n = world.grid.size_cells;
    return {tx * kTile, ty * kTile, std::min(n[0], (tx + 1) * kTile),
            std::min(n[1], (ty + 1) * kTile)};
  }

  TilePtr build(std::size_t k) const {
    auto tile = std::make_shared<Tile>();
    tile->win = tile_window(k);
    const std::span<const std::uint32_t> candidates(bins.data() + bin_start[k],
                                                    bin_start[k + 1] - bin_start[k]);
    TileRuns runs = voxelize_tile(world, world.grid, tris, candidates, tile->win, nullptr,
                                  {point_bins.of(k), block_bins.of(k)}, options.meshes);
    tile->start.assign(runs.counts.size() + 1, 0);
    for (std::size_t c = 0; c < runs.counts.size(); ++c) {
      tile->start[c + 1] = tile->start[c] + runs.counts[c];
    }
    tile->runs = std::move(runs.runs);
    return tile;
  }

  void touch(std::uint64_t k) {
    auto& entry = cache.at(k);
    order.splice(order.end(), order, entry.second);
  }

  void insert(std::uint64_t k, TilePtr tile) {
    bytes += tile->bytes();
    order.push_back(k);
    cache.emplace(k, std::make_pair(std::move(tile), std::prev(order.end())));
  }

  // Evicts least recently used tiles down to the bound (the ones in use are shared).
  void trim() {
    while (bytes > max_bytes && !order.empty()) {
      const auto it = cache.find(order.front());
      bytes -= it->second.first->bytes();
      cache.erase(it);
      order.pop_front();
    }
  }
};

TiledVoxelizer::TiledVoxelizer(const World& world, const VoxelizeOptions& options,
                               std::size_t max_cache_bytes)
    : impl_(std::make_unique<Impl>(world, options, max_cache_bytes)) {}
TiledVoxelizer::~TiledVoxelizer() = default;

std::uint64_t TiledVoxelizer::tiles_voxelized() const { return impl_->voxelized; }
std::uint64_t TiledVoxelizer::tiles_reused() const { return impl_->reused; }
std::size_t TiledVoxelizer::cache_bytes() const { return impl_->bytes; }

ColumnOccupancy TiledVoxelizer::voxelize(const GridSpec& window, const ColumnMask* mask) {
  Impl& m = *impl_;
  const GridSpec& g = m.world.grid;
  const std::int32_t nx = window.size_cells[0], ny = window.size_cells[1];
  const std::int32_t nz = g.size_cells[2];
  std::int32_t o[2] = {0, 0};
  bool ok = window.resolution_m == g.resolution_m && window.size_cells[2] == nz &&
            window.origin_m.z() == g.origin_m.z() && nx >= 1 && ny >= 1;
  for (int a = 0; a < 2 && ok; ++a) {
    const double at = (window.origin_m[a] - g.origin_m[a]) / g.resolution_m;
    o[a] = std::int32_t(std::lround(at));
    ok = std::abs(at - o[a]) < 1e-6 && o[a] >= 0 &&
         o[a] + window.size_cells[std::size_t(a)] <= g.size_cells[std::size_t(a)];
  }
  if (!ok) throw std::logic_error("TiledVoxelizer: the window is not a crop of the world's grid");
  check_mask(mask, window, "TiledVoxelizer");
  const int tx0 = o[0] / kTile, ty0 = o[1] / kTile;
  const int tx1 = (o[0] + nx - 1) / kTile, ty1 = (o[1] + ny - 1) / kTile;
  const int wtx = tx1 - tx0 + 1;
  // The window's tiles: from the cache, voxelised (in parallel) or, with no open column, none.
  std::vector<Impl::TilePtr> tiles(std::size_t(wtx) * std::size_t(ty1 - ty0 + 1));
  std::vector<std::size_t> missing;  // indices into `tiles`
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const std::size_t slot = std::size_t(ty - ty0) * std::size_t(wtx) + std::size_t(tx - tx0);
      const std::uint64_t k = std::uint64_t(ty) * std::uint64_t(m.tiles_x) + std::uint64_t(tx);
      if (mask) {
        const Window w = m.tile_window(k);
        bool any_open = false;
        for (int y = std::max(w.y0, o[1]); y < std::min(w.y1, o[1] + ny) && !any_open; ++y) {
          for (int x = std::max(w.x0, o[0]); x < std::min(w.x1, o[0] + nx) && !any_open; ++x) {
            any_open = mask->is_open(x - o[0], y - o[1]);
          }
        }
        if (!any_open) continue;
      }
      if (const auto it = m.cache.find(k); it != m.cache.end()) {
        tiles[slot] = it->second.first;
        m.touch(k);
        ++m.reused;
      } else {
        missing.push_back(slot);
      }
    }
  }
  parallel_for(missing.size(), resolve_threads(m.options.threads), [&](std::size_t i) {
    const std::size_t slot = missing[i];
    const int tx = tx0 + int(slot % std::size_t(wtx)), ty = ty0 + int(slot / std::size_t(wtx));
    tiles[slot] = m.build(std::size_t(ty) * std::size_t(m.tiles_x) + std::size_t(tx));
  });
  for (const std::size_t slot : missing) {
    const int tx = tx0 + int(slot % std::size_t(wtx)), ty = ty0 + int(slot / std::size_t(wtx));
    m.insert(std::uint64_t(ty) * std::uint64_t(m.tiles_x) + std::uint64_t(tx), tiles[slot]);
    ++m.voxelized;
  }
  // Row by row across the tiles; closed columns (and tiles) a closed run each.
  std::vector<std::uint32_t> offsets{0};
  offsets.reserve(std::size_t(nx) * std::size_t(ny) + 1);
  std::vector<ColumnRun> runs;
  const ColumnRun closed = closed_run(nz);
  for (std::int32_t y = 0; y < ny; ++y) {
    const int gy = o[1] + y;
    for (std::int32_t x = 0; x < nx; ++x) {
      const int gx = o[0] + x;
      const std::size_t slot =
          std::size_t(gy / kTile - ty0) * std::size_t(wtx) + std::size_t(gx / kTile - tx0);
      const Impl::Tile* t = tiles[slot].get();
      if (!t || (mask && !mask->is_open(x, y))) {
        runs.push_back(closed);
      } else {
        const std::size_t c = std::size_t(gy - t->win.y0) * std::size_t(t->win.x1 - t->win.x0) +
                              std::size_t(gx - t->win.x0);
        runs.insert(runs.end(), t->runs.begin() + std::ptrdiff_t(t->start[c]),
                    t->runs.begin() + std::ptrdiff_t(t->start[c + 1]));
      }
      if (runs.size() > std::numeric_limits<std::uint32_t>::max() - 1u) {
        throw InputError(m.world.source + ": a window of " + std::to_string(nx) + " x " +
                         std::to_string(ny) + " columns has more than 2^32 runs");
      }
      offsets.push_back(std::uint32_t(runs.size()));
    }
  }
  tiles.clear();
  m.trim();
  GridSpec spec = window;
  return ColumnOccupancy(spec, std::move(offsets), std::move(runs));
}

ColumnOccupancy to_columns(const VoxelizedWorld& voxels) {
  const VoxelGrid& grid = voxels.occupancy;
  const std::int32_t nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  if (nz > 65535) {
    throw InputError("map of " + std::to_string(nz) +
                     " cells high is taller than 65535 cells; use a coarser resolution");
  }
  const std::size_t columns = std::size_t(nx) * std::size_t(ny);
  const std::int32_t wpr = grid.words_per_row();
  // Scan layers bottom-up; only cells whose state differs from the layer below open or close
  // a run, so the work is proportional to the number of transitions, not cells.
  struct Event {
    std::uint32_t column;
    std::uint16_t z_begin, z_end;
  };
  std::vector<Event> events;
  std::vector<std::uint16_t> open_since(columns, 0);
  std::vector<std::uint64_t> prev(std::size_t(wpr) * std::size_t(ny), 0);
  for (std::int32_t z = 0; z <= nz; ++z) {
    for (std::int32_t y = 0; y < ny; ++y) {
      const std::uint64_t* row = z < nz ? grid.row(y, z) : nullptr;
      for (std::int32_t w = 0; w < wpr; ++w) {
        const std::uint64_t cur = row ? row[w] : 0;
        std::uint64_t& before = prev[std::size_t(y) * std::size_t(wpr) + std::size_t(w)];
        std::uint64_t changed = cur ^ before;
        while (changed) {
          const int b = std::countr_zero(changed);
          changed &= changed - 1;
          const std::uint32_t x = std::uint32_t(w * 64 + b);
          const std::size_t c = std::size_t(y) * std::size_t(nx) + x;
          if ((cur >> b) & 1u) {
            open_since[c] = std::uint16_t(z);
          } else {
            events.push_back({std::uint32_t(c), open_since[c], std::uint16_t(z)});
          }
        }
        before = cur;
      }
    }
  }
  // Events are in z order; a stable counting sort by column keeps each column ascending.
  std::vector<std::uint32_t> offsets(columns + 1, 0);
  for (const Event& e : events) ++offsets[e.column + 1];
  for (std::size_t c = 0; c < columns; ++c) offsets[c + 1] += offsets[c];
  std::vector<ColumnRun> runs(events.size());
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (const Event& e : events) runs[fill[e.column]++] = {e.z_begin, e.z_end, 0};
  // Slopes of run tops, from the voxeliser's sorted sparse list.
  const auto& slopes = voxels.slopes;
  if (!slopes.empty()) {
    for (std::size_t c = 0; c < columns; ++c) {
      for (std::uint32_t i = offsets[c]; i < offsets[c + 1]; ++i) {
        const std::uint64_t cell = c + columns * std::uint64_t(runs[i].z_end - 1);
        auto it = std::lower_bound(slopes.begin(), slopes.end(), cell,
                                   [](const CellSlope& s, std::uint64_t v) { return s.cell < v; });
        if (it != slopes.end() && it->cell == cell) {
          runs[i].top_slope_cdeg = slope_cdeg(it->slope_rad);
          runs[i].top_steepest_cdeg = slope_cdeg(it->steepest_rad);
        }
      }
    }
  }
  return ColumnOccupancy(grid.spec(), std::move(offsets), std::move(runs));
}

}  // namespace groundstar::worlds
