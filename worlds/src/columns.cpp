#include "groundstar/worlds/columns.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "groundstar/common/contracts.hpp"
#include "groundstar/worlds/voxel_grid.hpp"

namespace groundstar::worlds {

ColumnOccupancy::ColumnOccupancy(const GridSpec& spec, std::vector<std::uint32_t> offsets,
                                 std::vector<ColumnRun> runs)
    : spec_(spec), offsets_(std::move(offsets)), runs_(std::move(runs)) {
  const std::size_t columns = std::size_t(std::max(nx(), 0)) * std::size_t(std::max(ny(), 0));
  GS_CHECK(offsets_.size() == columns + 1, "offsets.size() = " + std::to_string(offsets_.size()) +
                                               ", nx * ny + 1 = " + std::to_string(columns + 1));
  GS_CHECK(offsets_.front() == 0 && offsets_.back() == runs_.size(),
           "offsets[0] = " + std::to_string(offsets_.front()) + ", offsets.back() = " +
               std::to_string(offsets_.back()) + ", runs = " + std::to_string(runs_.size()));
#ifndef NDEBUG
  // Every run: a pass over the whole map, so only where contracts are asserted (the sanitizer
  // build runs every test so); a Release build trusts its builders.
  for (std::size_t c = 0; c < columns; ++c) {
    GS_CHECK(offsets_[c] <= offsets_[c + 1], "offsets[" + std::to_string(c) +
                                                 "] = " + std::to_string(offsets_[c]) +
                                                 " > offsets[" + std::to_string(c + 1) + "]");
    std::int32_t above = -1;  // the last run's end: runs sorted, disjoint, not touching
    for (std::uint32_t i = offsets_[c]; i < offsets_[c + 1]; ++i) {
      const ColumnRun& r = runs_[i];
      GS_CHECK(r.z_begin > above && r.z_begin < r.z_end && r.z_end <= nz(),
               "column " + std::to_string(c) + " run [" + std::to_string(r.z_begin) + ", " +
                   std::to_string(r.z_end) + ") after one ending at " + std::to_string(above) +
                   ", nz = " + std::to_string(nz()));
      above = r.z_end;
    }
  }
#endif
}

std::uint64_t ColumnOccupancy::count_occupied() const {
  std::uint64_t n = 0;
  for (const ColumnRun& r : runs_) n += std::uint64_t(r.z_end - r.z_begin);
  return n;
}

bool operator==(const ColumnOccupancy& a, const ColumnOccupancy& b) {
  return a.spec_.size_cells == b.spec_.size_cells && a.spec_.origin_m == b.spec_.origin_m &&
         a.spec_.resolution_m == b.spec_.resolution_m && a.offsets_ == b.offsets_ &&
         a.runs_ == b.runs_;
}

VoxelGrid to_dense(const ColumnOccupancy& columns) {
  VoxelGrid g(columns.spec());
  for (std::int32_t y = 0; y < columns.ny(); ++y) {
    for (std::int32_t x = 0; x < columns.nx(); ++x) {
      const std::uint64_t bit = std::uint64_t{1} << (x & 63);
      for (const ColumnRun& r : columns.column(x, y)) {
        for (std::int32_t z = r.z_begin; z < r.z_end; ++z) g.row(y, z)[x >> 6] |= bit;
      }
    }
  }
  return g;
}

}  // namespace groundstar::worlds

