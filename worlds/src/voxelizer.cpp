#include "groundstar/worlds/voxelizer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "groundstar/common/error.hpp"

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

struct Crossing {
  std::uint64_t column;  // x + nx * y
  double z;              // in cells, relative to the grid origin
  bool operator<(const Crossing& o) const {
    return column != o.column ? column < o.column : z < o.z;
  }
};

// Top-left rule for a counter-clockwise triangle (y up): a point exactly on an edge belongs
// to the triangle only for left edges (going down) and top edges (horizontal, going left),
// so two triangles sharing an edge never both count a column centre on it.
bool edge_includes(double w, double dx, double dy) {
  if (w > 0.0) return true;
  if (w < 0.0) return false;
  return dy < 0.0 || (dy == 0.0 && dx < 0.0);
}

class Voxelizer {
 public:
  Voxelizer(const World& world, VoxelizedWorld& out)
      : world_(world), spec_(world.grid), out_(out) {}

  void run() {
    for (const MeshPart& part : world_.parts) {
      crossings_.clear();
      const std::uint32_t end = part.first_triangle + part.triangle_count;
      for (std::uint32_t t = part.first_triangle; t < end; ++t) {
        const auto& tri = world_.mesh.triangles[t];
        const Vec3 a = to_grid(world_.mesh.vertices[tri[0]]);
        const Vec3 b = to_grid(world_.mesh.vertices[tri[1]]);
        const Vec3 c = to_grid(world_.mesh.vertices[tri[2]]);
        mark_surface(a, b, c);
        if (part.solid) collect_crossings(a, b, c);
      }
      if (part.solid) fill_from_crossings();
    }
    finish_slopes();
  }

 private:
  Vec3 to_grid(const Vec3& p) const { return (p - spec_.origin_m) / spec_.resolution_m; }

  void mark_surface(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    int i0[3], i1[3];
    for (int k = 0; k < 3; ++k) {
      i0[k] = std::max(0, cell_floor(lo[k], spec_.size_cells[k]));
      i1[k] = std::min(spec_.size_cells[k] - 1, cell_floor(hi[k], spec_.size_cells[k]));
      if (i0[k] > i1[k]) return;
    }
    const Vec3 normal = (b - a).cross(c - a);
    const double nn = normal.norm();
    if (nn == 0.0) return;  // degenerate: no area, no surface
    // Up-facing triangles carry a slope the planner can test against the vehicle.
    const bool up_facing = normal.z() > 1e-9 * nn;
    const float slope =
        up_facing ? static_cast<float>(std::acos(std::min(1.0, normal.z() / nn))) : 0.0f;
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
    for (int y = i0[1]; y <= i1[1]; ++y) {
      for (int x = i0[0]; x <= i1[0]; ++x) {
        int z0 = i0[2], z1 = i1[2];
        // The plane's height at the column's centre; it moves by `reach` within the square.
        const double zc = a.z() + dzdx * (x + 0.5 - a.x()) + dzdy * (y + 0.5 - a.y());
        if (use_plane && std::isfinite(zc)) {
          z0 = std::max(z0, static_cast<int>(std::floor(std::max(zc - reach, double(z0)))));
          z1 = std::min(z1, static_cast<int>(std::floor(std::min(zc + reach, double(z1)))));
        }
        for (int z = z0; z <= z1; ++z) {
          const Vec3 center(x + 0.5, y + 0.5, z + 0.5);
          if (!triangle_box_overlap(center, half, a, b, c)) continue;
          out_.occupancy.set({x, y, z});
          if (up_facing) {
            const std::uint64_t cell =
                std::uint64_t(x) +
                std::uint64_t(spec_.size_cells[0]) *
                    (std::uint64_t(y) + std::uint64_t(spec_.size_cells[1]) * std::uint64_t(z));
            out_.slopes.push_back({cell, slope});
          }
        }
      }
    }
  }

