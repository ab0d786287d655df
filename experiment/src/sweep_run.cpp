// Running a sweep: its cases on a pool of workers, one result file per case; and merging
// shard outputs into one.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <list>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/parallel.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/common/resources.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/experiment/mission.hpp"
#include "groundstar/experiment/sweep.hpp"
#include "groundstar/render/image.hpp"
#include "groundstar/render/replay_render.hpp"
#include "groundstar/render/scene.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/sim/calibration.hpp"
#include "groundstar/sim/simulation.hpp"
#include "sweep_internal.hpp"
#include "sweep_plots.hpp"

namespace groundstar::experiment {
namespace {

namespace fs = std::filesystem;
using namespace sweep_detail;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos)) {
    s.replace(pos, from.size(), to);
    pos += to.size();
  }
}

// What the cases that plan on the same world share: its planning map (a sweep's α and step
// variants, α fastest, would otherwise voxelise the same scene again each), and a vehicle's
// footprint mask on it (the same for every α). Both are immutable once built, so workers
// share them. The most recently used `capacity` of each (one per worker) are kept, also
// while cases simulate: at most one map and one footprint per worker, where each case used
// to hold its own only while it planned.
template <class T>
class SharedCache {
 public:
  explicit SharedCache(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

  /// The value of `key`, from the cache (`reused`) or from `build()`. Two workers that miss
  /// the same key at once both build it (the values are equal); the cache keeps one.
  template <class Build>
  std::shared_ptr<const T> get(const std::string& key, Build&& build, bool& reused) {
    {
      const std::lock_guard lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->first != key) continue;
        entries_.splice(entries_.begin(), entries_, it);
        reused = true;
        return entries_.front().second;
      }
    }
    reused = false;
    std::shared_ptr<const T> value = build();
    const std::lock_guard lock(mutex_);
    entries_.emplace_front(key, value);
    if (entries_.size() > capacity_) entries_.pop_back();
    return value;
  }

 private:
  std::mutex mutex_;
  std::size_t capacity_;
  std::list<std::pair<std::string, std::shared_ptr<const T>>> entries_;
};

// A vehicle prepared on a shared map (its footprint, walls or body space), holding the map so
// that the map outlives it whichever cache lets go first.
struct SharedVehicle {
  std::shared_ptr<const planner::PlanningMap> map;
  planner::PreparedVehicle vehicle;
};

struct SharedWork {
  explicit SharedWork(std::size_t workers)
      : maps(workers),
        vehicles(workers),
        steering(std::max<std::size_t>(workers, 8)),
        physical(std::max<std::size_t>(workers, 8)) {}
  SharedCache<planner::PlanningMap> maps;
  SharedCache<SharedVehicle> vehicles;  // per map, vehicle limits and soft or not
  SharedCache<double> steering;         // a vehicle's effective track (measured once, not per case)
  SharedCache<double> physical;         // a vehicle's calibrated physical step limit (once)
};

