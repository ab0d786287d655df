#include "groundstar/worlds/voxel_grid.hpp"

#include <bit>

namespace groundstar::worlds {

VoxelGrid::VoxelGrid(const GridSpec& spec)
    : spec_(spec), words_per_row_(std::int32_t((std::int64_t(spec.size_cells[0]) + 63) / 64)) {
  words_.assign(std::size_t(words_per_row_) * std::size_t(spec.size_cells[1]) *
                    std::size_t(spec.size_cells[2]),
                0);
}

std::uint64_t VoxelGrid::count_occupied() const {
  std::uint64_t n = 0;
  for (std::uint64_t w : words_) n += std::uint64_t(std::popcount(w));
  return n;
}

}  // namespace groundstar::worlds
