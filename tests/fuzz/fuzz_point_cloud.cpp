// libFuzzer target: point cloud files (PCD ascii / binary / binary_compressed, PLY point sets,
// XYZ, LAS) and their voxelisation. The first byte picks the format, the rest is the file. A cloud
// that parses is voxelised on a grid fitted to it at <= 64 cells a side, densely and into
// column runs, which must agree; and the surface of those cells, voxelised as a solid mesh,
// must give the same cells back.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace {

bool same_cells(const groundstar::worlds::ColumnOccupancy& a,
                const groundstar::worlds::ColumnOccupancy& b) {
  for (std::int32_t y = 0; y < a.ny(); ++y) {
    for (std::int32_t x = 0; x < a.nx(); ++x) {
      const auto p = a.column(x, y), q = b.column(x, y);
      if (!std::equal(p.begin(), p.end(), q.begin(), q.end(), [](const auto& l, const auto& r) {
            return l.z_begin == r.z_begin && l.z_end == r.z_end;
          })) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kExt[] = {".pcd", ".ply", ".xyz", ".las"};
  if (size < 1) return 0;
  const std::string ext = kExt[data[0] % 4];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  using namespace groundstar::worlds;
  try {
    PointCloudReadOptions ro;
    ro.skip_invalid = (data[0] / 4) % 2 == 1;
    PointCloud cloud = parse_point_cloud(bytes, ext, "fuzz" + ext, ro);
    place_points(cloud.points, MeshTransform{}, "fuzz");
    World world;
    world.source = "fuzz";
    world.add_points(cloud.points, "fuzz", 1 + (data[0] / 8) % 3,
                     (data[0] / 24) % 2 ? 0.0 : std::numeric_limits<double>::infinity());
    const groundstar::Aabb b = world.geometry_bounds();
    const double longest = std::max(b.size().maxCoeff(), 1e-3);
    world.grid = fit_grid(b, longest / 60.0, longest / 60.0, "fuzz");
    // Differential: the sparse voxeliser gives the dense reference's cells.
    const ColumnOccupancy columns = voxelize_columns(world);
    if (!(columns == to_columns(voxelize(world)))) __builtin_trap();
    // The cells' surface encloses exactly those cells.
    World shell;
    shell.source = "shell";
    shell.grid = world.grid;
    const TriangleMesh surface = surface_mesh(columns);
    if (!surface.empty()) {
      shell.add_part(surface, "shell", true);
      if (!same_cells(voxelize_columns(shell), columns)) __builtin_trap();
    }
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
