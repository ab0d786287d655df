#pragma once
// Sparse occupancy: for every (x, y) column of the grid, its occupied cells as sorted runs.
// Memory grows with the number of surfaces a column crosses, not with its height, so a
// kilometre of terrain at 0.25 m (4000 x 4000 x 800 cells, 1.6 GB as dense bits) takes
// about 200 MB. This is the map the planner works on; the dense VoxelGrid is the reference.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "groundstar/common/contracts.hpp"
#include "groundstar/worlds/grid_spec.hpp"
#include "groundstar/worlds/mesh.hpp"

namespace groundstar::worlds {

/// Occupied cells [z_begin, z_end) of one column; the cell z_end (if inside the grid) is free.
struct ColumnRun {
  std::uint16_t z_begin = 0;
  std::uint16_t z_end = 0;
  /// Slope of the flattest up-facing triangle touching the run's top cell, 0.01 degree; 0 when
  /// none does (a flat top, e.g. a box).
  std::uint16_t top_slope_cdeg = 0;
  /// Slope of the steepest triangle touching the top cell (down-facing: 9000); a wall's edge
  /// is steep, the step a ramp makes in the grid is not.
  std::uint16_t top_steepest_cdeg = 0;
  friend bool operator==(const ColumnRun&, const ColumnRun&) = default;
};

/// Runs per column, columns in row-major order (x fastest). Immutable once built.
class ColumnOccupancy {
 public:
  ColumnOccupancy() = default;
  /// Preconditions: offsets.size() == nx * ny + 1, offsets[0] == 0, non-decreasing, the last
  /// equal to runs.size(); each column's runs sorted, disjoint, not touching, within [0, nz).
  /// At most 2^32 - 1 runs in all (the builders refuse more).
  ColumnOccupancy(const GridSpec& spec, std::vector<std::uint32_t> offsets,
                  std::vector<ColumnRun> runs);

  const GridSpec& spec() const { return spec_; }
  std::int32_t nx() const { return spec_.size_cells[0]; }
  std::int32_t ny() const { return spec_.size_cells[1]; }
  std::int32_t nz() const { return spec_.size_cells[2]; }

  /// Precondition: 0 <= x < nx, 0 <= y < ny.
  std::span<const ColumnRun> column(std::int32_t x, std::int32_t y) const {
    GS_ASSERT(x >= 0 && y >= 0 && x < nx() && y < ny(),
              "column (" + std::to_string(x) + ", " + std::to_string(y) + ") of " +
                  std::to_string(nx()) + " x " + std::to_string(ny()));
    const std::size_t c = std::size_t(y) * std::size_t(nx()) + std::size_t(x);
    return {runs_.data() + offsets_[c], runs_.data() + offsets_[c + 1]};
  }
  /// Precondition: spec().contains(c).
  bool occupied(const CellIndex& c) const {
    GS_ASSERT(spec_.contains(c), "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                     ", " + std::to_string(c.z) + ")");
    for (const ColumnRun& r : column(c.x, c.y)) {
      if (c.z < r.z_begin) return false;
      if (c.z < r.z_end) return true;
    }
    return false;
  }

  std::size_t run_count() const { return runs_.size(); }
  std::uint64_t count_occupied() const;
  std::size_t memory_bytes() const {
    return offsets_.size() * sizeof(std::uint32_t) + runs_.size() * sizeof(ColumnRun);
  }
  /// Same grid and the same runs.
  friend bool operator==(const ColumnOccupancy& a, const ColumnOccupancy& b);

 private:
  GridSpec spec_;
  std::vector<std::uint32_t> offsets_;  // nx * ny + 1
  std::vector<ColumnRun> runs_;
};

class VoxelGrid;

/// The dense grid of the same cells. Costs a bit per cell: for small maps only.
[[nodiscard]] VoxelGrid to_dense(const ColumnOccupancy& columns);

/// The boundary of the occupied cells as triangles (metres, outward normals): each run's top,
/// its underside when it floats above the map's bottom, and its sides where the neighbouring
/// column (or the edge of the grid) leaves them open. Flat faces merge into rectangles and
/// strips; corners are welded on the cell lattice and every edge is split at the corners on
/// it, so each edge is shared by two triangles (none passes a neighbour's corner: Bullet's
/// internal-edge info then covers every seam). Physics drives on it where a world has no
/// triangles of its own (point clouds, voxel maps). `open` (may be empty: every column) says
/// which columns (x + nx * y) take part; the others count as empty.
[[nodiscard]] TriangleMesh surface_mesh(const ColumnOccupancy& columns,
                                        const std::vector<std::uint8_t>& open = {});

/// Columns [x0, x1) x [y0, y1) of a grid.
struct ColumnWindow {
  std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// surface_mesh() of a map given in pieces (the tiles of a corridor along a route), so memory
/// follows the pieces and the faces, never the map's area: faces merge within a piece, and
/// corners weld and edges split across pieces as within one.
class CellSurface {
 public:
  /// `grid`: the lattice every piece lies on.
  explicit CellSurface(const GridSpec& grid);
  /// Adds the faces of the columns `own` (piece-local) of `piece`, a crop of the grid in x and
  /// y (same resolution and z, origin on the lattice) whose `open` columns (may be empty:
  /// all) take part. Columns of the piece outside `own` decide where `own`'s sides are open
  /// but draw nothing: a piece one column wider than what it owns meets its neighbours' faces.
  void add(const ColumnOccupancy& piece, const std::vector<std::uint8_t>& open,
           const ColumnWindow& own);
  /// The surface of everything added, as surface_mesh() describes.
  [[nodiscard]] TriangleMesh mesh() const;

 private:
  std::uint64_t lattice_key(std::int64_t x, std::int64_t y, std::int64_t z) const;

  GridSpec grid_;
  std::vector<std::array<std::uint64_t, 4>> quads_;  // corners on the lattice, outward order
};

/// A slope in radians as ColumnRun stores it: 0.01 degree, and 0 below 1e-4 rad (flat).
[[nodiscard]] std::uint16_t slope_cdeg(float slope_rad);

}  // namespace groundstar::worlds
