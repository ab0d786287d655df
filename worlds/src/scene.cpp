#include "groundstar/worlds/scene.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/yaml_fields.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/octomap.hpp"
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "groundstar/worlds/raster.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;
using yaml::Context;

constexpr int kMaxStairSteps = 10000;  // far beyond any real flight; bounds the mesh size

// "1.6e11" style: short, for sizes in messages.
std::string sci(double v) {
  if (v < 1e6) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  const int e = static_cast<int>(std::floor(std::log10(v)));
  double mant = v / std::pow(10.0, e);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1fe%d", mant, e);
  return buf;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string fmt(const Vec3& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

// Cells needed to cover `extent`; the tolerance keeps exact multiples (4 m at 0.5 m) from
// gaining a cell to rounding error.
double cells_for(double extent, double resolution) {
  return std::ceil(extent / resolution * (1.0 - 1e-12));
}

Vec3 to_vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

bool has(const YAML::Node& node, const char* key) {
  const YAML::Node v = node[key];
  return v && !v.IsNull();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

Vec3 positive_vec3(const YAML::Node& node, const Context& ctx, const char* key) {
  const Vec3 v = to_vec(yaml::get_vec3(node, ctx, key));
  if ((v.array() <= 0.0).any()) {
    throw InputError(ctx.where(key) + " = " + fmt(v) + ": every component must be > 0");
  }
  return v;
}

double positive(const YAML::Node& node, const Context& ctx, const char* key) {
  const double v = yaml::get_double(node, ctx, key);
  yaml::require_positive(v, ctx, key);
  return v;
}

// Scenes give sizes as [nx, ny, nz] integers.
std::array<std::int32_t, 3> get_size_cells(const YAML::Node& node, const Context& ctx,
                                           const char* key) {
  const YAML::Node v = yaml::require(node, ctx, key);
  if (!v.IsSequence() || v.size() != 3) {
    throw InputError(ctx.where(key) + " = " + yaml::describe(v) + ": expected [nx, ny, nz]");
  }
  std::array<std::int32_t, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    long long n = 0;
    if (!v[i].IsScalar() || !YAML::convert<long long>::decode(v[i], n)) {
      throw InputError(ctx.where(key) + " = " + yaml::describe(v) + ": expected whole numbers");
    }
    if (n < 1 || n > INT32_MAX) {
      throw InputError(ctx.where(key) + " = " + yaml::describe(v) +
                       ": each size must be between 1 and 2147483647");
    }
    out[i] = static_cast<std::int32_t>(n);
  }
  return out;
}

// Throws, saying how large the grid is, unless it fits in `max_cells`. The sizes are doubles:
// the product of three int32 sizes overflows 64 bits (GridSpec::cell_count() wraps, so
// [4194304, 4194304, 1048576] counted 0 cells and passed), and a resolution override may ask
// for more than INT32_MAX cells a side, which the message must report truly, not clamped.
void check_cell_counts(const std::array<double, 3>& n, std::uint64_t max_cells,
                       const std::string& source, const std::string& hint) {
  const double cells = n[0] * n[1] * n[2];
  // UINT64_MAX means "no limit yet" (load_world checks after a resolution override).
  if (max_cells == UINT64_MAX) return;
  // Whole numbers while they fit an int32 size; beyond that (only from an override) "1.0e10".
  const auto size = [](double v) {
    return v <= double(INT32_MAX) ? std::to_string(static_cast<long long>(v)) : sci(v);
  };
  const std::string map_of =
      source + ": map of " + size(n[0]) + " x " + size(n[1]) + " x " + size(n[2]) + " cells";
  // Maps are sparse, so the volume is not what costs: each (x, y) column does (4 bytes, plus
  // its runs), so the columns are the real limit.
  const double columns = n[0] * n[1];
  if (columns > double(kMaxColumns)) {
    throw InputError(map_of + " has " + sci(columns) + " columns, which exceeds the limit of " +
                     sci(double(kMaxColumns)) + " columns; " + hint);
  }
  if (cells <= double(max_cells)) return;
  // Bytes as VoxelGrid stores them: each x row padded to whole 64-bit words.
  const double bytes = 8.0 * std::ceil(n[0] / 64.0) * n[1] * n[2];
  const double gib = bytes / double(1ull << 30);
  char gib_text[32];
  if (gib < 1e6) {
    std::snprintf(gib_text, sizeof gib_text, "%.1f", gib);
  } else {
    std::snprintf(gib_text, sizeof gib_text, "%s", sci(gib).c_str());
  }
  throw InputError(map_of + " (" + sci(cells) + " cells, " + gib_text +
                   " GiB as a dense bit grid) exceeds the limit of " + sci(double(max_cells)) +
                   " cells; " + hint);
}

void check_grid_size(const GridSpec& g, std::uint64_t max_cells, const std::string& source,
                     const std::string& hint) {
  check_cell_counts({double(g.size_cells[0]), double(g.size_cells[1]), double(g.size_cells[2])},
                    max_cells, source, hint);
}

void check_inside(const std::optional<Vec3>& p, const GridSpec& g, const std::string& where) {
  if (!p) return;
  const Aabb b = g.bounds();
  if (b.contains(*p)) return;
  throw InputError(where + " = " + fmt(*p) + ": outside the map (x " + fmt(b.min.x()) + ".." +
                   fmt(b.max.x()) + ", y " + fmt(b.min.y()) + ".." + fmt(b.max.y()) + ", z " +
                   fmt(b.min.z()) + ".." + fmt(b.max.z()) + " m)");
}

// A path-like value (has a separator or a YAML extension) names a file relative to the scene.
bool looks_like_path(const std::string& s) {
  const std::string ext = files::extension_of(fs::path(s));
  return s.find('/') != std::string::npos || ext == ".yaml" || ext == ".yml";
}

// The files one scene file reads: what it may reach, and each mesh file once however often it
// is named (YAML aliases repeat an item: 20 aliases of one 35 MB mesh parsed it 20 times).
class SceneFiles {
 public:
  explicit SceneFiles(files::Reach reach) : reach_(std::move(reach)) {}
  const files::Reach& reach() const { return reach_; }

  // Whether an item placing `path` exactly so was seen before: a copy adds no surface (the
  // same triangles in the same place voxelise to the same cells, solid or not), so it is
  // dropped. 20 aliases of one 35 MB mesh took 50 s and 3.4 GB, parsed once or not.
  bool repeats(const fs::path& path, const MeshTransform& t, bool solid) {
    const fs::path key = canonical(path);
    if (key.empty()) return false;
    const auto same = [&](const Placement& p) {
      return p.file == key && p.solid == solid && p.t.scale == t.scale &&
             p.t.up_axis == t.up_axis && p.t.rotation_deg == t.rotation_deg &&
             p.t.translation_m == t.translation_m;
    };
    if (std::any_of(placed_.begin(), placed_.end(), same)) return true;
    placed_.push_back({key, t, solid});
    return false;
  }

  // The file's triangles as the file holds them; counts them against kMaxWorldTriangles.
  // Counts a cloud's points against kMaxCloudPoints for the whole scene.
  void count_points(std::size_t n, const std::string& where) {
    points_ += n;
    if (points_ > kMaxCloudPoints) {
      throw InputError(where + ": the scene's clouds hold " + std::to_string(points_) +
                       " points with this one, over the limit of " +
                       std::to_string(kMaxCloudPoints));
    }
  }

  const TriangleMesh& mesh(const fs::path& path, const std::string& where) {
    const fs::path key = canonical(path);
    auto it = std::find_if(meshes_.begin(), meshes_.end(),
                           [&](const auto& m) { return !key.empty() && m.first == key; });
    if (it == meshes_.end()) {
      meshes_.emplace_back(key, read_mesh_triangles(path, reach_, path.string()));
      it = std::prev(meshes_.end());
    }
    triangles_ += it->second.triangles.size();
    if (triangles_ > kMaxWorldTriangles) {
      throw InputError(where + ": the scene's meshes hold " + std::to_string(triangles_) +
                       " triangles with this one, over the limit of " +
                       std::to_string(kMaxWorldTriangles));
    }
    return it->second;
  }

 private:
  // The file's one name (links followed), computed once per name; empty if it has none.
  const fs::path& canonical(const fs::path& path) {
    for (const auto& [as_named, key] : names_) {
      if (as_named == path) return key;
    }
    std::error_code ec;
    fs::path key = fs::canonical(path, ec);
    names_.emplace_back(path, ec ? fs::path() : std::move(key));
    return names_.back().second;
  }

  struct Placement {
    fs::path file;
    MeshTransform t;
    bool solid;
  };
  files::Reach reach_;
  std::vector<std::pair<fs::path, TriangleMesh>> meshes_;
  std::vector<Placement> placed_;
  std::vector<std::pair<fs::path, fs::path>> names_;  // as named -> canonical
  std::size_t triangles_ = 0;
  std::size_t points_ = 0;
};

// `written` in field `where` of `scene_file`: inside the scene's reach and a readable
// regular file, or an InputError saying what is there instead.
fs::path scene_input(const SceneFiles& sf, const fs::path& scene_file, const std::string& written,
                     const std::string& where) {
  const fs::path path = sf.reach().resolve(scene_file, written, where);
  const std::string why = files::why_unreadable(path);
  if (!why.empty()) {
    throw InputError(where + " = '" + files::echo(written) + "': cannot open file (" + why + ": " +
                     files::echo(path.string()) + ")");
  }
  return path;
}

// A mesh or cloud item's placement: scale, up axis, translation, rotation.
MeshTransform parse_transform(const YAML::Node& item, const Context& ctx) {
  MeshTransform t;
  const YAML::Node scale = item["scale"];
  if (scale && !scale.IsNull()) {
    if (scale.IsSequence()) {
      t.scale = to_vec(yaml::get_vec3(item, ctx, "scale"));
    } else {
      t.scale = Vec3::Constant(yaml::get_double(item, ctx, "scale"));
    }
    if ((t.scale.array() <= 0.0).any()) {
      throw InputError(ctx.where("scale") + " = " + yaml::describe(scale) + ": must be > 0");
    }
  }
  const std::string up = yaml::get_string(item, ctx, "up_axis", "z");
  if (up == "z" || up == "Z") {
    t.up_axis = UpAxis::kZ;
  } else if (up == "y" || up == "Y") {
    t.up_axis = UpAxis::kY;
  } else {
    throw InputError(ctx.where("up_axis") + " = '" + up + "': expected z or y");
  }
  if (has(item, "translation_m"))
    t.translation_m = to_vec(yaml::get_vec3(item, ctx, "translation_m"));
  if (has(item, "rotation_deg")) t.rotation_deg = to_vec(yaml::get_vec3(item, ctx, "rotation_deg"));
  return t;
}

}  // namespace

void check_cloud_options(const CloudOptions& o,
                         const std::function<std::string(const char* field)>& where) {
  if (o.min_points < 1 || o.min_points > 1000000) {
    throw InputError(where("min_points") + " = " + std::to_string(o.min_points) +
                     ": must be from 1 to 10^6");
  }
  if (!(o.fill_depth_m >= 0.0)) {
    throw InputError(where("fill_depth_m") + " = " + fmt(o.fill_depth_m) +
                     ": must be >= 0 (0: no fill)");
  }
  if (!(o.height_tolerance_m >= 0.0 && o.height_tolerance_m < 10.0)) {
    throw InputError(where("height_tolerance_m") + " = " + fmt(o.height_tolerance_m) +
                     ": must be from 0 to 10 m");
  }
  if (!(o.voxel_filter_m >= 0.0 && o.voxel_filter_m <= 100.0)) {
    throw InputError(where("voxel_filter_m") + " = " + fmt(o.voxel_filter_m) +
                     ": must be from 0 (no filter) to 100 m");
  }
}

namespace {

// A point cloud item: the file's points placed, and how they become cells.
void parse_cloud_item(const YAML::Node& item, const Context& ctx, const fs::path& path,
                      const std::string& file, SceneFiles& sf, World& world) {
  yaml::require_keys(
      item, ctx,
      {"file", "scale", "up_axis", "translation_m", "rotation_deg", "min_points", "fill",
       "fill_depth_m", "height_tolerance_m", "skip_invalid", "voxel_filter_m"});
  const MeshTransform t = parse_transform(item, ctx);
  CloudOptions co;
  const int min_points = yaml::get_int(item, ctx, "min_points", 1);
  if (min_points < 1 || min_points > 1000000) {
    throw InputError(ctx.where("min_points") + " = " + std::to_string(min_points) +
                     ": must be from 1 to 10^6");
  }
  co.min_points = std::uint32_t(min_points);
  const std::string fill = yaml::get_string(item, ctx, "fill", "below");
  if (fill != "below" && fill != "none") {
    throw InputError(ctx.where("fill") + " = '" + files::echo(fill) +
                     "': expected below (solid under each surface) or none");
  }
  if (has(item, "fill_depth_m")) {
    if (fill == "none") {
      throw InputError(ctx.where("fill_depth_m") + ": only with fill: below");
    }
    co.fill_depth_m = yaml::get_double(item, ctx, "fill_depth_m");
    if (!(co.fill_depth_m > 0.0)) {
      throw InputError(ctx.where("fill_depth_m") + " = " + fmt(co.fill_depth_m) + ": must be > 0");
    }
  }
  if (fill == "none") co.fill_depth_m = 0.0;
  co.height_tolerance_m = yaml::get_double(item, ctx, "height_tolerance_m", 0.0);
  co.voxel_filter_m = yaml::get_double(item, ctx, "voxel_filter_m", 0.0);
  check_cloud_options(co, [&](const char* field) { return ctx.where(field); });
  PointCloudReadOptions ro;
  ro.skip_invalid = yaml::get_bool(item, ctx, "skip_invalid", false);
  PointCloud cloud;
  try {
    cloud = read_point_cloud(path, sf.reach(), path.string(), ro);
    place_points(cloud.points, t, path.string());
    if (co.voxel_filter_m > 0.0) {
      cloud.points = voxel_filter(cloud.points, co.voxel_filter_m, path.string());
    }
  } catch (const InputError& e) {
    throw InputError(ctx.where("file") + " = '" + files::echo(file) + "': " + e.what());
  }
  sf.count_points(cloud.points.size(), ctx.where("file"));
  world.add_points(cloud.points, ctx.file + ": " + ctx.path + " (" + path.filename().string() + ")",
                   co.min_points, co.fill_depth_m, co.height_tolerance_m);
}

// Moves blocks by `t`; a block placed beyond 1e7 m is refused (as a mesh's vertex).
void place_blocks(std::vector<VoxelBlock>& blocks, const Vec3& t, const std::string& name) {
  for (VoxelBlock& b : blocks) {
    const Vec3 lo = b.min_m.cast<double>() + t, hi = b.max_m.cast<double>() + t;
    if (!(lo.array().abs() <= 1e7).all() || !(hi.array().abs() <= 1e7).all()) {
      throw InputError(name + ": a block placed beyond 1e7 m");
    }
    b.min_m = lo.cast<float>();
    b.max_m = hi.cast<float>();
  }
}

// An OctoMap item: its occupied (and unknown) blocks, moved by translation_m; an OctoMap's
// cells stay axis-aligned, so it takes no rotation, scale or up axis.
void parse_octomap_item(const YAML::Node& item, const Context& ctx, const fs::path& path,
                        const std::string& file, SceneFiles& sf, World& world) {
  yaml::require_keys(item, ctx, {"file", "translation_m", "unknown", "occupancy_threshold"});
  OctoMapReadOptions ro;
  const std::string unknown = yaml::get_string(item, ctx, "unknown", "occupied");
  const auto u = parse_unknown_space(unknown);
  if (!u) {
    throw InputError(ctx.where("unknown") + " = '" + files::echo(unknown) +
                     "': expected occupied or free");
  }
  ro.unknown = *u;
  ro.occupancy_threshold = yaml::get_double(item, ctx, "occupancy_threshold", 0.5);
  if (!(ro.occupancy_threshold > 0.0 && ro.occupancy_threshold < 1.0)) {
    throw InputError(ctx.where("occupancy_threshold") + " = " + fmt(ro.occupancy_threshold) +
                     ": must be in (0, 1)");
  }
  const Vec3 t = has(item, "translation_m") ? to_vec(yaml::get_vec3(item, ctx, "translation_m"))
                                            : Vec3::Zero();
  OctoMap map;
  try {
    map = read_octomap(path, sf.reach(), path.string(), ro);
    place_blocks(map.blocks, t, path.string());
  } catch (const InputError& e) {
    throw InputError(ctx.where("file") + " = '" + files::echo(file) + "': " + e.what());
  }
  world.blocks.insert(world.blocks.end(), map.blocks.begin(), map.blocks.end());
}

// Moves a height field by `t` (a DEM's UTM coordinates into a local frame).
void place_field(HeightField& f, const Vec3& t) {
  f.x0_m += t.x();
  f.y0_m += t.y();
  for (float& z : f.z_m) z = float(double(z) + t.z());
}

// An elevation raster item: a ground surface, solid below, moved by translation_m.
void parse_raster_item(const YAML::Node& item, const Context& ctx, const fs::path& path,
                       const std::string& file, SceneFiles& sf, World& world) {
  yaml::require_keys(item, ctx, {"file", "translation_m", "band"});
  RasterReadOptions ro;
  ro.band = yaml::get_int(item, ctx, "band", 1);
  if (ro.band < 1 || ro.band > 65535) {
    throw InputError(ctx.where("band") + " = " + std::to_string(ro.band) + ": must be >= 1");
  }
  const Vec3 t = has(item, "translation_m") ? to_vec(yaml::get_vec3(item, ctx, "translation_m"))
                                            : Vec3::Zero();
  HeightField f;
  try {
    f = read_raster(path, sf.reach(), path.string(), ro);
  } catch (const InputError& e) {
    throw InputError(ctx.where("file") + " = '" + files::echo(file) + "': " + e.what());
  }
  place_field(f, t);
  f.source = ctx.file + ": " + ctx.path + " (" + path.filename().string() + ")";
  world.fields.push_back(std::move(f));
}

void parse_mesh_item(const YAML::Node& item, const Context& ctx, const fs::path& scene_file,
                     SceneFiles& sf, World& world) {
  // Every key a mesh or a cloud item may have; which it is depends on the file, read next.
  yaml::require_keys(item, ctx,
                     {"file", "scale", "up_axis", "translation_m", "rotation_deg", "solid",
                      "min_points", "fill", "fill_depth_m", "height_tolerance_m", "skip_invalid",
                      "voxel_filter_m", "unknown", "occupancy_threshold", "band"});
  const std::string file = yaml::get_string(item, ctx, "file");
  const fs::path path = scene_input(sf, scene_file, file, ctx.where("file"));
  world.input_files.push_back(path);
  if (is_point_cloud_file(path)) {
    parse_cloud_item(item, ctx, path, file, sf, world);
    return;
  }
  if (is_octomap_file(path)) {
    parse_octomap_item(item, ctx, path, file, sf, world);
    return;
  }
  if (is_raster_file(path)) {
    parse_raster_item(item, ctx, path, file, sf, world);
    return;
  }
  yaml::require_keys(item, ctx,
                     {"file", "scale", "up_axis", "translation_m", "rotation_deg", "solid"});
  const MeshTransform t = parse_transform(item, ctx);
  const bool solid = yaml::get_bool(item, ctx, "solid", true);
  if (sf.repeats(path, t, solid)) return;

  TriangleMesh mesh;
  try {
    MeshLoadStats stats;
    mesh = prepare_mesh(sf.mesh(path, ctx.where("file")), t, path.string(), stats);
  } catch (const InputError& e) {
    throw InputError(ctx.where("file") + " = '" + files::echo(file) + "': " + e.what());
  }
  world.add_part(mesh, ctx.file + ": " + ctx.path + " (" + path.filename().string() + ")", solid);
}

void parse_box(const YAML::Node& node, const Context& ctx, const std::string& source,
               World& world) {
  yaml::require_keys(node, ctx, {"center_m", "size_m", "min_m", "max_m", "yaw_deg"});
  BoxSpec spec;
  const bool centre_form = has(node, "center_m") || has(node, "size_m");
  const bool corner_form = has(node, "min_m") || has(node, "max_m");
  if (centre_form == corner_form) {
    throw InputError(ctx.where() + ": give either center_m + size_m or min_m + max_m");
  }
  if (centre_form) {
    spec.center_m = to_vec(yaml::get_vec3(node, ctx, "center_m"));
    spec.size_m = positive_vec3(node, ctx, "size_m");
  } else {
    const Vec3 lo = to_vec(yaml::get_vec3(node, ctx, "min_m"));
    const Vec3 hi = to_vec(yaml::get_vec3(node, ctx, "max_m"));
    if ((hi.array() <= lo.array()).any()) {
      throw InputError(ctx.where("max_m") + " = " + fmt(hi) + ": must exceed min_m = " + fmt(lo) +
                       " on every axis");
    }
    spec.center_m = 0.5 * (lo + hi);
    spec.size_m = hi - lo;
  }
  spec.yaw_deg = yaml::get_double(node, ctx, "yaw_deg", 0.0);
  world.add_box(spec.center_m, spec.size_m, spec.yaw_deg * std::numbers::pi / 180.0, source);
}

void parse_ramp(const YAML::Node& node, const Context& ctx, const std::string& source,
                World& world) {
  yaml::require_keys(node, ctx, {"origin_m", "length_m", "width_m", "height_m", "yaw_deg"});
  RampSpec spec;
  spec.origin_m = to_vec(yaml::get_vec3(node, ctx, "origin_m"));
  spec.length_m = positive(node, ctx, "length_m");
  spec.width_m = positive(node, ctx, "width_m");
  spec.height_m = positive(node, ctx, "height_m");
  spec.yaw_deg = yaml::get_double(node, ctx, "yaw_deg", 0.0);
  world.add_part(make_ramp(spec), source, true);
}

void parse_stairs(const YAML::Node& node, const Context& ctx, const std::string& source,
                  World& world) {
  yaml::require_keys(node, ctx,
                     {"origin_m", "steps", "step_height_m", "step_depth_m", "width_m", "yaw_deg"});
  StairsSpec spec;
  spec.origin_m = to_vec(yaml::get_vec3(node, ctx, "origin_m"));
  yaml::require(node, ctx, "steps");
  spec.steps = yaml::get_int(node, ctx, "steps", 0);
  if (spec.steps < 1 || spec.steps > kMaxStairSteps) {
    throw InputError(ctx.where("steps") + " = " + std::to_string(spec.steps) +
                     ": must be between 1 and " + std::to_string(kMaxStairSteps));
  }
  spec.step_height_m = positive(node, ctx, "step_height_m");
  spec.step_depth_m = positive(node, ctx, "step_depth_m");
  spec.width_m = positive(node, ctx, "width_m");
  spec.yaw_deg = yaml::get_double(node, ctx, "yaw_deg", 0.0);
  world.add_part(make_stairs(spec), source, true);
}

void parse_primitive_item(const YAML::Node& item, const Context& ctx, World& world) {
  yaml::require_keys(item, ctx, {"box", "ramp", "stairs"});
  if (item.size() != 1) {
    std::string kinds;
    for (const auto& kv : item)
      kinds += (kinds.empty() ? "" : " and ") + kv.first.as<std::string>();
    throw InputError(ctx.where() + " has " + (kinds.empty() ? std::string("nothing") : kinds) +
                     ": each item must have exactly one of box, ramp, stairs");
  }
  const std::string kind = item.begin()->first.as<std::string>();
  const YAML::Node body = item.begin()->second;
  const std::string source = ctx.file + ": " + ctx.path + " (" + kind + ")";
  const Context c = ctx.child(kind);
  if (kind == "box") {
    parse_box(body, c, source, world);
  } else if (kind == "ramp") {
    parse_ramp(body, c, source, world);
  } else {
    parse_stairs(body, c, source, world);
  }
}

// Sequences are optional; a present one must really be a list.
YAML::Node optional_list(const YAML::Node& root, const Context& ctx, const char* key) {
  const YAML::Node v = root[key];
  if (!v || v.IsNull()) return {};
  if (!v.IsSequence()) {
    throw InputError(ctx.where(key) + " = " + yaml::describe(v) + ": expected a list");
  }
  return v;
}

// A fitted grid's origin moves down (growing by a cell where it moved) onto the lattice its
// geometry lies on: a voxel map's blocks' corners (the tree's lattice, wherever translation_m
// put it), so each cell is one of the tree's leaves; a raster sampled at the resolution on
// its samples, so each column holds one quad of its surface (a kerb between two samples in one
// column, not two). The floor plane keeps its height: z moves only without one, for blocks.
void snap_to_lattice(const World& world, GridSpec& g) {
  const double r = g.resolution_m;
  Vec3 on;       // a point of the lattice
  int axes = 2;  // the axes it fixes
  if (!world.blocks.empty()) {
    on = world.blocks[0].min_m.cast<double>();
    axes = world.floor ? 2 : 3;
  } else if (!world.fields.empty() && std::abs(world.fields[0].dx_m - r) < 1e-9 * r &&
             std::abs(world.fields[0].dy_m - r) < 1e-9 * r) {
    on = Vec3(world.fields[0].x0_m, world.fields[0].y0_m, 0.0);
  } else {
    return;
  }
  for (int k = 0; k < axes; ++k) {
    const double snapped = on[k] + std::floor((g.origin_m[k] - on[k]) / r + 1e-6) * r;
    if (g.origin_m[k] - snapped > 1e-9 * r) {
      g.origin_m[k] = snapped;
      if (g.size_cells[std::size_t(k)] < INT32_MAX) ++g.size_cells[std::size_t(k)];
    }
  }
}

World parse_scene(const fs::path& file, std::uint64_t max_cells,
                  const std::vector<fs::path>& allowed_dirs) {
  const std::string name = file.string();
  SceneFiles sf(files::Reach::of_file(file, allowed_dirs));
  const YAML::Node root = yaml::load_file(name);
  const Context ctx{name, ""};
  // A future top-level section (e.g. dynamics/physics) is added to this list and parsed below.
  yaml::require_keys(root, ctx,
                     {"name", "map", "floor", "meshes", "primitives", "start_m", "goal_m",
                      "vehicle", "planner", "sim"});
  World world;
  world.source = name;
  world.input_files.push_back(file);
  world.name = yaml::get_string(root, ctx, "name", file.stem().string());

  const YAML::Node map = yaml::require(root, ctx, "map");
  const Context mctx = ctx.child("map");
  yaml::require_keys(map, mctx, {"resolution_m", "size_cells", "origin_m", "margin_m"});
  const double resolution = positive(map, mctx, "resolution_m");
  const bool explicit_size = has(map, "size_cells");
  if (!explicit_size && has(map, "origin_m")) {
    throw InputError(mctx.where("origin_m") + " = " + yaml::describe(map["origin_m"]) +
                     ": only allowed together with map.size_cells (a fitted map picks its origin)");
  }
  if (explicit_size && has(map, "margin_m")) {
    throw InputError(mctx.where("margin_m") + " = " + yaml::describe(map["margin_m"]) +
                     ": only used when the map is fitted; drop it or drop map.size_cells");
  }
  const double margin = yaml::get_double(map, mctx, "margin_m", 1.0);
  yaml::require_non_negative(margin, mctx, "margin_m");

  world.floor = yaml::get_bool(root, ctx, "floor", false);

  const YAML::Node meshes = optional_list(root, ctx, "meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    parse_mesh_item(meshes[i], ctx.child("meshes[" + std::to_string(i) + "]"), file, sf, world);
  }
  const YAML::Node prims = optional_list(root, ctx, "primitives");
  for (std::size_t i = 0; i < prims.size(); ++i) {
    parse_primitive_item(prims[i], ctx.child("primitives[" + std::to_string(i) + "]"), world);
  }
  if (!world.has_geometry() && !world.floor) {
    throw InputError(name + ": no geometry: add meshes, primitives or floor: true");
  }

  if (has(root, "start_m")) world.start_m = to_vec(yaml::get_vec3(root, ctx, "start_m"));
  if (has(root, "goal_m")) world.goal_m = to_vec(yaml::get_vec3(root, ctx, "goal_m"));

  const std::string vehicle = yaml::get_string(root, ctx, "vehicle", "");
  if (looks_like_path(vehicle)) {
    world.vehicle = scene_input(sf, file, vehicle, ctx.where("vehicle")).string();
    world.input_files.emplace_back(world.vehicle);
  } else {
    world.vehicle = vehicle;  // a built-in name, checked by the vehicles module
  }

  const YAML::Node planner = root["planner"];
  if (planner && !planner.IsNull()) {
    if (!planner.IsMap()) {
      throw InputError(ctx.where("planner") + " = " + yaml::describe(planner) +
                       ": expected a mapping");
    }
    world.planner_yaml = YAML::Dump(planner);
  }
  const YAML::Node sim = root["sim"];
  if (sim && !sim.IsNull()) {
    if (!sim.IsMap()) {
      throw InputError(ctx.where("sim") + " = " + yaml::describe(sim) + ": expected a mapping");
    }
    world.sim_yaml = YAML::Dump(sim);
  }

  if (explicit_size) {
    world.grid.resolution_m = resolution;
    world.grid.size_cells = get_size_cells(map, mctx, "size_cells");
    world.grid.origin_m =
        has(map, "origin_m") ? to_vec(yaml::get_vec3(map, mctx, "origin_m")) : Vec3::Zero();
  } else {
    // Fit geometry plus start and goal, so a fitted map never leaves them outside.
    Aabb b = world.geometry_bounds();
    if (world.start_m) b.extend(*world.start_m);
    if (world.goal_m) b.extend(*world.goal_m);
    if (b.empty()) {
      throw InputError(mctx.where() + ": a scene with only a floor needs map.size_cells");
    }
    world.grid = fit_grid(b, resolution, margin, name);
    snap_to_lattice(world, world.grid);
    if (world.floor) {
      // The floor lies at the map's bottom; put it under the lowest geometry, not a margin below.
      const double top = world.grid.origin_m.z() + resolution * world.grid.size_cells[2];
      world.grid.origin_m.z() = b.min.z();
      world.grid.size_cells[2] =
          static_cast<std::int32_t>(std::max(1.0, cells_for(top - b.min.z(), resolution)));
    }
  }
  check_grid_size(world.grid, max_cells, name, "use a coarser map.resolution_m");
  check_inside(world.start_m, world.grid, ctx.where("start_m"));
  check_inside(world.goal_m, world.grid, ctx.where("goal_m"));
  return world;
}

// 1, 2 or 5 times a power of ten, at least `v`. Negative powers divide, so 0.05 comes out
// as the double nearest 0.05 rather than 5 * 0.01.
double nice_ceil(double v) {
  const int e = static_cast<int>(std::floor(std::log10(v)));
  const double p = std::pow(10.0, std::abs(e));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double c = e < 0 ? m / p : m * p;
    if (c >= v * (1 - 1e-12)) return c;
  }
  return e < 0 ? 10.0 / p : 10.0 * p;
}

World load_bare_mesh(const fs::path& file, const LoadOptions& options) {
  MeshTransform t;
  t.up_axis = options.up_axis.value_or(UpAxis::kZ);
  World world;
  world.name = file.stem().string();
  world.source = file.string();
  world.input_files.push_back(file);
  world.floor = false;
  if (is_point_cloud_file(file)) {
    // A bare cloud: as `options.cloud` says (by default every point counts, and the ground
    // under each surface is solid).
    PointCloud cloud =
        read_point_cloud(file, files::Reach::of_file(file, options.allowed_dirs), file.string());
    place_points(cloud.points, t, file.string());
    const CloudOptions& co = options.cloud;
    check_cloud_options(co, [](const char* field) { return std::string("cloud.") + field; });
    if (co.voxel_filter_m > 0.0) {
      cloud.points = voxel_filter(cloud.points, co.voxel_filter_m, file.string());
    }
    world.add_points(cloud.points, file.string(), co.min_points, co.fill_depth_m,
                     co.height_tolerance_m);
    const Aabb b = world.geometry_bounds();
    world.grid = fit_grid(b, options.resolution_m.value_or(default_mesh_resolution(b)),
                          options.margin_m, file.string());
    return world;
  }
  if (is_octomap_file(file)) {
    // A bare OctoMap: unknown space occupied, at the tree's resolution unless overridden,
    // with a margin of whole cells.
    OctoMap map =
        read_octomap(file, files::Reach::of_file(file, options.allowed_dirs), file.string());
    world.blocks = std::move(map.blocks);
    const double res = options.resolution_m.value_or(map.resolution_m);
    world.grid = fit_grid(world.geometry_bounds(), res,
                          std::ceil(options.margin_m / res - 1e-9) * res, file.string());
    snap_to_lattice(world, world.grid);
    return world;
  }
  if (is_raster_file(file)) {
    // A bare raster: its heights, solid below, planned at its pixel unless overridden.
    world.fields.push_back(
        read_raster(file, files::Reach::of_file(file, options.allowed_dirs), file.string()));
    const HeightField& f = world.fields.back();
    world.grid =
        fit_grid(world.geometry_bounds(), options.resolution_m.value_or(std::min(f.dx_m, f.dy_m)),
                 options.margin_m, file.string());
    snap_to_lattice(world, world.grid);
    return world;
  }
  MeshLoadStats stats;
  world.add_part(
      prepare_mesh(read_mesh_triangles(file, files::Reach::of_file(file, options.allowed_dirs),
                                       file.string()),
                   t, file.string(), stats),
      file.string(), true);
  const Aabb b = world.mesh.bounds();
  const double res = options.resolution_m.value_or(default_mesh_resolution(b));
  world.grid = fit_grid(b, res, options.margin_m, file.string());
  return world;
}

// Keeps the origin (and so the floor) and covers at least the same extent. Returns the cell
// counts before clamping to int32, for check_cell_counts to report the true size.
std::array<double, 3> refit_resolution(GridSpec& g, double res) {
  const Vec3 extent = g.bounds().size();
  std::array<double, 3> wanted{};
  for (std::size_t i = 0; i < 3; ++i) {
    wanted[i] = std::max(1.0, cells_for(extent[static_cast<int>(i)], res));
    g.size_cells[i] = static_cast<std::int32_t>(std::min(wanted[i], double(INT32_MAX)));
  }
  g.resolution_m = res;
  return wanted;
}

}  // namespace

