// OctoMap files: our reader of .bt and .ot, liboctomap's writer.

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/worlds/octomap.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

constexpr int kTreeDepth = 16;                // OctoMap's, fixed
constexpr std::int32_t kTreeCells = 1 << 16;  // keys per axis
constexpr std::int32_t kKeyOrigin = 1 << 15;  // the key of the cell at coordinate 0

// A cube of the tree in keys: [origin, origin + 2^(16 - depth)) on every axis.
struct KeyCube {
  std::array<std::int32_t, 3> origin{};
  int depth = 0;
  std::int32_t size() const { return kTreeCells >> depth; }
  KeyCube child(unsigned i) const {
    KeyCube c{origin, depth + 1};
    const std::int32_t half = size() / 2;
    for (unsigned k = 0; k < 3; ++k) {
      if (i & (1u << k)) c.origin[k] += half;
    }
    return c;
  }
};

// The bytes after the header, read with bounds: every read past the end is an error naming
// where the data ended.
class Cursor {
 public:
  Cursor(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  const char* take(std::size_t n, std::uint64_t node) {
    if (data_.size() - at_ < n) {
      throw InputError(name_ + ": the tree's data ends inside node " + std::to_string(node) + " (" +
                       std::to_string(data_.size()) + " bytes of data; truncated?)");
    }
    const char* p = data_.data() + at_;
    at_ += n;
    return p;
  }

 private:
  std::string_view data_;
  std::size_t at_ = 0;
  const std::string& name_;
};

enum class Format { kBinary, kFull };

struct Header {
  Format format = Format::kBinary;
  std::string id = "OcTree";
  std::uint64_t size = 0;
  double resolution_m = 0.0;
  std::size_t data_at = 0;  // where the tree's bytes begin
};

Header parse_header(std::string_view bytes, const std::string& name) {
  Header h;
  std::size_t at = 0;
  const auto next_line = [&]() -> std::optional<std::string_view> {
    if (at >= bytes.size()) return std::nullopt;
    std::size_t end = bytes.find('\n', at);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(at, end - at);
    at = std::min(bytes.size(), end + 1);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    return line;
  };
  const auto first = next_line();
  if (first && first->starts_with("# Octomap OcTree binary file")) {
    h.format = Format::kBinary;
  } else if (first && first->starts_with("# Octomap OcTree file")) {
    h.format = Format::kFull;
  } else {
    throw InputError(name +
                     ": not an OctoMap file (its first line is not '# Octomap OcTree binary "
                     "file' or '# Octomap OcTree file')");
  }
  bool have_id = false, have_size = false, have_res = false;
  for (int lines = 0;; ++lines) {
    const auto line = next_line();
    if (!line || lines > 1000) {
      throw InputError(name + ": the header ends without a 'data' line");
    }
    if (line->empty() || line->front() == '#') continue;
    if (*line == "data") break;
    const std::size_t sp = line->find(' ');
    const std::string_view key = line->substr(0, sp);
    const std::string_view value =
        sp == std::string_view::npos ? std::string_view() : line->substr(sp + 1);
    const std::string shown(value.substr(0, 40));
    if (key == "id") {
      h.id = std::string(value.substr(0, 64));
      have_id = true;
    } else if (key == "size") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), h.size);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size()) {
        throw InputError(name + ": header size = '" + shown + "': not a node count");
      }
      have_size = true;
    } else if (key == "res") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), h.resolution_m);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size()) {
        throw InputError(name + ": header res = '" + shown + "': not a number");
      }
      have_res = true;
    } else {
      throw InputError(name + ": unknown header line '" + std::string(line->substr(0, 40)) +
                       "' (known: id, size, res, data)");
    }
  }
  if (!have_res) throw InputError(name + ": the header has no 'res' line");
  if (!have_size) throw InputError(name + ": the header has no 'size' line");
  if (h.format == Format::kFull && !have_id) {
    throw InputError(name + ": the header has no 'id' line");
  }
  if (!(h.resolution_m >= 1e-4 && h.resolution_m <= 100.0)) {
    std::ostringstream os;
    os << name << ": res = " << h.resolution_m << ": must be in [0.0001, 100] m";
    throw InputError(os.str());
  }
  h.data_at = at;
  return h;
}

