#pragma once
// Mesh files through assimp: OBJ, STL, PLY, glTF/GLB, AC3D, OFF, ...

#include <cstddef>
#include <filesystem>
#include <string>

#include "groundstar/common/files.hpp"
#include "groundstar/worlds/mesh.hpp"

namespace groundstar::worlds {

enum class UpAxis { kZ, kY };

/// How a mesh file is placed in the world. Applied in this order: the up-axis turn
/// (y-up files become z-up: (x, y, z) -> (x, -z, y)), scale, rotation (degrees, about
/// x then y then z, fixed axes), translation (metres).
struct MeshTransform {
  Vec3 scale = Vec3::Ones();
  UpAxis up_axis = UpAxis::kZ;
  Vec3 rotation_deg = Vec3::Zero();
  Vec3 translation_m = Vec3::Zero();
};

/// Loads every triangle of a mesh file: triangulated, identical vertices joined, node
/// transforms baked in, points and lines dropped.
/// The format is the one the file's extension names (a file is never read as another).
/// Throws InputError (naming the file) when the file is missing or unreadable, no format
/// has its extension, its content is not that format, assimp cannot parse it (with
/// assimp's message), it has no triangles, a vertex is NaN/Inf or beyond 1e7 m, or a face
/// index is out of range.
[[nodiscard]] TriangleMesh load_mesh_file(const std::filesystem::path& file,
                                          const MeshTransform& transform = {});

/// What load_mesh_file repaired silently; none of it is an error.
struct MeshLoadStats {
  std::size_t input_triangles = 0;     // triangles assimp delivered
  std::size_t degenerate_dropped = 0;  // zero-area or repeated-corner triangles removed
  std::size_t vertices_welded = 0;     // duplicate positions joined (e.g. per-face normals)
  std::size_t duplicates_dropped = 0;  // copies of a triangle with the same corners and winding
};
/// As above, and reports the repairs in `stats`. The files assimp opens for it must lie in
/// the mesh's own folder (see read_mesh_triangles). Vertices at exactly the same position are
/// always joined, so a closed solid stays closed even if the file split it by normals or UVs.
[[nodiscard]] TriangleMesh load_mesh_file(const std::filesystem::path& file,
                                          const MeshTransform& transform, MeshLoadStats& stats);

/// The matrix M in p -> M p + t that `transform` applies (up-axis turn, scale, rotation).
[[nodiscard]] Eigen::Matrix3d mesh_transform_matrix(const MeshTransform& transform);

/// The triangles of a mesh file as the file holds them: triangulated, node transforms baked
/// in, points and lines dropped, every vertex finite (checked before any join), nothing
/// else joined or moved. The file and every file assimp opens for it (an OBJ's materials, a
/// glTF's buffers and textures) must lie inside `reach`, be regular files (never a FIFO
/// or a device) of at most files::kMaxMeshFileBytes; `name` names the mesh in errors.
/// Throws InputError as load_mesh_file does.
[[nodiscard]] TriangleMesh read_mesh_triangles(const std::filesystem::path& file,
                                               const files::Reach& reach, const std::string& name);

/// What load_mesh_file does after reading: `transform`, then the checks of validate_mesh,
/// then equal positions joined and degenerate or repeated triangles dropped (in `stats`).
[[nodiscard]] TriangleMesh prepare_mesh(TriangleMesh raw, const MeshTransform& transform,
                                        const std::string& name, MeshLoadStats& stats);

/// Checks a mesh built in memory the same way; `source` names it in errors.
void validate_mesh(const TriangleMesh& mesh, const std::string& source);

}  // namespace groundstar::worlds
