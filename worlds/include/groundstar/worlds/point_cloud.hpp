#pragma once
// Point clouds (SLAM maps, scans): .pcd (ASCII, binary, binary_compressed), .ply point sets
// (a vertex element, no faces; ASCII or binary), .xyz (one "x y z" per line) and .las
// (ASPRS LAS 1.0-1.4, point formats 0-10, uncompressed: airborne and mobile LiDAR). A cloud
// marks the cells its points fall in, through the same column-run voxeliser as meshes.
//
// The readers are our own, not PCL's: the three formats are small and documented, and
// libpcl-dev would pull in VTK, Qt and Boost (about 1 GB of packages) and slow every build
// with its templates for what is a header, a loop and an LZF decoder.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "groundstar/common/files.hpp"
#include "groundstar/worlds/mesh_io.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

/// The points of a cloud file, in the file's frame (metres, single precision: 0.06 mm at
/// 1 km from its origin).
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::size_t invalid_skipped = 0;  ///< non-finite points left out (with skip_invalid)
};

/// How a cloud file is read.
struct PointCloudReadOptions {
  /// Leave out points with a NaN or infinite coordinate (an organised cloud's missing
  /// returns) instead of refusing the file.
  bool skip_invalid = false;
};

/// Clouds with more points than this are refused: 10^8 points are 1.2 GB as floats.
inline constexpr std::size_t kMaxCloudPoints = 100'000'000;
/// A cloud file above this size is refused (a 10^8-point binary PCD of x y z is 1.2 GB).
inline constexpr std::uintmax_t kMaxCloudFileBytes = std::uintmax_t{4} << 30;

/// Whether `file` is read as a point cloud: a .pcd, .xyz or .las, or a .ply whose header declares
/// no faces (a .ply with faces is a mesh). Reads at most a PLY header; false for files it
/// cannot open (the mesh reader then says why).
[[nodiscard]] bool is_point_cloud_file(const std::filesystem::path& file);

/// Reads a cloud file inside `reach` (a regular file of at most kMaxCloudFileBytes); `name`
/// names it in errors. PCD: fields x, y and z of type F (4 or 8 bytes, COUNT 1) are read,
/// any other fields skipped; WIDTH x HEIGHT must equal POINTS. Throws InputError naming the
/// file and what is wrong (a truncated or unknown header, a point count the data does not
/// hold, a corrupt compressed block, a non-finite point and its index, no points, more than
/// kMaxCloudPoints).
[[nodiscard]] PointCloud read_point_cloud(const std::filesystem::path& file,
                                          const files::Reach& reach, const std::string& name,
                                          const PointCloudReadOptions& options = {});

/// As above for text already read (fuzzing, tests): `extension` (".pcd", ".ply", ".xyz", ".las")
/// says the format.
[[nodiscard]] PointCloud parse_point_cloud(const std::string& bytes, const std::string& extension,
                                           const std::string& name,
                                           const PointCloudReadOptions& options = {});

/// Applies a mesh's placement (up-axis turn, scale, rotation, translation) to every point.
/// Throws InputError naming `name` when a placed point lies beyond 1e7 m.
void place_points(std::vector<Eigen::Vector3f>& points, const MeshTransform& transform,
                  const std::string& name);

/// One point per cube of `voxel_m` (cubes on multiples of it): the centroid of the points in
/// it, as PCL's VoxelGrid filter. Thins a dense scan before it is voxelised (memory, and the
/// cells' point counts); the order is by cube, the same for the same points. Precondition:
/// voxel_m > 0. Throws InputError naming `name` when the cloud spans more than 2^21 cubes
/// along an axis.
[[nodiscard]] std::vector<Eigen::Vector3f> voxel_filter(const std::vector<Eigen::Vector3f>& points,
                                                        double voxel_m, const std::string& name);

/// How sample_surface scans a world.
struct SurfaceSampleOptions {
  double points_per_m2 = 400.0;  ///< mean density on every triangle, > 0
  double noise_m = 0.0;          ///< Gaussian noise on each coordinate (standard deviation)
  std::uint64_t seed = 1;
  bool floor = true;  ///< also sample a world's floor (the plane under its map) in the map
};

/// A synthetic scan of `world`: points on its triangles (uniform over their area, Poisson
/// in number) and on its floor, with noise. Where two solids touch, the faces lying on one
/// another (facing opposite ways) get no points: a scanner sees neither. Each point lies 0.1 mm
/// inside its surface (against the triangle's outward normal), so a face on a cell boundary marks
/// the cells of its solid. The same world, options and seed give the same points on every machine.
/// Throws InputError when the density would give more than kMaxCloudPoints points.
[[nodiscard]] std::vector<Eigen::Vector3f> sample_surface(const World& world,
                                                          const SurfaceSampleOptions& options = {});

/// Writes `points` as a binary PCD (fields x y z, float). Throws InputError naming `file`.
void write_pcd(const std::filesystem::path& file, const std::vector<Eigen::Vector3f>& points);

}  // namespace groundstar::worlds