// Bytes of one node's value in a full (.ot) file, by tree type; 0 for a type we cannot read.
std::size_t value_bytes(const std::string& id) {
  if (id == "OcTree") return 4;             // log-odds
  if (id == "ColorOcTree") return 4 + 3;    // log-odds, r g b
  if (id == "OcTreeStamped") return 4 + 4;  // log-odds, time stamp
  return 0;
}

// Collects the leaves as the tree is read.
class LeafSink {
 public:
  LeafSink(double resolution_m, const OctoMapReadOptions& options, const std::string& name)
      : res_(resolution_m), options_(options), name_(name) {}

  void leaf(const KeyCube& c, bool occupied) {
    const VoxelBlock b = block_of(c);
    known_.extend(b.min_m.cast<double>());
    known_.extend(b.max_m.cast<double>());
    if (occupied) {
      ++map_.occupied_leaves;
      push(b);
    } else {
      ++map_.free_leaves;
    }
  }
  void unknown(const KeyCube& c) {
    if (options_.unknown == UnknownSpace::kOccupied) unknown_.push_back(c);
  }

  OctoMap finish(std::uint64_t nodes) {
    if (known_.empty()) throw InputError(name_ + ": the tree has no known leaf");
    map_.nodes = nodes;
    map_.known = known_;
    for (const KeyCube& c : unknown_) {
      VoxelBlock b = block_of(c);
      b.min_m = b.min_m.cwiseMax(known_.min.cast<float>());
      b.max_m = b.max_m.cwiseMin(known_.max.cast<float>());
      if ((b.max_m.array() > b.min_m.array()).all()) {
        ++map_.unknown_blocks;
        push(b);
      }
    }
    unknown_ = {};
    return std::move(map_);
  }

  const std::string& name() const { return name_; }
  void reserve(std::uint64_t blocks) { map_.blocks.reserve(blocks); }

 private:
  VoxelBlock block_of(const KeyCube& c) const {
    VoxelBlock b;
    for (int k = 0; k < 3; ++k) {
      b.min_m[k] = float(double(c.origin[std::size_t(k)] - kKeyOrigin) * res_);
      b.max_m[k] = float(double(c.origin[std::size_t(k)] + c.size() - kKeyOrigin) * res_);
    }
    return b;
  }
  void push(const VoxelBlock& b) {
    if (map_.blocks.size() >= kMaxOctoMapBlocks) {
      throw InputError(name_ + ": more than " + std::to_string(kMaxOctoMapBlocks) +
                       " occupied blocks, over the limit (a coarser tree, or unknown: free)");
    }
    map_.blocks.push_back(b);
  }

  double res_;
  const OctoMapReadOptions& options_;
  const std::string& name_;
  OctoMap map_;
  Aabb known_;
  std::vector<KeyCube> unknown_;
};

// Depth-first over a tree stored in pre-order: open(cube) reads the node at `cube` and returns
// which of its children (bit i: child i) are stored after it, in order. open() refuses to
// descend below the tree's 16 levels, so the stack holds at most 17 frames.
template <class Open>
void walk_tree(Open&& open) {
  struct Frame {
    KeyCube cube;
    std::uint8_t descend;
    unsigned next;  // the next child to descend into
  };
  std::array<Frame, kTreeDepth + 1> stack{};
  int top = -1;
  const auto visit = [&](const KeyCube& cube) {
    const std::uint8_t descend = open(cube);
    if (descend) stack[std::size_t(++top)] = {cube, descend, 0};
  };
  visit(KeyCube{});
  while (top >= 0) {
    Frame& f = stack[std::size_t(top)];
    while (f.next < 8 && !(f.descend & (1u << f.next))) ++f.next;
    if (f.next == 8) {
      --top;
      continue;
    }
    const KeyCube child = f.cube.child(f.next++);
    visit(child);
  }
}