double default_mesh_resolution(const Aabb& bounds) {
  const double longest = bounds.size().maxCoeff();
  if (!(longest > 0.0)) return 0.01;
  return std::max(0.01, nice_ceil(longest / 256.0));
}

World load_scene_file(const fs::path& file, const std::vector<fs::path>& allowed_dirs) {
  return parse_scene(file, LoadOptions{}.max_cells, allowed_dirs);
}

World load_world(const std::string& scene, const LoadOptions& options) {
  if (options.resolution_m &&
      !(*options.resolution_m > 0.0 && std::isfinite(*options.resolution_m))) {
    throw InputError("resolution override = " + fmt(*options.resolution_m) + ": must be > 0");
  }
  World world;
  std::string hint = "use a coarser resolution";
  bool fitted_at_override = false;  // a bare mesh is fitted at the override directly
  if (is_builtin_scene(scene)) {
    world = builtin_scene(scene, BuiltinOptions{options.seed});
  } else {
    const fs::path path(scene);
    const std::string ext = files::extension_of(path);
    const std::string why = files::why_unreadable(path);
    if (why == "no such file" && ext.empty() && scene.find('/') == std::string::npos) {
      throw InputError("unknown scene '" + files::echo(scene) + "': not a built-in (" +
                       join(builtin_scene_names()) + ") and no such file");
    }
    if (!why.empty()) throw InputError(scene + ": cannot open file (" + why + ")");
    if (ext == ".yaml" || ext == ".yml") {
      // No size limit yet: a resolution override may shrink the grid first.
      world = parse_scene(path, UINT64_MAX, options.allowed_dirs);
      if (!options.resolution_m) hint = "use a coarser map.resolution_m";
    } else {
      world = load_bare_mesh(path, options);
      fitted_at_override = true;
    }
  }
  const std::string source = world.source.empty() ? scene : world.source;
  if (options.resolution_m && !fitted_at_override) {
    check_cell_counts(refit_resolution(world.grid, *options.resolution_m), options.max_cells,
                      source, hint);
  }
  check_grid_size(world.grid, options.max_cells, source, hint);
  check_inside(world.start_m, world.grid, source + ": start_m");
  check_inside(world.goal_m, world.grid, source + ": goal_m");
  return world;
}

GridSpec fit_grid(const Aabb& bounds, double resolution_m, double margin_m,
                  const std::string& source) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw InputError(source + ": resolution_m = " + fmt(resolution_m) + ": must be > 0");
  }
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) {
    throw InputError(source + ": margin_m = " + fmt(margin_m) + ": must be >= 0");
  }
  if (bounds.empty()) throw InputError(source + ": nothing to fit the map to (no geometry)");
  GridSpec g;
  g.resolution_m = resolution_m;
  g.origin_m = bounds.min - Vec3::Constant(margin_m);
  const Vec3 extent = bounds.size() + Vec3::Constant(2.0 * margin_m);
  for (int i = 0; i < 3; ++i) {
    const double n = cells_for(extent[i], resolution_m);
    if (n > double(INT32_MAX)) {
      throw InputError(source + ": map of " + sci(n) + " cells along " + "xyz"[i] +
                       " at resolution " + fmt(resolution_m) + " m; use a coarser resolution");
    }
    g.size_cells[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(std::max(1.0, n));
  }
  return g;
}

}  // namespace groundstar::worlds
