#pragma once
// Each subcommand registers its options on the app and returns the exit code when run.

#include <CLI/CLI.hpp>
#include <functional>

namespace groundstar::cli {

/// Exit codes shared by every command.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,
  kExitNoPath = 2,
  kExitMissionFailed = 3,
  kExitCheckFailed = 4,  // --check found a broken invariant: a bug, never bad input
};

/// The help of every command's SCENE: what load_world() takes.
inline constexpr const char* kSceneHelp =
    "Built-in scene name, scene file (.yaml), or a map file: mesh (OBJ, STL, PLY, glTF, ...), "
    "point cloud (.pcd, .ply, .xyz, .las), OctoMap (.bt, .ot) or elevation raster (.tif, .asc)";

using Runner = std::function<int()>;
Runner add_plan_command(CLI::App& app);
Runner add_bench_command(CLI::App& app);
Runner add_sim_command(CLI::App& app);
Runner add_calibrate_command(CLI::App& app);
Runner add_validate_command(CLI::App& app);
Runner add_render_command(CLI::App& app);
Runner add_sweep_command(CLI::App& app);
Runner add_export_command(CLI::App& app);

}  // namespace groundstar::cli