// Exact text of a double, for cache keys.
std::string key_of(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// How a case runs, shared by every worker.
struct RunContext {
  int threads = 1;               // per case: voxelising, the octree, the footprint mask
  std::string base_prefix;       // "dir/of/the/sweep/": stripped from messages (machine-specific)
  SharedWork* shared = nullptr;  // null: every case builds its own map and footprint
  std::vector<std::string> allow_dirs;  // --allow-dir, for the scenes' files
};

// What a replay of a case needs besides its record: where the replay log goes, and the
// world it was driven in (for the renderer).
struct CaseReplay {
  std::ostream* log = nullptr;
  std::optional<std::uint64_t> seed;
  std::optional<render::SceneDesc> scene;
};

// The record of one case. Never throws for the case's own failures (bad scene, no path, a
// failed mission): they are its result. Deterministic except `timing`.
Json run_case(const SweepCase& c, const RunContext& ctx, CaseReplay* replay = nullptr) {
  const Clock::time_point t0 = Clock::now();
  const SweepCaseInputs& in = c.inputs;
  Json record;
  record["format"] = kCaseFormat;
  record["version"] = kCaseVersion;
  record["id"] = c.id;
  record["label"] = c.label;
  record["inputs"] = inputs_to_json(in);
  record["status"] = "error";
  record["error"] = nullptr;
  record["error_stage"] = nullptr;
  record["settings"] = nullptr;
  record["plan"] = nullptr;
  record["climbs_over_physical"] = nullptr;
  record["mission"] = nullptr;
  Json timing;
  timing["threads"] = ctx.threads;

  std::string stage = "load";
  try {
    experiment::MissionSpec spec;
    spec.scene = in.scene_path;
    spec.vehicle = in.vehicle_path;
    spec.planner = in.planner;
    spec.constraints = in.constraints;
    spec.penalty = in.penalty;
    spec.heuristic = in.heuristic;
    spec.neighbors = in.neighbors;
    spec.alpha = in.alpha;
    if (in.start_m) spec.start_m = Vec3((*in.start_m)[0], (*in.start_m)[1], (*in.start_m)[2]);
    if (in.goal_m) spec.goal_m = Vec3((*in.goal_m)[0], (*in.goal_m)[1], (*in.goal_m)[2]);
    spec.seed = in.seed.value_or(1);
    spec.max_step_m = in.max_step_m;
    spec.max_step_scale = in.max_step_scale;
    spec.threads = ctx.threads;
    spec.allow_dirs = ctx.allow_dirs;
    Mission mission = load_mission(spec);
    if (replay) {
      replay->seed = mission.seed;
      replay->scene = render::scene_from_world(*mission.world);
    }
    const planner::PlannerParams& p = mission.params;
    const std::string physics_key =
        mission.vehicle.source + '\n' + mission.vehicle.name + '\n' + mission.world->sim_yaml;
    // The vehicle's physical step limit: the tallest step the simulated vehicle climbs at
    // its slowest calibration speed (steps only; its limits do not change it).
    std::optional<double> physical_step_m;
    if (in.calibrate) {
      stage = "calibrate";
      const auto measure = [&] {
        sim::CalibrationOptions co;
        co.ramps = false;
        co.sim = sim_params(mission);
        return std::make_shared<const double>(sim::calibrate(mission.vehicle, co).max_step_m);
      };
      bool reused = false;
      physical_step_m =
          ctx.shared ? *ctx.shared->physical.get(physics_key, measure, reused) : *measure();
      timing["calibration_reused"] = reused;
    }
    record["settings"] = {
        {"vehicle", mission.vehicle.name},
        {"planner", std::string(planner::to_string(p.planner))},
        {"constraints", std::string(planner::to_string(p.constraints))},
        {"alpha", p.search.alpha},
        {"max_step_m", mission.vehicle.limits.max_step_m},
        {"heuristic", std::string(planner::to_string(p.search.heuristic))},
        {"neighbors", std::string(planner::to_string(p.neighbors))},
        {"penalty", std::string(planner::to_string(p.search.penalty))},
        {"heuristic_weight", p.search.heuristic_weight},
    };
    if (physical_step_m) record["settings"]["physical_max_step_m"] = *physical_step_m;
    timing["load_s"] = seconds_since(t0);

    stage = "plan";
    planner::PlanResult r;
    {
      // The world is fixed by the scene and its seed (the vehicle and planner settings do
      // not enter the map), so that is the map's key; a prepared vehicle's adds its limits
      // and whether it plans soft, all it depends on.
      const vehicles::PlannerLimits& limits = mission.vehicle.limits;
      // A hierarchical plan voxelises its own corridor: nothing to share between cases.
      const bool hierarchical = p.planner == planner::PlannerKind::kHierarchical;
      const auto build_map = [&] {
        return std::make_shared<const planner::PlanningMap>(
            planner::PlanningMap::build(*mission.world, map_options(mission, nullptr)));
      };
      const std::string map_key = in.scene_path + '\n' + std::to_string(mission.seed);
      bool map_reused = false, footprint_reused = false;
      const std::shared_ptr<const planner::PlanningMap> shared_map =
          hierarchical ? nullptr
          : ctx.shared ? ctx.shared->maps.get(map_key, build_map, map_reused)
                       : build_map();
      const bool soft = p.constraints == planner::Constraints::kSoft;
      const auto build_vehicle = [&] {
        planner::PrepareOptions prepare = planner::PrepareOptions::for_plans(p);
        prepare.threads = ctx.threads;
        return std::make_shared<const SharedVehicle>(
            SharedVehicle{shared_map, planner::PreparedVehicle(*shared_map, limits, prepare)});
      };
      std::shared_ptr<const SharedVehicle> prepared;
      if (!hierarchical) {
        const std::string key =
            map_key + (soft ? "\nsoft" : "\nhard") + '\n' + key_of(limits.max_step_m) + ' ' +
            key_of(limits.max_slope_deg) + ' ' + key_of(limits.clearance_m) + ' ' +
            key_of(limits.footprint_radius_m) + ' ' + (limits.footprint_drops ? "1 " : "0 ") +
            key_of(limits.body_length_m) + ' ' + key_of(limits.body_width_m) + ' ' +
            key_of(limits.body_margin_m);
        prepared = ctx.shared ? ctx.shared->vehicles.get(key, build_vehicle, footprint_reused)
                              : build_vehicle();
      }
      const double footprint_ms =
          !prepared || footprint_reused ? 0.0 : prepared->vehicle.build_ms();
      PlanMissionOptions po;
      if (prepared) po.vehicle = &prepared->vehicle;
      r = plan_mission(mission, po);
      record["status"] = std::string(planner::to_string(r.status));
      record["plan"] = plan_to_json(mission, r, JsonOptions{.timing = false});
      // Planned climbs the vehicle physically cannot make (a planned height is whole cells).
      if (physical_step_m && r.status == planner::PlanStatus::kOk) {
        std::size_t over = 0;
        for (const auto& climb : r.path.climbs) over += climb.height_m > *physical_step_m;
        record["climbs_over_physical"] = over;
      }
      if (r.heading) timing["heading_ms"] = r.heading->ms;
      // A reused map or vehicle cost this case nothing to build.
      timing["map_reused"] = map_reused;
      // A hierarchical plan's: both levels.
      timing["voxelize_ms"] = map_reused   ? 0.0
                              : shared_map ? shared_map->voxelize_ms()
                                           : r.stats.voxelize_ms;
      timing["octree_ms"] = map_reused   ? 0.0
                            : shared_map ? shared_map->octree_ms()
                                         : r.stats.build_ms;
      timing["footprint_reused"] = footprint_reused;
      timing["footprint_ms"] = footprint_ms;
      timing["build_ms"] = r.stats.build_ms;
      timing["search_ms"] = r.stats.search_ms;
      timing["total_ms"] = r.stats.total_ms;
      timing["drape_ms"] = r.stats.drape_ms;
    }

    if (r.status == planner::PlanStatus::kOk && in.sim) {
      stage = "sim";
      DriveOptions drive_options;
      drive_options.params = sim_params(mission);
      // The measurement depends on the vehicle and the physics settings only.
      const auto measure = [&] {
        sim::require_simulable(mission.vehicle);
        return std::make_shared<const double>(
            sim::with_effective_track(mission.vehicle, *drive_options.params)
                .wheels.effective_track_m);
      };
      bool track_reused = false;
      drive_options.effective_track_m =
          ctx.shared ? *ctx.shared->steering.get(physics_key, measure, track_reused) : *measure();
      timing["effective_track_reused"] = track_reused;
      if (replay) {
        drive_options.outputs.replay = replay->log;
        drive_options.outputs.scene_seed = replay->seed;
      }
      const sim::MissionReport report =
          drive(mission, sim::MissionPath::from_draped(r.path), drive_options);
      Json m = report_to_json(report, JsonOptions{.timing = false});
      std::size_t counts[4] = {0, 0, 0, 0};
      for (const auto& v : report.climbs) ++counts[static_cast<int>(v.outcome)];
      m["climbs_climbed"] = counts[static_cast<int>(sim::ClimbOutcome::kClimbed)];
      m["climbs_failed"] = counts[static_cast<int>(sim::ClimbOutcome::kFailed)];
      m["climbs_bypassed"] = counts[static_cast<int>(sim::ClimbOutcome::kBypassed)];
      m["climbs_not_reached"] = counts[static_cast<int>(sim::ClimbOutcome::kNotReached)];
      std::size_t drops[6] = {0, 0, 0, 0, 0, 0};
      for (const auto& v : report.drops) ++drops[static_cast<int>(v.outcome)];
      for (const sim::DropOutcome o :
           {sim::DropOutcome::kSurvived, sim::DropOutcome::kTipped, sim::DropOutcome::kFell,
            sim::DropOutcome::kFailed, sim::DropOutcome::kBypassed,
            sim::DropOutcome::kNotReached}) {
        m["drops_" + std::string(sim::to_string(o))] = drops[static_cast<int>(o)];
      }
      record["mission"] = m;
      timing["sim_wall_s"] = report.wall_time_s;
      timing["real_time_factor"] =
          report.wall_time_s > 0 ? report.sim_time_s / report.wall_time_s : 0.0;
    }
  } catch (const std::exception& e) {  // InputError (a bad scene), bad_alloc, a library error
    std::string msg = e.what();
    // Paths as written in the sweep file, so the record is the same on every machine.
    replace_all(msg, ctx.base_prefix, "");
    if (dynamic_cast<const std::bad_alloc*>(&e)) msg = "out of memory";
    record["status"] = "error";
    record["error"] = msg;
    record["error_stage"] = stage;
  }
  timing["case_wall_s"] = seconds_since(t0);
  timing["peak_rss_bytes"] = std::max(peak_rss_bytes(), current_rss_bytes());
  record["timing"] = timing;
  return record;
}

fs::path case_path(const fs::path& dir, const std::string& id) {
  return dir / "cases" / (id + ".json");
}

// A sweep writes only into a folder of its own: a new one (its parent must exist, or
// --mkdir), an empty one, or one holding a sweep of the same name (a resumed or extended
// run). Never into a folder holding other files (a home, the file system's root).
void check_out_dir(const fs::path& dir, const char* what, const std::string& sweep_name,
                   bool make_parents) {
  const std::string where = std::string(what) + " = '" + files::echo(dir.string()) + "'";
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    const fs::path clean = dir.filename().empty() ? dir.parent_path() : dir;  // "out/"
    const fs::path parent = clean.has_parent_path() ? clean.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec) && !make_parents) {
      throw InputError(where + ": folder '" + files::echo(parent.string()) +
                       "' does not exist (--mkdir creates it)");
    }
    return;
  }
  if (!fs::is_directory(dir, ec)) throw InputError(where + ": exists and is not a directory");
  fs::directory_iterator it(dir, ec);
  if (ec) throw InputError(where + ": cannot read the folder (" + ec.message() + ")");
  if (it == fs::directory_iterator()) return;  // empty
  const fs::path index = dir / "sweep.json";
  if (!fs::is_regular_file(index, ec)) {
    throw InputError(where + ": holds other files (e.g. '" +
                     files::echo(it->path().filename().string()) +
                     "') and no sweep; write a sweep into a new or empty folder");
  }
  SweepIndex held;
  try {
    held = read_index(dir);
  } catch (const InputError& e) {
    throw InputError(where + ": holds a sweep.json that is not a sweep index (" + e.what() + ")");
  }
  if (held.name != sweep_name) {
    throw InputError(where + ": holds sweep '" + files::echo(held.name) + "', not '" +
                     files::echo(sweep_name) + "'; write this one into a new or empty folder");
  }
}

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir / "cases", ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory (" + ec.message() + ")");
}

