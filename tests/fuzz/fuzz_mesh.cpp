// libFuzzer target: mesh loading (assimp + our checks) and voxelisation. The first byte picks
// the format (the extension the file gets), the rest is the file. A mesh that loads is
// voxelised on a grid fitted to it at <= 64 cells a side, as a solid part, with a floor, both
// densely and into column runs, which must agree.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/worlds/mesh_io.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kExt[] = {".obj", ".stl", ".ply", ".off", ".gltf", ".glb", ".ac"};
  if (size < 1) return 0;
  const std::string ext = kExt[data[0] % (sizeof kExt / sizeof kExt[0])];
  const auto file = groundstar::fuzz::write_input(data + 1, size - 1, "mesh", ext);
  using namespace groundstar::worlds;
  try {
    World world;
    world.add_part(load_mesh_file(file, MeshTransform{}), file.string(), true);
    world.floor = true;
    const groundstar::Aabb b = world.mesh.bounds();
    const double longest = std::max(b.size().maxCoeff(), 1e-3);
    world.grid = fit_grid(b, longest / 60.0, longest / 60.0, file.string());
    // Differential: the sparse voxeliser the planner uses must give the dense reference's
    // cells and slopes, whatever the mesh.
    const VoxelizedWorld v = voxelize(world);
    VoxelizeOptions sparse;
    sparse.threads = 2;
    if (!(voxelize_columns(world, sparse) == to_columns(v))) __builtin_trap();
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
