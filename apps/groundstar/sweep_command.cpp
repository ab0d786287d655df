// `groundstar sweep`: a thin layer over experiment::run_sweep / merge_sweeps (the flags
// parsed into SweepOptions, the cases listed).

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/experiment/sweep.hpp"
#include "mission.hpp"
#include "render_cli.hpp"

namespace groundstar::cli {
namespace {

struct SweepRunArgs {
  std::string file;
  std::string out;
  int jobs = 0;  // 0: every core
  std::string shard;
  std::string replays;  // "worst:N": replay videos of the N worst simulated cases
  std::string replay_size = "1280x720";
  bool list = false;  // print the cases (of the shard) and run nothing
  bool quiet = false;
  std::vector<std::string> allow_dirs;  // --allow-dir: more folders its files may lie in
  bool mkdir = false;                   // --mkdir: create -o's parent folders
};

// --replays worst:N (1 <= N <= 100) -> N. Throws InputError naming --replays and the value.
std::size_t parse_replays(const std::string& text) {
  const std::string prefix = "worst:";
  const std::string n = text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : "";
  if (n.empty() || n.size() > 3 || n.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(n) < 1 || std::stoul(n) > 100) {
    throw InputError("--replays = '" + text + "': expected worst:N with N from 1 to 100");
  }
  return std::stoul(n);
}

int run(const SweepRunArgs& args) {
  // Everything is checked before anything is written.
  const experiment::SweepSpec spec = experiment::load_sweep_file(args.file, args.allow_dirs);
  experiment::SweepOptions options;
  options.shard =
      args.shard.empty() ? experiment::SweepShard{} : experiment::parse_shard(args.shard);
  if (!args.replays.empty()) {
    options.replays = parse_replays(args.replays);
    if (!spec.sim) {
      throw InputError("--replays " + args.replays + ": sweep '" + spec.name +
                       "' does not simulate (sim: false); nothing to replay");
    }
    std::tie(options.replay_width, options.replay_height) =
        parse_size(args.replay_size, "--replay-size");
  }
  if (args.list) {
    std::size_t n = 0;
    for (const experiment::SweepCase& c : spec.cases) {
      if (!options.shard.contains(c.hash)) continue;
      std::printf("%6zu %s %s\n", c.index, c.id.c_str(), c.label.c_str());
      ++n;
    }
    std::printf("%zu of %zu cases in sweep %s%s\n", n, spec.cases.size(), spec.name.c_str(),
                options.shard.n > 1 ? (" shard " + args.shard).c_str() : "");
    return kExitOk;
  }
  options.out = args.out;
  options.jobs = args.jobs;
  options.quiet = args.quiet;
  options.make_parents = args.mkdir;
  (void)experiment::run_sweep(spec, options);
  return kExitOk;
}

}  // namespace

Runner add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepRunArgs>();
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Plan (and simulate) every combination of a sweep file's scenes, vehicles and planner "
      "settings, in parallel and resumable; or merge shard outputs");
  cmd->add_option("sweep_file", args->file,
                  "Sweep file (YAML), or a built-in sweep: penalty-study");
  cmd->add_option("-o,--out", args->out,
                  "Output directory: cases/<id>.json, results.csv, results.jsonl, sweep.json");
  cmd->add_option("--jobs", args->jobs,
                  "Cores to use: one case per core at a time (default 0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--shard", args->shard,
                  "K/N: run only the cases whose id hash % N == K (K from 0), for a cluster");
  cmd->add_option("--replays", args->replays,
                  "worst:N: drive the N worst simulated cases again and render their replays "
                  "(DIR/replays/<id>.mp4)");
  cmd->add_option("--replay-size", args->replay_size, "Replay video size (default 1280x720)");
  cmd->add_flag("--list", args->list,
                "Print the cases (index, id, label; of the shard with --shard) and run nothing");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  add_allow_dir_option(*cmd, args->allow_dirs);
  add_mkdir_flag(*cmd, args->mkdir);
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Merge sweep output directories (shards of one sweep) into one, as a local run");
  merge->add_option("dirs", *merge_dirs, "Sweep output directories")->required();
  merge->add_option("-o,--out", *merge_out, "Output directory")->required();
  auto merge_mkdir = std::make_shared<bool>(false);
  add_mkdir_flag(*merge, *merge_mkdir);
  cmd->require_subcommand(0, 1);
  return [args, merge_dirs, merge_out, merge, merge_mkdir]() {
    if (merge->parsed()) {
      (void)experiment::merge_sweeps(*merge_dirs, *merge_out, *merge_mkdir);
      return int(kExitOk);
    }
    if (args->file.empty()) {
      throw InputError(
          "sweep: give a sweep file (groundstar sweep SWEEP.yaml -o DIR) or merge shard "
          "outputs (groundstar sweep merge DIR... -o OUT)");
    }
    if (args->out.empty() && !args->list) {
      throw InputError("sweep " + args->file + ": -o DIR is required");
    }
    return run(*args);
  };
}

}  // namespace groundstar::cli