// A .bt tree: each inner node is two bytes, two bits per child (children 0-3, then 4-7):
// 00 unknown, 01 occupied leaf, 10 free leaf, 11 inner; inner children follow depth-first.
std::uint64_t read_binary_tree(Cursor& in, LeafSink& sink) {
  std::uint64_t nodes = 0;
  walk_tree([&](const KeyCube& cube) {
    const char* b = in.take(2, nodes);
    ++nodes;
    const std::uint16_t codes =
        std::uint16_t(std::uint8_t(b[0]) | (std::uint16_t(std::uint8_t(b[1])) << 8));
    std::uint8_t inner = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = (codes >> (2 * i)) & 3u;
      if (code == 3u) {
        if (cube.depth + 1 >= kTreeDepth) {
          throw InputError(sink.name() + ": node " + std::to_string(nodes - 1) +
                           " has children below the tree's 16 levels");
        }
        inner = std::uint8_t(inner | (1u << i));
      } else if (code == 0u) {
        sink.unknown(cube.child(i));
      } else {
        ++nodes;
        sink.leaf(cube.child(i), code == 2u);  // the low bit alone: free; the high bit: occupied
      }
    }
    return inner;
  });
  return nodes;
}

// A .ot tree: each node its value, then one byte of which children exist, then those
// children depth-first. A node without children is a leaf.
std::uint64_t read_full_tree(Cursor& in, LeafSink& sink, std::size_t value_size,
                             double threshold_log_odds) {
  std::uint64_t nodes = 0;
  walk_tree([&](const KeyCube& cube) -> std::uint8_t {
    const char* v = in.take(value_size + 1, nodes);
    ++nodes;
    float log_odds = 0.0f;
    std::memcpy(&log_odds, v, sizeof log_odds);
    if constexpr (std::endian::native == std::endian::big) {
      log_odds = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(log_odds)));
    }
    const std::uint8_t children = std::uint8_t(v[value_size]);
    if (children == 0) {
      if (!std::isfinite(log_odds)) {
        throw InputError(sink.name() + ": node " + std::to_string(nodes - 1) +
                         " has a non-finite value");
      }
      sink.leaf(cube, double(log_odds) >= threshold_log_odds);
      return 0;
    }
    if (cube.depth >= kTreeDepth) {
      throw InputError(sink.name() + ": node " + std::to_string(nodes - 1) +
                       " has children below the tree's 16 levels");
    }
    for (unsigned i = 0; i < 8; ++i) {
      if (!(children & (1u << i))) sink.unknown(cube.child(i));
    }
    return children;
  });
  return nodes;
}

}  // namespace

std::string to_string(UnknownSpace u) { return u == UnknownSpace::kOccupied ? "occupied" : "free"; }

std::optional<UnknownSpace> parse_unknown_space(std::string_view s) {
  if (s == "occupied") return UnknownSpace::kOccupied;
  if (s == "free") return UnknownSpace::kFree;
  return std::nullopt;
}

bool is_octomap_file(const fs::path& file) {
  const std::string ext = files::extension_of(file);
  return ext == ".bt" || ext == ".ot";
}