  void collect_crossings(Vec3 a, Vec3 b, Vec3 c) {
    double area2 = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0.0) return;  // vertical: no column crosses its interior
    if (area2 < 0.0) {
      std::swap(b, c);
      area2 = -area2;
    }
    const double xmin = std::min({a.x(), b.x(), c.x()}), xmax = std::max({a.x(), b.x(), c.x()});
    const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
    // Column centres x + 0.5 within [xmin, xmax].
    const int nx = spec_.size_cells[0], ny = spec_.size_cells[1];
    const int x0 = std::max(0, cell_ceil(xmin - 0.5, nx));
    const int x1 = std::min(nx - 1, cell_floor(xmax - 0.5, nx));
    const int y0 = std::max(0, cell_ceil(ymin - 0.5, ny));
    const int y1 = std::min(ny - 1, cell_floor(ymax - 0.5, ny));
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
          w[e] = dx * (py - p.y()) - dy * (px - p.x());
          inside = edge_includes(w[e], dx, dy);
        }
        if (!inside) continue;
        // Barycentric weights: w[e] is opposite the vertex after the edge's end.
        const double z = (w[1] * a.z() + w[2] * b.z() + w[0] * c.z()) / area2;
        crossings_.push_back(
            {std::uint64_t(x) + std::uint64_t(spec_.size_cells[0]) * std::uint64_t(y), z});
      }
    }
  }

  void fill_from_crossings() {
    std::sort(crossings_.begin(), crossings_.end());
    const std::int32_t nx = spec_.size_cells[0], nz = spec_.size_cells[2];
    std::size_t i = 0;
    while (i < crossings_.size()) {
      std::size_t j = i;
      while (j < crossings_.size() && crossings_[j].column == crossings_[i].column) ++j;
      const auto x = static_cast<std::int32_t>(crossings_[i].column % std::uint64_t(nx));
      const auto y = static_cast<std::int32_t>(crossings_[i].column / std::uint64_t(nx));
      // Pair crossings from the top; an odd one left over means solid down to the bottom.
      std::size_t k = j;
      while (k > i) {
        const double top = crossings_[k - 1].z;
        const double bottom = (k - 1 > i) ? crossings_[k - 2].z : -1e300;
        fill_column(x, y, bottom, top, nz);
        k = (k - 1 > i) ? k - 2 : i;
      }
      i = j;
    }
  }

  // Cells whose centre lies in (bottom, top).
  void fill_column(std::int32_t x, std::int32_t y, double bottom, double top, std::int32_t nz) {
    const double lo = std::max(bottom, -1.0);
    const int z0 = std::max(0, cell_floor(lo + 0.5, nz));
    const int z1 = std::min(nz - 1, cell_ceil(top - 0.5, nz) - 1);
    for (int z = z0; z <= z1; ++z) {
      if (z + 0.5 > bottom && z + 0.5 < top) out_.occupancy.set({x, y, z});
    }
  }

  void finish_slopes() {
    auto& s = out_.slopes;
    std::sort(s.begin(), s.end(), [](const CellSlope& l, const CellSlope& r) {
      return l.cell != r.cell ? l.cell < r.cell : l.slope_rad < r.slope_rad;
    });
    s.erase(std::unique(s.begin(), s.end(),
                        [](const CellSlope& l, const CellSlope& r) { return l.cell == r.cell; }),
            s.end());
    // Flat cells are the default; only sloped ones need storing.
    s.erase(
        std::remove_if(s.begin(), s.end(), [](const CellSlope& c) { return c.slope_rad < 1e-4f; }),
        s.end());
    s.shrink_to_fit();
  }

  const World& world_;
  const GridSpec& spec_;
  VoxelizedWorld& out_;
  std::vector<Crossing> crossings_;
};

}  // namespace

VoxelizedWorld voxelize(const World& world, const VoxelizeOptions& options) {
  const GridSpec& g = world.grid;
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    throw InputError(world.source + ": map resolution " + std::to_string(g.resolution_m) +
                     " m must be > 0");
  }
  for (int k = 0; k < 3; ++k) {
    if (g.size_cells[k] < 1) {
      throw InputError(world.source + ": map size_cells must be >= 1 on every axis");
    }
  }
  const std::uint64_t bytes = ((std::uint64_t(g.size_cells[0]) + 63) / 64) * 8u *
                              std::uint64_t(g.size_cells[1]) * std::uint64_t(g.size_cells[2]);
  if (bytes > options.max_dense_bytes) {
    std::ostringstream os;
    os << world.source << ": map of " << g.size_cells[0] << " x " << g.size_cells[1] << " x "
       << g.size_cells[2] << " cells needs " << double(bytes) / double(1ull << 30)
       << " GiB as a dense grid; the limit is "
       << double(options.max_dense_bytes) / double(1ull << 30) << " GiB (use a coarser resolution)";
    throw InputError(os.str());
  }
  VoxelizedWorld out{VoxelGrid(g), {}};
  Voxelizer(world, out).run();
  return out;
}

}  // namespace groundstar::worlds
