// libFuzzer target: OctoMap files (.bt and .ot; the header says which) and their cells. The
// first byte picks the options (unknown space, the occupancy threshold), the rest is the
// file. A tree that parses is voxelised on a grid on its lattice at <= 64 cells a side,
// densely and into column runs, which must agree; written back as a .bt and a .ot and read
// again, each must give the same cells.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/octomap.hpp"
#include "groundstar/worlds/voxelizer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using namespace groundstar::worlds;
  OctoMapReadOptions ro;
  ro.unknown = data[0] % 2 ? UnknownSpace::kFree : UnknownSpace::kOccupied;
  ro.occupancy_threshold = 0.1 + 0.8 * double((data[0] / 2) % 8) / 7.0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  OctoMap map;
  try {
    map = parse_octomap(bytes, "fuzz.bt", ro);
  } catch (const groundstar::InputError&) {
    return 0;
  }
  if (map.blocks.empty()) return 0;
  World world;
  world.source = "fuzz";
  world.blocks = map.blocks;
  // The tree's cell doubled until the known box is at most 64 cells a side, on its lattice.
  double res = map.resolution_m;
  while (map.known.size().maxCoeff() / res > 60.0) res *= 2.0;
  GridSpec& g = world.grid;
  g.resolution_m = res;
  for (int k = 0; k < 3; ++k) {
    g.origin_m[k] = std::floor(map.known.min[k] / res) * res;
    g.size_cells[std::size_t(k)] =
        std::max(1, int(std::ceil((map.known.max[k] - g.origin_m[k]) / res - 1e-6)));
  }
  const ColumnOccupancy columns = voxelize_columns(world);
  if (!(columns == to_columns(voxelize(world)))) __builtin_trap();
  for (const bool binary : {true, false}) {
    std::string back;
    try {
      back = octomap_bytes(columns, binary);
    } catch (const groundstar::InputError&) {
      return 0;  // a grid beyond the tree's keys at this cell
    }
    World again = world;
    again.blocks = parse_octomap(back, "back").blocks;
    if (!(voxelize_columns(again) == columns)) __builtin_trap();
  }
  return 0;
}