OctoMap parse_octomap(std::string_view bytes, const std::string& name,
                      const OctoMapReadOptions& options) {
  if (!(options.occupancy_threshold > 0.0 && options.occupancy_threshold < 1.0)) {
    throw InputError(name + ": occupancy_threshold = " +
                     std::to_string(options.occupancy_threshold) + ": must be in (0, 1)");
  }
  const Header h = parse_header(bytes, name);
  if (h.size == 0) throw InputError(name + ": the tree is empty (size 0)");
  LeafSink sink(h.resolution_m, options, name);
  // About half a map's leaves are occupied; a header's size is trusted only as far as the
  // data could hold that many nodes (two bytes or five per node).
  const std::uint64_t could_hold =
      (bytes.size() - h.data_at) * (h.format == Format::kBinary ? 4 : 1);
  sink.reserve(std::min({h.size / 2 + 1, could_hold, kMaxOctoMapBlocks}));
  Cursor in(bytes.substr(h.data_at), name);
  std::uint64_t nodes = 0;
  if (h.format == Format::kBinary) {
    nodes = read_binary_tree(in, sink);
  } else {
    const std::size_t value_size = value_bytes(h.id);
    if (value_size == 0) {
      throw InputError(name + ": tree type '" + h.id +
                       "' cannot be read (known: OcTree, ColorOcTree, OcTreeStamped)");
    }
    const double p = options.occupancy_threshold;
    nodes = read_full_tree(in, sink, value_size, std::log(p / (1.0 - p)));
  }
  if (nodes != h.size) {
    throw InputError(name + ": the header says size " + std::to_string(h.size) +
                     " but the tree has " + std::to_string(nodes) + " nodes");
  }
  OctoMap map = sink.finish(nodes);
  map.tree_type = h.id;
  map.resolution_m = h.resolution_m;
  return map;
}

OctoMap read_octomap(const fs::path& file, const files::Reach& reach, const std::string& name,
                     const OctoMapReadOptions& options) {
  if (!reach.contains(file)) {
    throw InputError(name + ": outside the folders the world may read (" + reach.describe() +
                     "); --allow-dir adds one");
  }
  const std::string bytes = files::read_input_file(file, kMaxOctoMapFileBytes, name);
  return parse_octomap(bytes, name, options);
}

namespace {

// An OcTree built top-down from a classification of its cubes (liboctomap builds trees from
// scans, one cell at a time; a map's free space would cost its volume). Only the root needs
// the protected members.
class TreeBuilder : public octomap::OcTree {
 public:
  explicit TreeBuilder(double resolution_m) : OcTree(resolution_m) {}
  octomap::OcTreeNode* make_root() {
    root = new octomap::OcTreeNode();
    tree_size = 1;
    size_changed = true;
    return root;
  }
};

enum class CubeClass { kOutside, kFree, kOccupied, kMixed };

// What the columns hold in a cube of grid cells [lo, lo + n) per axis (`lo` may be negative
// and the cube reach past the grid): nothing of the grid, all free, all occupied, or a mix.
// With `floor`, the cells are the grid's over one layer of occupied cells (the floor plane
// under the map), which is z = 0.
CubeClass classify(const ColumnOccupancy& cols, bool floor, const std::array<std::int64_t, 3>& lo,
                   std::int64_t n) {
  const std::int64_t below = floor ? 1 : 0;
  const std::array<std::int64_t, 3> size{cols.nx(), cols.ny(), cols.nz() + below};
  bool inside = true;
  for (std::size_t k = 0; k < 3; ++k) {
    if (lo[k] + n <= 0 || lo[k] >= size[k]) return CubeClass::kOutside;
    inside = inside && lo[k] >= 0 && lo[k] + n <= size[k];
  }
  if (!inside) return CubeClass::kMixed;
  const std::int64_t z0 = lo[2], z1 = lo[2] + n;
  bool any_free = false, any_occupied = false;
  for (std::int64_t y = lo[1]; y < lo[1] + n; ++y) {
    for (std::int64_t x = lo[0]; x < lo[0] + n; ++x) {
      std::int64_t covered = floor && z0 == 0 ? 1 : 0;  // cells of [z0, z1) occupied
      for (const ColumnRun& r : cols.column(std::int32_t(x), std::int32_t(y))) {
        const std::int64_t b = r.z_begin + below, e = r.z_end + below;
        if (e <= z0) continue;
        if (b >= z1) break;
        covered += std::min(e, z1) - std::max(b, z0);
      }
      any_occupied = any_occupied || covered > 0;
      any_free = any_free || covered < n;
      if (any_free && any_occupied) return CubeClass::kMixed;
    }
  }
  return any_occupied ? CubeClass::kOccupied : CubeClass::kFree;
}

}  // namespace

