#pragma once
// Triangle meshes -> occupancy. Conservative surface cells plus solid filling.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/voxel_grid.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar {
class Progress;
}

namespace groundstar::worlds {

/// The triangles touching a cell: the slope of the flattest up-facing one (0 when none is, e.g.
/// a face on a grid plane), and of the steepest one (down-facing counts as vertical), which
/// tells a wall's top edge from a voxelised ramp.
struct CellSlope {
  std::uint64_t cell = 0;  // x + nx * (y + ny * z)
  float slope_rad = 0.0f;
  float steepest_rad = 0.0f;
};

struct VoxelizedWorld {
  VoxelGrid occupancy;
  std::vector<CellSlope> slopes;  // sorted by cell, one entry per cell that is not flat
};

struct VoxelizeOptions {
  /// voxelize(): refuse to allocate a dense grid larger than this.
  std::uint64_t max_dense_bytes = std::uint64_t{8} << 30;
  /// voxelize_columns(): refuse when the columns' runs would need more than this.
  std::uint64_t max_sparse_bytes = std::uint64_t{4} << 30;
  /// voxelize_columns(): worker threads, 0 = all cores. The result does not depend on it.
  int threads = 0;
  /// Reports progress per band of rows when not null. Not owned.
  Progress* progress = nullptr;
  /// voxelize_columns() and TiledVoxelizer: false leaves the triangles (and height fields)
  /// out and voxelises the cells given as cells, cloud points and voxel-map blocks (the
  /// physics of those builds its surface from them; meshes have their own).
  bool meshes = true;
};

/// Marks every cell a triangle overlaps (triangle-box SAT, Akenine-Moeller), except cells
/// the triangle only touches on their boundary, so a box whose faces lie on grid planes
/// occupies exactly the cells inside it. Parts with `solid` are then filled by ray parity
/// along z through cell centres, counted from the top: a cell is inside when an odd number
/// of the part's surfaces lie above it. A closed mesh fills its inside; an open height
/// surface (terrain) fills everything under it. Throws InputError if the grid is too large.
[[nodiscard]] VoxelizedWorld voxelize(const World& world, const VoxelizeOptions& options = {});

/// The same cells as voxelize() (and the same top slopes as to_columns() of it), straight
/// into column runs without a dense grid: the map is cut into tiles of columns, each tile
/// voxelises the triangles that reach it, tiles run in parallel and are joined in order.
/// Memory grows with the runs (the surfaces), not with the volume. Throws InputError for a
/// bad grid or when the runs exceed options.max_sparse_bytes.
[[nodiscard]] ColumnOccupancy voxelize_columns(const World& world,
                                               const VoxelizeOptions& options = {});

/// Which columns of a grid voxelize_columns() fills from the triangles; the others are closed:
/// occupied bottom to top, so nothing stands in them (a corridor of a wide map).
struct ColumnMask {
  std::int32_t nx = 0, ny = 0;
  std::vector<std::uint8_t> open;  // nx * ny, row-major (x fastest); non-zero: open

  ColumnMask() = default;
  ColumnMask(std::int32_t nx_, std::int32_t ny_)
      : nx(nx_), ny(ny_), open(std::size_t(nx_) * std::size_t(ny_), 0) {}
  /// Precondition: 0 <= x < nx, 0 <= y < ny.
  bool is_open(std::int32_t x, std::int32_t y) const {
    return open[std::size_t(y) * std::size_t(nx) + std::size_t(x)] != 0;
  }
  void set_open(std::int32_t x, std::int32_t y) {
    open[std::size_t(y) * std::size_t(nx) + std::size_t(x)] = 1;
  }
};

/// Opens (`open`; else closes) every column of `mask`, the columns of `grid`, whose centre lies
/// within `reach_m` (x-y) of the polyline `pts` (a single point: a disc). Returns how many it
/// changed.
std::uint64_t open_capsules(ColumnMask& mask, const GridSpec& grid, std::span<const Vec3> pts,
                            double reach_m, bool open = true);

/// voxelize_columns() of the world's triangles into `grid` instead of world.grid (a crop of
/// it, or a coarser grid over the same space). `mask` (may be null: every column open) must
/// have the grid's columns, else std::logic_error; tiles of closed columns cost nothing.
[[nodiscard]] ColumnOccupancy voxelize_columns(const World& world, const GridSpec& grid,
                                               const ColumnMask* mask,
                                               const VoxelizeOptions& options = {});

/// Voxelises windows of one world's grid when they are needed, tile by tile (tiles of
/// kTileColumns x kTileColumns columns on world.grid): the triangles are binned into tiles
/// once, and the tiles voxelised are kept, up to a bounded size, for the windows that
/// overlap them. A window's columns are those voxelize_columns() gives for the whole grid
/// at the same place, whatever the threads or the order windows come in. Memory grows with
/// the triangles, one counter per tile and the cache: never with the volume. Not
/// thread-safe (one planner at a time); `world` must outlive it.
class TiledVoxelizer {
 public:
  static constexpr std::int32_t kTileColumns = 64;

  /// Throws InputError for a grid voxelize_columns() refuses.
  TiledVoxelizer(const World& world, const VoxelizeOptions& options = {},
                 std::size_t max_cache_bytes = std::size_t{256} << 20);
  ~TiledVoxelizer();
  TiledVoxelizer(const TiledVoxelizer&) = delete;
  TiledVoxelizer& operator=(const TiledVoxelizer&) = delete;

  /// The columns of `window`, with those `mask` closes (may be null) occupied top to bottom.
  /// Preconditions, else std::logic_error: `window` is a crop of world.grid (its resolution
  /// and its z, an x-y origin on a cell of it, inside it); `mask` has its columns.
  ColumnOccupancy voxelize(const GridSpec& window, const ColumnMask* mask);

  std::uint64_t tiles_voxelized() const;  // so far: tiles voxelised, tiles taken from the cache
  std::uint64_t tiles_reused() const;
  std::size_t cache_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Column runs of a dense voxelisation (the reference for voxelize_columns()).
[[nodiscard]] ColumnOccupancy to_columns(const VoxelizedWorld& voxels);

/// Exact triangle / axis-aligned box overlap test (separating axes). Boxes are given by
/// centre and half size. Touching counts as overlap.
[[nodiscard]] bool triangle_box_overlap(const Vec3& box_center, const Vec3& box_half, const Vec3& a,
                                        const Vec3& b, const Vec3& c);

}  // namespace groundstar::worlds
