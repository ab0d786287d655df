#pragma once
// OctoMap files (octomap_server, OctoMap's tools): .bt (the binary maximum-likelihood tree:
// every leaf occupied or free) and .ot (the full tree: a log-odds value per node) in, as
// occupied blocks a World voxelises; and a voxelisation out as an OctoMap, for octovis,
// MoveIt and octomap_server.
//
// The reader is our own: liboctomap's recurses without a depth limit and reads past the end of
// a truncated file into uninitialised bytes, so a hostile file overflows the stack. Ours keeps
// an explicit stack of at most 16 levels, checks every byte it reads and streams the leaves
// into blocks without building the tree. The writer is liboctomap's (linked privately).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/common/files.hpp"
#include "groundstar/common/geometry.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::worlds {

/// What a map's unknown space (never observed: under the ground, behind walls) is for the
/// planner. Occupied by default: a ground robot must not plan through what nobody has seen.
enum class UnknownSpace { kOccupied, kFree };
[[nodiscard]] std::string to_string(UnknownSpace u);
/// "occupied" or "free"; nothing otherwise.
[[nodiscard]] std::optional<UnknownSpace> parse_unknown_space(std::string_view s);

struct OctoMapReadOptions {
  /// Unknown space inside the box of the map's known leaves is occupied (blocks) or free.
  UnknownSpace unknown = UnknownSpace::kOccupied;
  /// .ot: a leaf is occupied when its occupancy probability is at least this (OctoMap's
  /// default 0.5). .bt leaves are occupied or free already. In (0, 1).
  double occupancy_threshold = 0.5;
};

/// An OctoMap as occupied blocks, in the file's frame (metres).
struct OctoMap {
  std::string tree_type;      ///< the file's id: OcTree, ColorOcTree or OcTreeStamped
  double resolution_m = 0.0;  ///< the tree's finest cell
  std::uint64_t nodes = 0;    ///< nodes read (inner and leaves)
  std::uint64_t occupied_leaves = 0, free_leaves = 0;
  std::uint64_t unknown_blocks = 0;  ///< unknown blocks among `blocks` (kOccupied)
  Aabb known;                        ///< the box of the known leaves
  /// The occupied leaves, then (kOccupied) the unknown blocks clipped to `known`.
  std::vector<VoxelBlock> blocks;
};

/// Trees with more blocks than this are refused (2.4 GB of blocks).
inline constexpr std::uint64_t kMaxOctoMapBlocks = 100'000'000;
/// An OctoMap file above this size is refused.
inline constexpr std::uintmax_t kMaxOctoMapFileBytes = std::uintmax_t{4} << 30;

/// Whether `file` is read as an OctoMap: a .bt or .ot (by its name).
[[nodiscard]] bool is_octomap_file(const std::filesystem::path& file);

/// Reads an OctoMap file inside `reach` (at most kMaxOctoMapFileBytes); `name` names it in
/// errors. Throws InputError naming the file and what is wrong (a header that is not
/// OctoMap's, a resolution <= 0 or > 100 m, a tree type it cannot read, data that ends inside
/// the tree, a node below the 16 levels a tree has, a node count other than the header's, no
/// known leaf, more than kMaxOctoMapBlocks blocks).
[[nodiscard]] OctoMap read_octomap(const std::filesystem::path& file, const files::Reach& reach,
                                   const std::string& name, const OctoMapReadOptions& options = {});

/// As above for bytes already read (fuzzing, tests); the header says .bt or .ot.
[[nodiscard]] OctoMap parse_octomap(std::string_view bytes, const std::string& name,
                                    const OctoMapReadOptions& options = {});

struct OctoMapWriteOptions {
  /// Add the world's floor plane as a layer of occupied cells under the grid (a tree has no
  /// planes: without it, a map read back has no ground under its lowest free cells).
  bool floor = false;
};

/// Writes `columns` as an OctoMap: .bt or .ot by the extension of `file`, at the grid's
/// resolution, occupied cells occupied, free cells free and the space outside the grid
/// unknown; uniform blocks are single leaves (pruned). The tree's cells are OctoMap's lattice
/// (edges on multiples of the resolution): a grid whose origin is off it moves by under half a
/// cell, each cell keeping its index. Throws InputError naming `file` when the grid does not
/// fit the tree (65536 cells per axis around the origin) or the file cannot be written.
void write_octomap(const std::filesystem::path& file, const ColumnOccupancy& columns,
                   const OctoMapWriteOptions& options = {});

/// The bytes write_octomap() writes: a .bt when `binary`, else a .ot. Throws InputError (not
/// naming a file) when the grid does not fit the tree.
[[nodiscard]] std::string octomap_bytes(const ColumnOccupancy& columns, bool binary,
                                        const OctoMapWriteOptions& options = {});

}  // namespace groundstar::worlds