std::string rate_text(std::size_t cases, double seconds) {
  char buf[64];
  if (cases == 0 || !(seconds > 0.0)) return "-";
  std::snprintf(buf, sizeof buf, "%.1f cases/min", 60.0 * double(cases) / seconds);
  return buf;
}

Json without_timing(const Json& record) {
  Json j = record;
  j.erase("timing");
  return j;
}

void write_plots(const fs::path& out, const std::vector<CollectedCase>& collected, std::FILE* log) {
  const std::vector<fs::path> plots = write_sweep_plots(out, collected);
  if (!plots.empty()) {
    say(log, "plots    %zu in %s\n", plots.size(), (out / "plots").string().c_str());
  }
}

// Renders a replay log to an MP4 with the chase camera at the replay's own rate.
void render_replay_video(const fs::path& log_file, const fs::path& video, render::SceneDesc scene,
                         const SweepOptions& options) {
  const render::ReplayFile scan = render::scan_replay_file(log_file.string(), std::nullopt);
  render::VideoOptions vopt;
  vopt.width = options.replay_width;
  vopt.height = options.replay_height;
  vopt.fps = scan.fps;
  vopt.format = render::VideoFormat::kMp4;
  render::VideoEncoder encoder(video, vopt);
  render::ReplayRenderOptions ropt;
  ropt.width = options.replay_width;
  ropt.height = options.replay_height;
  ropt.camera = render::CameraMode::kChase;
  ProgressOptions popt;
  popt.enabled = !options.quiet;
  Progress progress(popt);
  ProgressStage stage(&progress, "render", std::uint64_t(scan.expected_frames), "frames");
  std::size_t frames = 0;
  render::render_replay_file(log_file.string(), scan, std::move(scene), ropt,
                             [&](const render::Image& img) {
                               stage.advance();
                               encoder.write(img);
                               ++frames;
                             });
  encoder.finish();
  say(options.log, "replay   %s: %zu frames at %g fps, %dx%d, chase camera -> %s\n",
      log_file.string().c_str(), frames, vopt.fps, vopt.width, vopt.height, video.string().c_str());
}

