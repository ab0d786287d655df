// `groundstar export`: a scene as the maps other tools read: a synthetic scan of its surfaces
// as a point cloud (.pcd), for trying clouds on scenes whose answer is known, its
// voxelisation as an OctoMap (.bt, .ot) for octovis, MoveIt and octomap_server, or the top of
// each column as an elevation raster (.tif, .asc) for GIS tools.

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/worlds/octomap.hpp"
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/raster.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

struct ExportArgs {
  std::string scene, output;
  std::uint64_t seed = 1;              // a generated scene's
  double points_per_m2 = 400.0;        // scan density
  double noise_m = 0.0;                // Gaussian noise per coordinate
  std::uint64_t scan_seed = 1;         // the scan's own random draws
  bool floor = true;                   // scan the floor plane too
  std::optional<double> resolution_m;  // an OctoMap's cells
  int threads = 0;
  std::vector<std::string> allow_dirs;
  bool mkdir = false;
};

// The scene's voxelisation as an OctoMap (its floor plane a layer of occupied cells), or the
// top of each of its columns as an elevation raster.
int export_cells(const ExportArgs& args, const worlds::World& world, bool raster) {
  worlds::VoxelizeOptions vo;
  vo.threads = args.threads;
  const worlds::ColumnOccupancy columns = worlds::voxelize_columns(world, vo);
  const auto& n = columns.spec().size_cells;
  if (raster) {
    worlds::RasterWriteOptions ro;
    ro.floor = world.floor;
    worlds::write_raster(args.output, columns, ro);
    std::printf("export   %s: the tops of %d x %d columns at %g m -> %s\n", world.source.c_str(),
                n[0], n[1], columns.spec().resolution_m, args.output.c_str());
    return int(kExitOk);
  }
  worlds::OctoMapWriteOptions wo;
  wo.floor = world.floor;
  worlds::write_octomap(args.output, columns, wo);
  std::printf("export   %s: %llu occupied cells of %d x %d x %d at %g m%s -> %s\n",
              world.source.c_str(), static_cast<unsigned long long>(columns.count_occupied()), n[0],
              n[1], n[2], columns.spec().resolution_m, world.floor ? " (and the floor)" : "",
              args.output.c_str());
  return int(kExitOk);
}

}  // namespace

Runner add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a scene as a point cloud (.pcd: a synthetic scan of its surfaces), an OctoMap "
      "(.bt, .ot: its voxelisation) or an elevation raster (.tif, .asc: its columns' tops)");
  cmd->add_option("scene", args->scene, kSceneHelp)->required();
  cmd->add_option("-o,--output", args->output, "The map to write: FILE.pcd, .bt, .ot, .tif or .asc")
      ->required();
  cmd->add_option("--seed", args->seed, "Seed of a built-in (generated) scene (default 1)")
      ->check(seed_validator());
  cmd->add_option("--points-per-m2", args->points_per_m2,
                  "Mean scan density on every surface (default 400: 4 points per 5 cm cell)");
  cmd->add_option("--noise-m", args->noise_m,
                  "Gaussian noise on each coordinate, metres (default 0)");
  cmd->add_option("--scan-seed", args->scan_seed, "Seed of the scan's random draws (default 1)")
      ->check(seed_validator());
  cmd->add_flag("!--no-floor", args->floor, "Leave the floor plane out of the scan");
  cmd->add_option("--resolution", args->resolution_m,
                  "OctoMap, raster: cell size, metres (default: the scene's map resolution)");
  cmd->add_option("--threads", args->threads,
                  "OctoMap, raster: voxeliser threads (default 0: all cores)")
      ->check(CLI::Range(0, 1024));
  add_allow_dir_option(*cmd, args->allow_dirs);
  add_mkdir_flag(*cmd, args->mkdir);
  return [args]() {
    OutputPlan outputs(args->mkdir);
    outputs.add_input(args->scene);
    const std::string ext = files::extension_of(args->output);
    const bool raster = ext == ".tif" || ext == ".tiff" || ext == ".asc";
    if (ext != ".pcd" && ext != ".bt" && ext != ".ot" && !raster) {
      throw InputError("-o " + args->output +
                       ": expected FILE.pcd (a binary PCD cloud), FILE.bt or FILE.ot (an "
                       "OctoMap), FILE.tif or FILE.asc (an elevation raster)");
    }
    outputs.add_output(args->output, "-o");
    if (!(args->points_per_m2 > 0.0 && args->points_per_m2 <= 1e7)) {
      std::ostringstream os;
      os << "--points-per-m2 = " << args->points_per_m2 << ": must be in (0, 1e7]";
      throw InputError(os.str());
    }
    if (!(args->noise_m >= 0.0 && args->noise_m <= 10.0)) {
      std::ostringstream os;
      os << "--noise-m = " << args->noise_m << ": must be in [0, 10] m";
      throw InputError(os.str());
    }
    worlds::LoadOptions lo;
    lo.seed = args->seed;
    lo.resolution_m = args->resolution_m;
    lo.allowed_dirs.assign(args->allow_dirs.begin(), args->allow_dirs.end());
    const worlds::World world = worlds::load_world(args->scene, lo);
    for (const auto& f : world.input_files) outputs.add_input(f);
    if (ext != ".pcd") return export_cells(*args, world, raster);
    worlds::SurfaceSampleOptions so;
    so.points_per_m2 = args->points_per_m2;
    so.noise_m = args->noise_m;
    so.seed = args->scan_seed;
    so.floor = args->floor;
    std::vector<Eigen::Vector3f> points = worlds::sample_surface(world, so);
    // A cloud of a cloud world: its own points, then the scan of its triangles.
    std::vector<Eigen::Vector3f> cloud = world.points;
    cloud.insert(cloud.end(), points.begin(), points.end());
    if (cloud.empty()) throw InputError(world.source + ": nothing to scan (no surfaces)");
    worlds::write_pcd(args->output, cloud);
    std::printf("export   %s: %zu points (%g per m^2, noise %g m) -> %s\n", world.source.c_str(),
                cloud.size(), args->points_per_m2, args->noise_m, args->output.c_str());
    return int(kExitOk);
  };
}

}  // namespace groundstar::cli
