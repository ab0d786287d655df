#include "groundstar/worlds/columns.hpp"

#include <cassert>

#include "groundstar/worlds/voxel_grid.hpp"

namespace groundstar::worlds {

ColumnOccupancy::ColumnOccupancy(const GridSpec& spec, std::vector<std::uint32_t> offsets,
                                 std::vector<ColumnRun> runs)
    : spec_(spec), offsets_(std::move(offsets)), runs_(std::move(runs)) {
  assert(offsets_.size() == std::size_t(nx()) * std::size_t(ny()) + 1);
  assert(offsets_.back() == runs_.size());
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