// Drives each of the worst cases again, recording a replay (deterministic: the same mission
// as its record, which is checked), and renders it: DIR/replays/<id>.replay.jsonl and .mp4.
void render_worst_replays(const fs::path& out, const std::vector<CollectedCase>& collected,
                          const SweepSpec& spec, const RunContext& ctx,
                          const SweepOptions& options) {
  const std::vector<std::size_t> worst = worst_cases(collected, options.replays);
  if (worst.empty()) {
    say(options.log, "replays  none: no simulated case to replay\n");
    return;
  }
  const fs::path dir = out / "replays";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory (" + ec.message() + ")");
  for (std::size_t rank = 0; rank < worst.size(); ++rank) {
    const CollectedCase& cc = collected[worst[rank]];
    const SweepCase& c = spec.cases[cc.entry->index];
    const fs::path log_file = dir / (c.id + ".replay.jsonl");
    const fs::path video = dir / (c.id + ".mp4");
    CaseReplay replay;
    Json record;
    {
      AtomicOutputFile log(log_file.string());
      replay.log = &log.stream();
      record = run_case(c, ctx, &replay);
      log.commit();
    }
    const Json& m = cc.record["mission"];
    say(options.log, "replays  %zu/%zu %s %s: %s, %s\n", rank + 1, worst.size(), c.id.c_str(),
        c.label.c_str(), m.value("outcome", std::string("?")).c_str(),
        m.value("reason", std::string("?")).c_str());
    if (without_timing(record) != without_timing(cc.record)) {
      std::fprintf(stderr,
                   "warning: case %s (%s) drove differently this time than its record says; "
                   "the replay shows this run\n",
                   c.id.c_str(), c.label.c_str());
    }
    if (!replay.scene) continue;  // it failed to load this time (its warning says so)
    render_replay_video(log_file, video, std::move(*replay.scene), options);
  }
}