namespace groundstar::worlds {

CellSurface::CellSurface(const GridSpec& grid) : grid_(grid) {}

void CellSurface::add(const ColumnOccupancy& columns, const std::vector<std::uint8_t>& open,
                      const ColumnWindow& own) {
  const std::int32_t nx = columns.nx(), ny = columns.ny(), nz = columns.nz();
  const GridSpec& g = columns.spec();
  const double res = grid_.resolution_m;
  const double fx = (g.origin_m.x() - grid_.origin_m.x()) / res;
  const double fy = (g.origin_m.y() - grid_.origin_m.y()) / res;
  const auto at_x = std::int64_t(std::llround(fx)), at_y = std::int64_t(std::llround(fy));
  GS_CHECK(g.resolution_m == res && g.origin_m.z() == grid_.origin_m.z() &&
               nz == grid_.size_cells[2] && std::abs(fx - double(at_x)) < 1e-6 &&
               std::abs(fy - double(at_y)) < 1e-6 && at_x >= 0 && at_y >= 0 &&
               at_x + nx <= grid_.size_cells[0] && at_y + ny <= grid_.size_cells[1],
           "a piece of " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
               std::to_string(nz) + " cells not on the surface's grid");
  GS_CHECK(own.x0 >= 0 && own.y0 >= 0 && own.x1 <= nx && own.y1 <= ny,
           "own columns outside the piece");
  GS_CHECK(open.empty() || open.size() == std::size_t(nx) * std::size_t(ny),
           std::to_string(open.size()) + " open flags for " + std::to_string(nx) + " x " +
               std::to_string(ny) + " columns");
  const auto is_open = [&](std::int32_t x, std::int32_t y) {
    return x >= 0 && y >= 0 && x < nx && y < ny &&
           (open.empty() || open[std::size_t(y) * std::size_t(nx) + std::size_t(x)] != 0);
  };
  const auto mine = [&](std::int32_t x, std::int32_t y) {
    return x >= own.x0 && y >= own.y0 && x < own.x1 && y < own.y1 && is_open(x, y);
  };
  // Faces as four corners on the surface's lattice, counter-clockwise seen from outside.
  const auto key = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return lattice_key(x + at_x, y + at_y, z);
  };
  std::vector<std::array<std::uint64_t, 4>>& quads = quads_;
  struct Side {
    int dx, dy;
  };
  constexpr Side kSides[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  // A side face of column (plane, along) (x-facing) or (along, plane) (y-facing), cells [lo, hi).
  struct SideFace {
    int side;
    std::int32_t plane, along;
    std::int64_t lo, hi;
  };
  std::vector<SideFace> sides;
  // Tops (and undersides) at one height merge greedily into rectangles: a wheel on a flat
  // patch of 1 cm cells touches two triangles, not hundreds (Bullet's contact cost grows
  // with the triangles under a wheel). Corners stay on the lattice, so merged faces meet
  // their neighbours exactly.
  const ColumnRun* const first_run = columns.column(0, 0).data();
  std::vector<std::uint8_t> done(columns.run_count(), 0);  // bit 0: top merged, bit 1: underside
  const auto face_at = [&](std::int32_t x, std::int32_t y, std::int64_t z,
                           std::uint8_t which) -> std::uint8_t* {
    if (!mine(x, y)) return nullptr;  // a face merges over this piece's own columns only
    for (const ColumnRun& r : columns.column(x, y)) {
      if ((which == 1 ? r.z_end : r.z_begin) == z) {
        std::uint8_t* d = &done[std::size_t(&r - first_run)];
        return (*d & which) ? nullptr : d;
      }
    }
    return nullptr;
  };
  const auto merge = [&](std::int32_t x0, std::int32_t y0, std::int64_t z, std::uint8_t which) {
    std::int32_t x1 = x0 + 1, y1 = y0 + 1;
    while (face_at(x1, y0, z, which)) ++x1;
    for (;; ++y1) {
      std::int32_t x = x0;
      while (x < x1 && face_at(x, y1, z, which)) ++x;
      if (x < x1) break;
    }
    for (std::int32_t y = y0; y < y1; ++y) {
      for (std::int32_t x = x0; x < x1; ++x) *face_at(x, y, z, which) |= which;
    }
    if (which == 1) {
      quads.push_back({key(x0, y0, z), key(x1, y0, z), key(x1, y1, z), key(x0, y1, z)});
    } else {
      quads.push_back({key(x0, y0, z), key(x0, y1, z), key(x1, y1, z), key(x1, y0, z)});
    }
  };
  for (std::int32_t y = own.y0; y < own.y1; ++y) {
    for (std::int32_t x = own.x0; x < own.x1; ++x) {
      if (!is_open(x, y)) continue;
      for (const ColumnRun& r : columns.column(x, y)) {
        const std::int64_t t = r.z_end, b = r.z_begin;
        if (face_at(x, y, t, 1)) merge(x, y, t, 1);
        if (b > 0 && face_at(x, y, b, 2)) merge(x, y, b, 2);
        for (const Side& s : kSides) {
          const std::int32_t ox = x + s.dx, oy = y + s.dy;
          const std::span<const ColumnRun> other =
              is_open(ox, oy) ? columns.column(ox, oy) : std::span<const ColumnRun>();
          // [b, t) less the neighbour's runs: the open stretches of this side.
          std::int64_t from = b;
          const auto face = [&](std::int64_t lo, std::int64_t hi) {
            if (lo >= hi) return;
            const int side = int(&s - kSides);
            sides.push_back(s.dx != 0 ? SideFace{side, x, y, lo, hi}
                                      : SideFace{side, y, x, lo, hi});
          };
          for (const ColumnRun& o : other) {
            if (o.z_end <= from) continue;
            if (o.z_begin >= t) break;
            face(from, std::min<std::int64_t>(o.z_begin, t));
            from = std::max<std::int64_t>(from, o.z_end);
          }
          face(from, t);
        }
      }
    }
  }
  // Side faces of one side and plane with the same heights, next to one another, merge into
  // one (a step's riser is one face, its edge one line with the top's).
  std::sort(sides.begin(), sides.end(), [](const SideFace& l, const SideFace& r) {
    return std::tie(l.side, l.plane, l.lo, l.hi, l.along) <
           std::tie(r.side, r.plane, r.lo, r.hi, r.along);
  });
  for (std::size_t i = 0; i < sides.size();) {
    const SideFace& f = sides[i];
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].side == f.side && sides[j].plane == f.plane &&
           sides[j].lo == f.lo && sides[j].hi == f.hi &&
           sides[j].along == f.along + std::int32_t(j - i)) {
      ++j;
    }
    const std::int64_t a0 = f.along, a1 = f.along + std::int64_t(j - i), lo = f.lo, hi = f.hi;
    const std::int64_t p = f.plane;
    switch (f.side) {
      case 0:  // +x
        quads.push_back(
            {key(p + 1, a0, lo), key(p + 1, a1, lo), key(p + 1, a1, hi), key(p + 1, a0, hi)});
        break;
      case 1:  // -x
        quads.push_back({key(p, a1, lo), key(p, a0, lo), key(p, a0, hi), key(p, a1, hi)});
        break;
      case 2:  // +y
        quads.push_back(
            {key(a1, p + 1, lo), key(a0, p + 1, lo), key(a0, p + 1, hi), key(a1, p + 1, hi)});
        break;
      default:  // -y
        quads.push_back({key(a0, p, lo), key(a1, p, lo), key(a1, p, hi), key(a0, p, hi)});
        break;
    }
    i = j;
  }
}

