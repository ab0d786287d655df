#pragma once
// Scene files (YAML) and the one entry point that turns a user's SCENE argument into a World.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/mesh_io.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

/// Parses a scene file. Paths inside it are relative to the file. Strict: an unknown
/// field, a wrong type or a bad value throws InputError naming file, field and value.
/// The format is documented in docs/formats.md ("Scene files").
/// Without map.size_cells the grid is fitted to all geometry plus start and goal, with
/// map.margin_m (default 1 m) on every side, except that with `floor: true` the grid's
/// bottom (the floor) is at the lowest point instead of a margin below it.
/// A `vehicle:` that contains '/' or ends in .yaml/.yml is a file relative to the scene
/// (stored resolved in World::vehicle); anything else is kept as a built-in vehicle name.
/// Refuses grids above LoadOptions{}.max_cells.
/// Every file the scene names (meshes, the files assimp opens for them, a vehicle file) must
/// lie in the scene's folder or one of `allowed_dirs`, be a regular file and stay below
/// the size caps of files.hpp; each mesh file is read once however often it is named.
[[nodiscard]] World load_scene_file(const std::filesystem::path& file,
                                    const std::vector<std::filesystem::path>& allowed_dirs = {});

/// Grids with more (x, y) columns than this are refused (2^36: 13 km square at 5 cm). A
/// single-level map of them costs at least 4 bytes a column and is refused by the planner
/// beyond its memory limit; the hierarchical planner holds a coarse map and a corridor.
inline constexpr std::uint64_t kMaxColumns = std::uint64_t{1} << 36;

/// Scenes whose meshes hold more triangles than this in all (a file named twice counts
/// twice) are refused: a real city block is a few million.
inline constexpr std::size_t kMaxWorldTriangles = 50'000'000;

/// How a point cloud's points become cells: a scene's cloud item (its keys have these names),
/// or a bare cloud file's flags (LoadOptions::cloud).
struct CloudOptions {
  std::uint32_t min_points = 1;  ///< points a cell needs (the outlier filter): 1 to 10^6
  /// Solid this deep under each surface cell (a cloud is a shell); infinity: down to the
  /// map's bottom (`fill: below`), 0: no fill (`fill: none`).
  double fill_depth_m = std::numeric_limits<double>::infinity();
  double height_tolerance_m = 0.0;  ///< heights this close above a cell's face lie on it, [0, 10)
  double voxel_filter_m = 0.0;      ///< first a centroid per cube of this side; 0: none; <= 100
};

/// Throws InputError when a field is out of range: "<where(field)> = value: must be ...",
/// `where` naming the field as the user wrote it (a scene key, a CLI flag).
void check_cloud_options(const CloudOptions& options,
                         const std::function<std::string(const char* field)>& where);

/// Overrides that apply to whatever `load_world` loads.
struct LoadOptions {
  std::optional<double> resolution_m;  // re-fit the grid at this cell size
  std::optional<UpAxis> up_axis;       // for a bare mesh file
  double margin_m = 1.0;               // around a bare mesh when the grid is fitted
  /// Refuse grids with more cells than this. Maps are sparse, so the default only guards
  /// against absurd sizes; the real limit is kMaxColumns.
  std::uint64_t max_cells = 1ull << 50;
  std::uint64_t seed = 1;  // for built-in (generated) scenes
  CloudOptions cloud;      // for a bare point-cloud file (a scene sets them per cloud item)
  /// Folders a scene file's meshes and vehicle may lie in besides the scene's own folder
  /// (and a bare mesh's sidecars besides the mesh's folder): --allow-dir.
  std::vector<std::filesystem::path> allowed_dirs;
};

/// SCENE may be a built-in name (see builtin_scene_names()), a scene file (.yaml/.yml),
/// or a mesh file (any format assimp reads; the grid is fitted to it).
/// A bare mesh becomes one solid part, no floor, at `up_axis` (default z), fitted with
/// `margin_m` at `resolution_m` or else default_mesh_resolution().
/// `resolution_m` on a scene or built-in keeps the grid origin (so the floor stays put) and
/// re-sizes the grid to cover at least the same extent.
/// @param scene a built-in name, a scene file or a mesh file.
/// @param options overrides (resolution, up axis, margin, seed, folders it may read).
/// @throws InputError when the grid exceeds kMaxColumns or `max_cells` (saying how large it
///   is), when start or goal lie outside the grid, when SCENE is neither a built-in nor a
///   file, or for any bad field or mesh (naming the file, the field and the value).
[[nodiscard]] World load_world(const std::string& scene, const LoadOptions& options = {});

/// Cell size for a bare mesh without an override: the longest side of `bounds` / 256,
/// rounded up to 1, 2 or 5 times a power of ten, and at least 0.01 m.
[[nodiscard]] double default_mesh_resolution(const Aabb& bounds);

/// Fits `size_cells` and `origin_m` so the grid covers `bounds` plus `margin_m` on every side,
/// keeping `resolution_m`. Throws InputError naming `source` if resolution is not > 0.
[[nodiscard]] GridSpec fit_grid(const Aabb& bounds, double resolution_m, double margin_m,
                                const std::string& source);

}  // namespace groundstar::worlds