// The rows of results.jsonl, as the caller gets them.
std::vector<Json> result_rows(const std::vector<CollectedCase>& collected) {
  std::vector<Json> rows;
  for (const CollectedCase& c : collected) rows.push_back(result_row(c));
  return rows;
}

}  // namespace

SweepRun run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  const Clock::time_point t0 = Clock::now();
  std::FILE* const log = options.log;
  // Everything is checked before anything is written.
  if (options.shard.n == 0 || options.shard.k >= options.shard.n) {
    throw InputError("shard = " + std::to_string(options.shard.k) + "/" +
                     std::to_string(options.shard.n) + ": expected K/N with 0 <= K < N");
  }
  if (options.jobs < 0) {
    throw InputError("jobs = " + std::to_string(options.jobs) + ": must be >= 0");
  }
  if (options.out.empty()) throw InputError("sweep " + spec.name + ": no output directory given");
  if (options.replays > 0) {
    if (options.replays > 100) {
      throw InputError("replays = " + std::to_string(options.replays) +
                       ": expected from 1 to 100 worst cases");
    }
    if (!spec.sim) {
      throw InputError("replays: sweep '" + spec.name +
                       "' does not simulate (sim: false); nothing to replay");
    }
    render::check_image_size(options.replay_width, options.replay_height, "replay size");
    if (!render::program_available("ffmpeg")) {
      throw InputError(
          "replays: ffmpeg not found on PATH (needed for the videos; apt-get install ffmpeg)");
    }
  }
  const fs::path out(options.out);
  check_out_dir(out, "-o", spec.name, options.make_parents);

  const SweepIndex index = make_index(spec);
  std::vector<const SweepCase*> selected;
  for (const SweepCase& c : spec.cases) {
    if (options.shard.contains(c.hash)) selected.push_back(&c);
  }
  make_dirs(out);
  write_file_atomic(out / "sweep.json", index_to_json(index).dump(1) + "\n");

  std::vector<const SweepCase*> pending;
  SweepRun run;
  for (const SweepCase* c : selected) {
    const fs::path p = case_path(out, c->id);
    if (read_case_record(p, index.cases[c->index])) {
      ++run.skipped;
    } else {
      std::error_code ec;
      if (fs::exists(p, ec)) ++run.rerun;
      pending.push_back(c);
    }
  }

  // `jobs` is the number of cores to use: one case per worker, and a worker's share of the
  // cores for a case's own threads (voxelising, the octree) when cases are fewer than jobs.
  const int jobs = resolve_threads(options.jobs);
  const int workers = std::max(1, std::min(jobs, int(std::min<std::size_t>(pending.size(), 1024))));
  SharedWork shared{std::size_t(workers)};
  RunContext ctx;
  ctx.allow_dirs = spec.allow_dirs;
  ctx.threads = std::max(1, jobs / workers);
  ctx.shared = &shared;
  const std::string base = fs::path(spec.file).parent_path().string();
  if (!base.empty()) ctx.base_prefix = base + "/";

  say(log, "sweep    %s: %zu cases", spec.name.c_str(), spec.cases.size());
  if (options.shard.n > 1) {
    say(log, ", shard %llu/%llu holds %zu", static_cast<unsigned long long>(options.shard.k),
        static_cast<unsigned long long>(options.shard.n), selected.size());
  }
  say(log, "; %zu done, %zu to run on %d worker%s%s\n", run.skipped, pending.size(), workers,
      workers == 1 ? "" : "s", spec.sim ? " (plan + sim)" : " (plan only)");
  if (log) std::fflush(log);

  ProgressOptions po;
  po.enabled = !options.quiet;
  Progress progress(po);
  const Clock::time_point run_t0 = Clock::now();
  std::atomic<std::size_t> errors{0};
  progress.begin("sweep", pending.size(), "cases");
  parallel_for(pending.size(), workers, [&](std::size_t i) {
    const SweepCase& c = *pending[i];
    const Json record = run_case(c, ctx);
    if (record.at("status") == "error") errors.fetch_add(1, std::memory_order_relaxed);
    write_file_atomic(case_path(out, c.id), record.dump(1) + "\n");
    progress.advance();
  });
  progress.end();
  const double run_s = seconds_since(run_t0);

  // Every case of the sweep with a result here (other shards' too, in a shared directory).
  std::vector<CollectedCase> collected;
  for (const IndexEntry& e : index.cases) {
    if (auto r = read_case_record(case_path(out, e.id), e)) collected.push_back({&e, *r});
  }
  write_results(out, collected);

  run.ran = pending.size();
  run.errors = errors.load();
  say(log, "ran      %zu, skipped %zu (already done)", run.ran, run.skipped);
  if (run.rerun) say(log, ", %zu of them rerun (truncated or stale)", run.rerun);
  say(log, "; %zu error%s; %.1f s, %s\n", run.errors, run.errors == 1 ? "" : "s", run_s,
      rate_text(pending.size(), run_s).c_str());
  say(log, "results  %zu of %zu cases in %s (results.csv, results.jsonl)\n", collected.size(),
      spec.cases.size(), out.string().c_str());
  print_summary_table(collected, log);
  write_plots(out, collected, log);
  if (options.replays > 0) render_worst_replays(out, collected, spec, ctx, options);
  say(log, "memory   peak RSS %s (the whole run, %d worker%s)\n",
      format_bytes(double(std::max(peak_rss_bytes(), current_rss_bytes()))).c_str(), workers,
      workers == 1 ? "" : "s");
  say(log, "time     %.1f s wall\n", seconds_since(t0));
  run.results = result_rows(collected);
  return run;
}

