#include "groundstar/planner/octree.hpp"

#include "groundstar/common/error.hpp"

namespace groundstar::planner {
namespace {

enum : std::uint8_t { kFree = 0, kOccupied = 1, kMixed = 2 };

// Node states of one level of the pyramid, x fastest.
struct Level {
  std::int32_t n = 0;  // nodes per axis
  std::vector<std::uint8_t> state;
  std::uint8_t at(std::int32_t x, std::int32_t y, std::int32_t z) const {
    return state[(std::size_t(z) * std::size_t(n) + std::size_t(y)) * std::size_t(n) +
                 std::size_t(x)];
  }
};

// One 64-cell word of a padded row: cells outside the grid read as occupied.
std::uint64_t padded_word(const worlds::VoxelGrid& g, std::int32_t y, std::int32_t z,
                          std::int32_t w) {
  if (y >= g.ny() || z >= g.nz() || w >= g.words_per_row()) return ~std::uint64_t{0};
  std::uint64_t word = g.row(y, z)[w];
  const std::int32_t valid = g.nx() - w * 64;
  if (valid < 64) word |= ~std::uint64_t{0} << valid;
  return word;
}

// Level 1 (2x2x2 blocks) straight from the bit rows: AND/OR four rows, then pairs of bits.
Level level_one(const worlds::VoxelGrid& g, std::int32_t side) {
  Level out;
  out.n = side / 2;
  out.state.resize(std::size_t(out.n) * std::size_t(out.n) * std::size_t(out.n));
  const std::int32_t words = (side + 63) / 64;
  std::size_t idx = 0;
  for (std::int32_t z = 0; z < out.n; ++z) {
    for (std::int32_t y = 0; y < out.n; ++y) {
      for (std::int32_t w = 0; w < words; ++w) {
        const std::uint64_t a = padded_word(g, 2 * y, 2 * z, w),
                            b = padded_word(g, 2 * y + 1, 2 * z, w),
                            c = padded_word(g, 2 * y, 2 * z + 1, w),
                            d = padded_word(g, 2 * y + 1, 2 * z + 1, w);
        const std::uint64_t all = a & b & c & d, any = a | b | c | d;
        const std::uint64_t all2 = all & (all >> 1), any2 = any | (any >> 1);
        const int pairs = std::min(32, (side - w * 64) / 2);
        for (int p = 0; p < pairs; ++p) {
          const int bit = 2 * p;
          out.state[idx++] = ((all2 >> bit) & 1u) ? kOccupied : (((any2 >> bit) & 1u) ? kMixed : kFree);
        }
      }
    }
  }
  return out;
}

Level coarsen(const Level& in) {
  Level out;
  out.n = in.n / 2;
  out.state.resize(std::size_t(out.n) * std::size_t(out.n) * std::size_t(out.n));
  std::size_t idx = 0;
  for (std::int32_t z = 0; z < out.n; ++z) {
    for (std::int32_t y = 0; y < out.n; ++y) {
      for (std::int32_t x = 0; x < out.n; ++x) {
        int free = 0, occ = 0;
        for (int c = 0; c < 8; ++c) {
          const std::uint8_t s = in.at(2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + (c >> 2));
          free += s == kFree;
          occ += s == kOccupied;
        }
        out.state[idx++] = free == 8 ? kFree : (occ == 8 ? kOccupied : kMixed);
      }
    }
  }
  return out;
}

}  // namespace

Octree::Octree(const worlds::VoxelGrid& grid) {
  const std::int32_t extent = std::max({grid.nx(), grid.ny(), grid.nz(), 1});
  while ((std::int32_t{1} << depth_) < extent) ++depth_;
  if (depth_ > 16) throw InputError("map too large for the octree (more than 65536 cells a side)");
  const std::int32_t n = side();
  if (depth_ == 0) {
    root_occupied_ = grid.occupied({0, 0, 0});
    return;
  }
  // levels[l] holds the states of nodes of size 2^l, for l >= 1; cells come from the grid.
  std::vector<Level> levels(std::size_t(depth_) + 1);
  levels[1] = level_one(grid, n);
  for (std::int32_t l = 2; l <= depth_; ++l) levels[std::size_t(l)] = coarsen(levels[std::size_t(l) - 1]);
  const auto state = [&](const OctreeKey& k) -> std::uint8_t {
    if (k.level == 0) {
      return grid.occupied_or_outside({k.x, k.y, k.z}) ? kOccupied : kFree;
    }
    return levels[std::size_t(k.level)].at(k.x >> k.level, k.y >> k.level, k.z >> k.level);
  };

  const std::uint8_t root = state({0, 0, 0, depth_});
  if (root != kMixed) {
    root_occupied_ = root == kOccupied;
    return;
  }
  // Breadth-first: the internal children of a node are appended together, so they are
  // contiguous and first_child + rank finds any of them.
  std::vector<OctreeKey> keys{{0, 0, 0, depth_}};
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const OctreeKey k = keys[i];
    const std::int32_t h = std::int32_t{1} << (k.level - 1);
    std::uint8_t internal = 0, occupied = 0;
    const auto first = std::uint32_t(keys.size());
    for (int c = 0; c < 8; ++c) {
      const OctreeKey ck{k.x + ((c & 1) ? h : 0), k.y + ((c & 2) ? h : 0), k.z + ((c & 4) ? h : 0),
                         k.level - 1};
      const std::uint8_t s = state(ck);
      if (s == kMixed) {
        internal |= std::uint8_t(1u << c);
        keys.push_back(ck);
      } else if (s == kOccupied) {
        occupied |= std::uint8_t(1u << c);
      }
    }
    internal_mask_.push_back(internal);
    occupied_mask_.push_back(occupied);
    first_child_.push_back(first);
  }
  internal_mask_.shrink_to_fit();
  occupied_mask_.shrink_to_fit();
  first_child_.shrink_to_fit();
}

OctreeLeaf Octree::locate(const CellIndex& c) const {
  OctreeKey key{0, 0, 0, depth_};
  if (root_is_leaf()) return {0, key, root_occupied_};
  std::uint32_t node = 0;
  for (;;) {
    const std::int32_t b = key.level - 1;  // ComputeChildIndex: one bit per coordinate
    const int child = ((c.x >> b) & 1) | (((c.y >> b) & 1) << 1) | (((c.z >> b) & 1) << 2);
    const std::int32_t h = std::int32_t{1} << b;
    key = {key.x + ((child & 1) ? h : 0), key.y + ((child & 2) ? h : 0),
           key.z + ((child & 4) ? h : 0), b};
    if (!internal_child(node, child)) {
      return {node * 8u + std::uint32_t(child), key, bool((occupied_mask_[node] >> child) & 1u)};
    }
    node = child_node(node, child);
  }
}

}  // namespace groundstar::planner