std::uint64_t CellSurface::lattice_key(std::int64_t x, std::int64_t y, std::int64_t z) const {
  return (std::uint64_t(x) * std::uint64_t(grid_.size_cells[1] + 1) + std::uint64_t(y)) *
             std::uint64_t(grid_.size_cells[2] + 1) +
         std::uint64_t(z);
}

TriangleMesh CellSurface::mesh() const {
  const std::int64_t nx = grid_.size_cells[0], ny = grid_.size_cells[1], nz = grid_.size_cells[2];
  const std::vector<std::array<std::uint64_t, 4>>& quads = quads_;
  const auto key = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return lattice_key(x, y, z);
  };
  std::vector<std::uint64_t> corners;
  corners.reserve(quads.size() * 4);
  for (const auto& q : quads) corners.insert(corners.end(), q.begin(), q.end());
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  using Lattice = std::array<std::int64_t, 3>;
  const auto decode = [&](std::uint64_t k) -> Lattice {
    const std::uint64_t z = k % std::uint64_t(nz + 1), xy = k / std::uint64_t(nz + 1);
    return {std::int64_t(xy / std::uint64_t(ny + 1)), std::int64_t(xy % std::uint64_t(ny + 1)),
            std::int64_t(z)};
  };
  TriangleMesh mesh;
  const GridSpec& g = grid_;
  mesh.vertices.reserve(corners.size());
  for (const std::uint64_t k : corners) {
    const Lattice c = decode(k);
    mesh.vertices.push_back(g.origin_m +
                            g.resolution_m * Vec3(double(c[0]), double(c[1]), double(c[2])));
  }
  const auto index = [&](std::uint64_t k) {
    return std::uint32_t(std::lower_bound(corners.begin(), corners.end(), k) - corners.begin());
  };
  // A merged face's edge may pass corners of its neighbours (a T-junction: a long riser beside
  // tops merged differently). Bullet's internal-edge info only knows edges two triangles
  // share, and a wheel rolling over an unshared seam catches on it (measured: the yard's kerb
  // as an OctoMap failed so, and climbed on unmerged cells). So each edge is split at every
  // corner on it, and a face with such corners becomes a fan around its centre. Per axis, the
  // corners sorted by the other two coordinates, then this one: an edge's corners are a range.
  const std::array<std::int64_t, 3> extent = {nx + 1, ny + 1, nz + 1};
  std::array<std::vector<std::uint64_t>, 3> on_line;
  const auto line_key = [&](int axis, const Lattice& c) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    return (std::uint64_t(c[a]) * std::uint64_t(extent[b]) + std::uint64_t(c[b])) *
               std::uint64_t(extent[axis]) +
           std::uint64_t(c[axis]);
  };
  for (int axis = 0; axis < 3; ++axis) {
    on_line[axis].reserve(corners.size());
    for (const std::uint64_t k : corners) on_line[axis].push_back(line_key(axis, decode(k)));
    std::sort(on_line[axis].begin(), on_line[axis].end());
  }
  mesh.triangles.reserve(quads.size() * 2);
  std::vector<std::uint32_t> ring;
  for (const auto& q : quads) {
    ring.clear();
    for (int e = 0; e < 4; ++e) {
      const Lattice p = decode(q[e]), r = decode(q[(e + 1) % 4]);
      ring.push_back(index(q[e]));
      const int axis = p[0] != r[0] ? 0 : p[1] != r[1] ? 1 : 2;
      const std::int64_t from = std::min(p[axis], r[axis]), to = std::max(p[axis], r[axis]);
      Lattice c = p;
      c[axis] = from + 1;
      const auto lo =
          std::lower_bound(on_line[axis].begin(), on_line[axis].end(), line_key(axis, c));
      c[axis] = to;
      const auto hi = std::lower_bound(lo, on_line[axis].end(), line_key(axis, c));
      const std::size_t first = ring.size();
      for (auto it = lo; it != hi; ++it) {
        c[axis] = std::int64_t(*it % std::uint64_t(extent[axis]));
        ring.push_back(index(key(c[0], c[1], c[2])));
      }
      if (r[axis] < p[axis]) std::reverse(ring.begin() + std::ptrdiff_t(first), ring.end());
    }
    if (ring.size() == 4) {
      mesh.triangles.push_back({ring[0], ring[1], ring[2]});
      mesh.triangles.push_back({ring[0], ring[2], ring[3]});
      continue;
    }
    const auto centre = std::uint32_t(mesh.vertices.size());
    mesh.vertices.push_back(0.5 * (mesh.vertices[index(q[0])] + mesh.vertices[index(q[2])]));
    for (std::size_t i = 0; i < ring.size(); ++i) {
      mesh.triangles.push_back({centre, ring[i], ring[(i + 1) % ring.size()]});
    }
  }
  return mesh;
}

TriangleMesh surface_mesh(const ColumnOccupancy& columns, const std::vector<std::uint8_t>& open) {
  CellSurface surface(columns.spec());
  surface.add(columns, open, {0, 0, columns.nx(), columns.ny()});
  return surface.mesh();
}

}  // namespace groundstar::worlds