SweepRun merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_text,
                      bool make_parents, std::FILE* log) {
  if (dirs.empty()) throw InputError("sweep merge: give at least one sweep output directory");
  const fs::path out(out_text);
  std::vector<SweepIndex> indexes;
  for (const std::string& d : dirs) indexes.push_back(read_index(d));
  check_out_dir(out, "-o", indexes[0].name, make_parents);
  const Json first = index_to_json(indexes[0]);
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    if (index_to_json(indexes[i]) != first) {
      throw InputError(
          (fs::path(dirs[i]) / "sweep.json").string() + ": sweep '" + indexes[i].name + "' (" +
          std::to_string(indexes[i].cases.size()) + " cases) is not the sweep in " +
          (fs::path(dirs[0]) / "sweep.json").string() + " ('" + indexes[0].name + "', " +
          std::to_string(indexes[0].cases.size()) + " cases); merge only shards of one sweep");
    }
  }
  const SweepIndex& index = indexes[0];

  std::vector<CollectedCase> collected;
  std::vector<fs::path> sources;
  std::vector<const IndexEntry*> missing;
  std::size_t conflicts = 0;
  for (const IndexEntry& e : index.cases) {
    std::optional<Json> found;
    fs::path source;
    for (const std::string& d : dirs) {
      const fs::path p = case_path(d, e.id);
      std::optional<Json> r = read_case_record(p, e);
      if (!r) continue;
      if (!found) {
        found = std::move(r);
        source = p;
      } else if (without_timing(*r) != without_timing(*found)) {
        std::error_code ec;
        if (!fs::equivalent(p, source, ec)) {
          std::fprintf(stderr, "warning: case %s (%s) differs between %s and %s; using the first\n",
                       e.id.c_str(), e.label.c_str(), source.string().c_str(), p.string().c_str());
          ++conflicts;
        }
      }
    }
    if (!found) {
      missing.push_back(&e);
      continue;
    }
    collected.push_back({&e, std::move(*found)});
    sources.push_back(source);
  }
  if (!missing.empty()) {
    std::string where;
    for (const std::string& d : dirs) where += (where.empty() ? "" : ", ") + d;
    throw InputError("sweep merge: " + std::to_string(missing.size()) + " of " +
                     std::to_string(index.cases.size()) + " cases have no result in " + where +
                     " (first: " + missing[0]->id + " " + missing[0]->label +
                     "); run the shards that hold them first");
  }

  make_dirs(out);
  write_file_atomic(out / "sweep.json", first.dump(1) + "\n");
  std::size_t peak = 0;
  for (std::size_t i = 0; i < collected.size(); ++i) {
    const fs::path dest = case_path(out, collected[i].entry->id);
    std::error_code ec;
    if (!fs::equivalent(sources[i], dest, ec)) {
      write_file_atomic(dest, collected[i].record.dump(1) + "\n");
    }
    const Json& t = collected[i].record["timing"];
    if (t.is_object() && t.contains("peak_rss_bytes") && t["peak_rss_bytes"].is_number()) {
      peak = std::max(peak, t["peak_rss_bytes"].get<std::size_t>());
    }
  }
  write_results(out, collected);
  say(log, "merge    %s: %zu cases from %zu director%s into %s (results.csv, results.jsonl)\n",
      index.name.c_str(), collected.size(), dirs.size(), dirs.size() == 1 ? "y" : "ies",
      out.string().c_str());
  if (conflicts) say(log, "warning  %zu case(s) differ between directories\n", conflicts);
  print_summary_table(collected, log);
  write_plots(out, collected, log);
  say(log, "memory   peak RSS %s (the largest of the runs that made the cases)\n",
      format_bytes(double(peak)).c_str());
  SweepRun run;
  run.results = result_rows(collected);
  return run;
}

}  // namespace groundstar::experiment