void write_octomap(const fs::path& file, const ColumnOccupancy& columns,
                   const OctoMapWriteOptions& options) {
  const std::string ext = files::extension_of(file);
  if (ext != ".bt" && ext != ".ot") {
    throw InputError(file.string() + ": an OctoMap is written as .bt or .ot");
  }
  std::string bytes;
  try {
    bytes = octomap_bytes(columns, ext == ".bt", options);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  write_file_atomic(file, bytes);
}

std::string octomap_bytes(const ColumnOccupancy& columns, bool binary,
                          const OctoMapWriteOptions& options) {
  GridSpec g = columns.spec();
  if (!(g.resolution_m >= 1e-4 && g.resolution_m <= 100.0)) {
    std::ostringstream os;
    os << "an OctoMap's resolution must be in [0.0001, 100] m (as its readers take it), not "
       << g.resolution_m << " m";
    throw InputError(os.str());
  }
  if (options.floor) {
    g.origin_m.z() -= g.resolution_m;
    ++g.size_cells[2];
  }
  // The tree key of cell 0 on each axis: the lattice cell holding its centre.
  std::array<std::int64_t, 3> key0{};
  for (int k = 0; k < 3; ++k) {
    const double c = std::floor((g.origin_m[k] + 0.5 * g.resolution_m) / g.resolution_m);
    const double k0 = c + kKeyOrigin, k1 = k0 + g.size_cells[std::size_t(k)];
    if (!(k0 >= 0 && k1 <= kTreeCells)) {
      std::ostringstream os;
      os << "the map's "
         << "xyz"[k] << " cells span keys [" << k0 << ", " << k1
         << ") of an OctoMap's [0, 65536) at " << g.resolution_m
         << " m (a map within 32768 cells of the origin on every axis)";
      throw InputError(os.str());
    }
    key0[std::size_t(k)] = std::int64_t(k0);
  }
  TreeBuilder tree(g.resolution_m);
  const float occupied = tree.getClampingThresMaxLog(), free = tree.getClampingThresMinLog();
  // Depth-first: each node's children classified, mixed ones refined; stack of at most
  // 16 levels x 8 children.
  struct Item {
    octomap::OcTreeNode* node;
    KeyCube cube;
  };
  std::vector<Item> stack{{tree.make_root(), KeyCube{}}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < 8; ++i) {
      const KeyCube c = it.cube.child(i);
      const std::array<std::int64_t, 3> lo{c.origin[0] - key0[0], c.origin[1] - key0[1],
                                           c.origin[2] - key0[2]};
      const CubeClass cls = classify(columns, options.floor, lo, c.size());
      if (cls == CubeClass::kOutside) continue;
      octomap::OcTreeNode* child = tree.createNodeChild(it.node, i);
      if (cls == CubeClass::kMixed) {
        stack.push_back({child, c});
      } else {
        child->setLogOdds(cls == CubeClass::kOccupied ? occupied : free);
      }
    }
  }
  tree.updateInnerOccupancy();
  // The header as liboctomap writes it (but the resolution to the last digit), then its
  // writer of the data: its own header writers print " done." on stderr (Debian builds it
  // with its debug output on).
  std::ostringstream bytes;
  bytes.precision(17);
  bytes << (binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file")
        << "\n# (written by groundstar)\nid " << tree.getTreeType() << "\nsize " << tree.size()
        << "\nres " << tree.getResolution() << "\ndata\n";
  if (binary) {
    tree.writeBinaryData(bytes);
  } else {
    tree.writeData(bytes);
  }
  if (!bytes) throw InputError("liboctomap could not write the tree");
  return bytes.str();
}

}  // namespace groundstar::worlds
