#pragma once
// Dense occupancy, one bit a cell. x varies fastest; each (y, z) row is padded to whole
// 64-bit words so a row scan is a word scan.

#include <cstdint>
#include <vector>

#include "groundstar/worlds/grid_spec.hpp"

namespace groundstar::worlds {

class VoxelGrid {
 public:
  VoxelGrid() = default;
  explicit VoxelGrid(const GridSpec& spec);

  const GridSpec& spec() const { return spec_; }
  std::int32_t nx() const { return spec_.size_cells[0]; }
  std::int32_t ny() const { return spec_.size_cells[1]; }
  std::int32_t nz() const { return spec_.size_cells[2]; }
  bool contains(const CellIndex& c) const { return spec_.contains(c); }

  /// Precondition: contains(c).
  bool occupied(const CellIndex& c) const {
    const std::uint64_t w = words_[word_index(c.y, c.z) + (c.x >> 6)];
    return (w >> (c.x & 63)) & 1u;
  }
  /// Outside the grid counts as occupied (nothing can be planned there).
  bool occupied_or_outside(const CellIndex& c) const { return !contains(c) || occupied(c); }
  void set(const CellIndex& c, bool value = true) {
    std::uint64_t& w = words_[word_index(c.y, c.z) + (c.x >> 6)];
    const std::uint64_t bit = std::uint64_t{1} << (c.x & 63);
    w = value ? (w | bit) : (w & ~bit);
  }

  std::uint64_t count_occupied() const;
  std::size_t memory_bytes() const { return words_.size() * sizeof(std::uint64_t); }

  // Row access for word-parallel scans.
  std::int32_t words_per_row() const { return words_per_row_; }
  const std::uint64_t* row(std::int32_t y, std::int32_t z) const {
    return words_.data() + word_index(y, z);
  }
  std::uint64_t* row(std::int32_t y, std::int32_t z) { return words_.data() + word_index(y, z); }

 private:
  std::size_t word_index(std::int32_t y, std::int32_t z) const {
    return (std::size_t(z) * std::size_t(spec_.size_cells[1]) + std::size_t(y)) *
           std::size_t(words_per_row_);
  }

  GridSpec spec_;
  std::int32_t words_per_row_ = 0;
  std::vector<std::uint64_t> words_;
};

}  // namespace groundstar::worlds
