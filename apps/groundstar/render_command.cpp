// `groundstar render figure|replay|profile`: paper-style figures, replay videos and
// elevation profiles, rendered off-screen (no display needed).

#include <CLI/CLI.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/planner/octree.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/render/profile.hpp"
#include "groundstar/render/renderer.hpp"
#include "groundstar/render/replay_player.hpp"
#include "groundstar/render/replay_render.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"
#include "mission.hpp"
#include "render_cli.hpp"

namespace groundstar::cli {

using nlohmann::json;

std::pair<int, int> parse_size(const std::string& text, const std::string& flag) {
  const std::string what = flag + " " + text;
  const std::size_t x = text.find_first_of("xX");
  int w = 0, h = 0;
  const auto parse = [&](const std::string& s, int& v) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError(what + ": expected WIDTHxHEIGHT in pixels (e.g. 1280x720)");
    }
    v = std::stoi(s);
  };
  if (x == std::string::npos) throw InputError(what + ": expected WIDTHxHEIGHT (e.g. 1280x720)");
  parse(text.substr(0, x), w);
  parse(text.substr(x + 1), h);
  render::check_image_size(w, h, what);
  return {w, h};
}

namespace {

std::string scene_name(const std::string& source) {
  const std::string prefix = "builtin:";
  return source.rfind(prefix, 0) == 0 ? source.substr(prefix.size()) : source;
}

// The scene a plan or replay file names (as its run was given it: relative to the working
// directory then) may lie there or beside the file, never elsewhere: a file from another
// machine must not make this one read what it likes.
std::string scene_named_by(const std::string& file, const std::string& source) {
  const std::string name = scene_name(source);
  if (worlds::is_builtin_scene(name)) return name;
  const files::Reach reach = files::Reach::of_file(file, {std::filesystem::current_path()});
  if (!reach.contains(name)) {
    throw InputError("'" + files::echo(name, 200) + "' lies outside the folder of " +
                     files::echo(file, 200) + " and the working directory");
  }
  return name;
}

}  // namespace

render::SceneDesc replay_scene(const sim::ReplayHeader& header, const std::string& scene,
                               const std::string& replay_file) {
  if (scene.empty() && header.scene.empty()) {
    throw InputError(replay_file + ": the replay names no scene; pass --scene SCENE");
  }
  try {
    const std::string name = scene.empty() ? scene_named_by(replay_file, header.scene) : scene;
    worlds::LoadOptions load;
    if (scene.empty() && header.seed) load.seed = *header.seed;
    return render::scene_from_world(worlds::load_world(name, load));
  } catch (const InputError& e) {
    if (!scene.empty()) throw;
    throw InputError(replay_file + ": its scene '" + files::echo(header.scene) +
                     "' cannot be loaded (" + e.what() + "); pass --scene SCENE");
  }
}

namespace {

// ---- plan files, as far as figures need them ----

struct PlanForFigure {
  std::vector<planner::PathSegment> segments;
  std::optional<Vec3> start, goal;
  std::optional<double> resolution_m;
  std::uint64_t seed = 1;
  std::optional<worlds::UpAxis> up_axis;  // the plan's `load`: how its scene was read
  worlds::CloudOptions cloud;

  // Loads the scene as the plan's was loaded (seed, cell size, `load`).
  worlds::LoadOptions load_options() const {
    worlds::LoadOptions lo;
    lo.seed = seed;
    lo.resolution_m = resolution_m;
    lo.up_axis = up_axis;
    lo.cloud = cloud;
    return lo;
  }
};

Vec3 point_of(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    throw InputError(where + " = " + j.dump() + ": expected [x, y, z]");
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

PlanForFigure read_plan_for_figure(const std::string& file) {
  const experiment::PlanFile plan =
      experiment::read_plan_json(file);  // checks format, version, path
  if (plan.status != "ok") {
    throw InputError(file + ": field 'status' = \"" + plan.status + "\": no path to draw");
  }
  const json j =
      json::parse(files::read_input_file(file, files::kMaxJsonFileBytes, file), nullptr, false);
  PlanForFigure out;
  if (j.contains("seed") && j["seed"].is_number_unsigned())
    out.seed = j["seed"].get<std::uint64_t>();
  if (j.contains("grid") && j["grid"].is_object() && j["grid"].contains("resolution_m") &&
      j["grid"]["resolution_m"].is_number()) {
    out.resolution_m = j["grid"]["resolution_m"].get<double>();
  }
  if (j.contains("load")) {
    const json& l = j["load"];
    const auto field = [&](const char* name) { return file + ": field 'load." + name + "'"; };
    const auto number = [&](const char* name, auto& to) {
      if (!l.contains(name)) return;
      if (!l[name].is_number())
        throw InputError(field(name) + " = " + l[name].dump() + ": expected a number");
      to = l[name].get<std::remove_reference_t<decltype(to)>>();
    };
    if (!l.is_object())
      throw InputError(file + ": field 'load' = " + l.dump() + ": expected an object");
    if (l.contains("up")) {
      if (l["up"] != "y" && l["up"] != "z") {
        throw InputError(field("up") + " = " + l["up"].dump() + ": expected \"y\" or \"z\"");
      }
      out.up_axis = l["up"] == "y" ? worlds::UpAxis::kY : worlds::UpAxis::kZ;
    }
    if (l.contains("min_points") && !l["min_points"].is_number_unsigned()) {
      throw InputError(field("min_points") + " = " + l["min_points"].dump() + ": expected a count");
    }
    number("min_points", out.cloud.min_points);
    number("fill_depth_m", out.cloud.fill_depth_m);
    number("height_tolerance_m", out.cloud.height_tolerance_m);
    number("voxel_filter_m", out.cloud.voxel_filter_m);
    worlds::check_cloud_options(out.cloud, [&](const char* name) { return field(name); });
  }
  for (const char* key : {"start", "goal"}) {
    if (j.contains(key) && j[key].is_object() && j[key].contains("used_m")) {
      const Vec3 p = point_of(j[key]["used_m"], file + ": field '" + key + ".used_m'");
      (std::string(key) == "start" ? out.start : out.goal) = p;
    }
  }
  if (j.contains("segments") && j["segments"].is_array() && !j["segments"].empty()) {
    for (std::size_t i = 0; i < j["segments"].size(); ++i) {
      const json& s = j["segments"][i];
      const std::string where = file + ": field 'segments[" + std::to_string(i) + "]";
      if (!s.is_object() || !s.contains("kind") || !s["kind"].is_string() || !s.contains("from") ||
          !s.contains("to")) {
        throw InputError(where + "' = " + s.dump() + ": expected {kind, from, to}");
      }
      const std::string kind = s["kind"].get<std::string>();
      planner::SegmentKind k;
      if (kind == "ground") {
        k = planner::SegmentKind::kGround;
      } else if (kind == "obstacle") {
        k = planner::SegmentKind::kObstacle;
      } else if (kind == "climb") {
        k = planner::SegmentKind::kClimb;
      } else if (kind == "descent") {
        k = planner::SegmentKind::kDescent;
      } else if (kind == "drop") {
        k = planner::SegmentKind::kDrop;
      } else {
        throw InputError(where + ".kind' = \"" + kind +
                         "\": expected ground, obstacle, climb, descent or drop");
      }
      const Vec3 from = point_of(s["from"], where + ".from'"),
                 to = point_of(s["to"], where + ".to'");
      out.segments.push_back({k, from, to, to.z() - from.z()});
    }
  } else {
    out.segments = render::classify_path(plan.path.points, std::nullopt);
  }
  return out;
}

// ---- figure ----

struct FigureArgs {
  std::string scene, plan, show = "mesh,path,grid", camera = "iso", size = "1600x1200", output;
  std::optional<std::uint64_t> seed;
  bool mkdir = false;
};

// Figures and profiles are PNG; another name would hold PNG bytes under a lying extension.
void check_png_name(const std::string& output) {
  std::string ext = std::filesystem::path(output).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png") {
    throw InputError("-o = '" + files::echo(output) + "': writes a PNG image; name it FILE.png");
  }
}

render::Layers parse_layers(const std::string& text) {
  render::Layers l;
  l.mesh = l.grid = l.octree = l.path = false;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "mesh") {
      l.mesh = true;
    } else if (item == "octree") {
      l.octree = true;
    } else if (item == "path") {
      l.path = true;
    } else if (item == "grid") {
      l.grid = true;
    } else {
      throw InputError("--show " + text + ": unknown layer '" + item +
                       "' (known: mesh, octree, path, grid)");
    }
  }
  return l;
}

int run_figure(const FigureArgs& a) {
  const render::Layers layers = parse_layers(a.show);
  const auto mode = render::parse_camera_mode(a.camera);
  if (!mode || *mode == render::CameraMode::kChase || *mode == render::CameraMode::kOrbit) {
    throw InputError("--camera " + a.camera + ": expected iso, top or side");
  }
  const auto [w, h] = parse_size(a.size, "--size");
  check_png_name(a.output);
  OutputPlan outputs(a.mkdir);
  outputs.add_input(a.scene);
  if (!a.plan.empty()) outputs.add_input(a.plan);
  outputs.add_output(a.output, "-o");
  std::optional<PlanForFigure> plan;
  if (!a.plan.empty()) plan = read_plan_for_figure(a.plan);

  worlds::LoadOptions load = plan ? plan->load_options() : worlds::LoadOptions{};
  load.seed = a.seed ? *a.seed : (plan ? plan->seed : 1);
  const worlds::World world = worlds::load_world(a.scene, load);
  render::SceneDesc scene = render::scene_from_world(world);
  if (plan) {
    scene.path = plan->segments;
    if (plan->start) scene.start = plan->start;
    if (plan->goal) scene.goal = plan->goal;
  }
  if (!layers.path) scene.start = scene.goal = std::nullopt;
  if (layers.octree) {
    const auto map = planner::PlanningMap::build(world);
    scene.leaves = render::free_leaf_boxes(map.octree(), world.grid);
    for (const auto& l : scene.leaves)
      scene.max_leaf_level = std::max(scene.max_leaf_level, l.level);
  }
  render::RenderOptions options;
  options.width = w;
  options.height = h;
  options.layers = layers;
  render::Renderer renderer(scene, options);
  // Fit to the world's geometry and the grid's footprint, not the octree's padding.
  Aabb bounds = scene.bounds();
  const render::Camera cam = render::fit_camera(*mode, bounds, double(w) / double(h));
  render::Image img;
  renderer.render(cam, {}, img);
  write_file_atomic(a.output, render::encode_png(img));
  std::printf(
      "figure   %s: %s, %s camera, %dx%d%s -> %s\n", world.source.c_str(), a.show.c_str(),
      a.camera.c_str(), w, h,
      layers.octree ? (", " + std::to_string(scene.leaves.size()) + " free leaves").c_str() : "",
      a.output.c_str());
  return kExitOk;
}

// ---- replay ----

}  // namespace

int run_replay(const ReplayArgs& a, std::optional<render::SceneDesc> world) {
  const auto mode = render::parse_camera_mode(a.camera);
  if (!mode || *mode == render::CameraMode::kSide) {
    throw InputError("--camera " + a.camera + ": expected chase, orbit, iso or top");
  }
  const auto [w, h] = parse_size(a.size, "--size");
  if (a.fps && !(*a.fps > 0 && *a.fps <= 240)) {
    std::ostringstream os;
    os << "--fps = " << *a.fps << ": must be in (0, 240]";
    throw InputError(os.str());
  }
  // Output: a video by extension, or a directory of PNGs (a trailing '/' or an existing dir).
  const std::filesystem::path out(a.output);
  std::error_code ec;
  const bool to_dir = a.output.ends_with('/') || std::filesystem::is_directory(out, ec);
  std::optional<render::VideoFormat> format;
  if (!to_dir) {
    format = render::video_format_for(out);
    if (!format) {
      throw InputError("-o " + a.output + ": expected FILE.mp4, FILE.webm or a directory DIR/");
    }
    OutputPlan outputs(a.mkdir);
    outputs.add_input(a.replay);
    outputs.add_output(out, "-o");
  } else {
    // The folder is the output, made below when absent; its own folder must exist.
    const std::filesystem::path folder = a.output.ends_with('/') ? out.parent_path() : out;
    OutputPlan outputs(a.mkdir);
    outputs.add_input(a.replay);
    outputs.add_output(
        std::filesystem::is_directory(folder, ec) ? folder / "frame_000000.png" : folder, "-o");
  }

  // First pass: check the whole file and learn its length and outcome before encoding.
  const render::ReplayFile scan = render::scan_replay_file(a.replay, a.fps);
  render::SceneDesc scene =
      world ? std::move(*world) : replay_scene(scan.header, a.scene, a.replay);
  render::VideoOptions vopt;
  vopt.width = w;
  vopt.height = h;
  vopt.fps = scan.fps;
  const double expected_frames = scan.expected_frames;
  if (!(expected_frames <= double(a.max_frames))) {
    std::ostringstream os;
    os << a.replay << ": " << expected_frames << " frames ("
       << scan.info.last_time_s - scan.info.first_time_s << " s at " << vopt.fps
       << " fps) exceed --max-frames " << a.max_frames << "; lower --fps or raise --max-frames";
    throw InputError(os.str());
  }
  std::unique_ptr<render::VideoEncoder> video;
  if (format) {
    vopt.format = *format;
    video = std::make_unique<render::VideoEncoder>(out, vopt);  // fails early without ffmpeg
  } else {
    std::filesystem::create_directories(out, ec);
    if (ec) throw InputError(a.output + ": cannot create directory (" + ec.message() + ")");
  }
  render::ReplayRenderOptions ropt;
  ropt.width = w;
  ropt.height = h;
  ropt.camera = *mode;
  ProgressOptions popt;
  popt.enabled = !a.quiet;
  Progress progress(popt);
  ProgressStage stage(&progress, "render", std::uint64_t(expected_frames), "frames");
  std::size_t n = 0;
  render::render_replay_file(a.replay, scan, std::move(scene), ropt, [&](const render::Image& img) {
    stage.advance();
    if (video) {
      video->write(img);
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06zu.png", n);
      write_file_atomic(out / name, render::encode_png(img));
    }
    ++n;
  });
  if (video) video->finish();
  std::printf("replay   %s: %zu frames at %g fps, %dx%d, %s camera -> %s\n", a.replay.c_str(), n,
              vopt.fps, w, h, a.camera.c_str(), a.output.c_str());
  return kExitOk;
}

namespace {

// ---- profile ----

struct ProfileArgs {
  std::string plan, vehicle, size = "1200x600", output;
  bool mkdir = false;
};

int run_profile(const ProfileArgs& a) {
  const auto [w, h] = parse_size(a.size, "--size");
  check_png_name(a.output);
  OutputPlan outputs(a.mkdir);
  outputs.add_input(a.plan);
  outputs.add_output(a.output, "-o");
  const experiment::PlanFile plan = experiment::read_plan_json(a.plan);
  if (plan.status != "ok") {
    throw InputError(a.plan + ": field 'status' = \"" + plan.status + "\": no path to plot");
  }
  // The step limit the plan was made with, unless --vehicle asks for another vehicle's.
  const std::string vehicle_name = !a.vehicle.empty() ? a.vehicle : plan.vehicle;
  const double max_step = !a.vehicle.empty()
                              ? vehicles::resolve_vehicle(a.vehicle).limits.max_step_m
                              : plan.max_step_m.value_or(0.0);
  // The surface under the track needs the scene; without it the profile shows the path only.
  std::optional<planner::PlanningMap> map;
  if (!plan.scene.empty()) {
    const PlanForFigure extra = read_plan_for_figure(a.plan);
    try {
      map = planner::PlanningMap::build(
          worlds::load_world(scene_named_by(a.plan, plan.scene), extra.load_options()));
    } catch (const InputError& e) {
      std::fprintf(stderr, "warning: %s: scene '%s' not loaded (%s): plotting the path only\n",
                   a.plan.c_str(), files::echo(plan.scene).c_str(), e.what());
    }
  }
  render::ProfileData data =
      render::profile_from_path(plan.path.points, plan.path.climbs, map ? &*map : nullptr);
  data.max_step_m = max_step;
  data.title =
      plan.scene + ", " + (vehicle_name.empty() ? "?" : vehicle_name) + ", " + plan.planner;
  write_file_atomic(a.output, render::encode_png(render::render_profile(data, w, h)));
  std::printf("profile  %s: %.2f m, %zu climbs, step limit %.3f m -> %s\n", a.plan.c_str(),
              plan.path_length_m, plan.path.climbs.size(), max_step, a.output.c_str());
  return kExitOk;
}

}  // namespace

Runner add_render_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Off-screen rendering: figures (PNG), replay videos, elevation profiles");
  cmd->require_subcommand(1);

  auto fig = std::make_shared<FigureArgs>();
  CLI::App* f = cmd->add_subcommand("figure", "A still figure of a scene, its octree and a plan");
  f->add_option("scene", fig->scene, kSceneHelp)->required();
  f->add_option("--plan", fig->plan, "A plan from groundstar plan --json to draw");
  f->add_option("--show", fig->show, "Layers, comma-separated: mesh,octree,path,grid");
  f->add_option("--camera", fig->camera, "iso | top | side (default iso)");
  f->add_option("--size", fig->size, "WIDTHxHEIGHT in pixels, even (default 1600x1200)");
  f->add_option("--seed", fig->seed, "Seed of a generated built-in scene (default: the plan's)");
  f->add_option("-o,--output", fig->output, "PNG file to write")->required();
  add_mkdir_flag(*f, fig->mkdir);

  auto rep = std::make_shared<ReplayArgs>();
  CLI::App* r = cmd->add_subcommand("replay", "A video (or PNG sequence) of a replay log");
  r->add_option("replay", rep->replay, "Replay file from groundstar sim --replay")->required();
  r->add_option("--scene", rep->scene, "The scene (default: the one the replay names)");
  r->add_option("--camera", rep->camera, "chase | orbit | iso | top (default chase)");
  r->add_option("--fps", rep->fps, "Frame rate (default: the replay's)");
  r->add_option("--max-frames", rep->max_frames,
                "Refuse replays that would render more frames (default 216000: 1 h at 60 fps)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100'000'000}));
  r->add_flag("-q,--quiet", rep->quiet, "No progress on stderr");
  add_mkdir_flag(*r, rep->mkdir);
  r->add_option("--size", rep->size, "WIDTHxHEIGHT in pixels, even (default 1280x720)");
  r->add_option("-o,--output", rep->output, "FILE.mp4, FILE.webm or DIR/ (PNG sequence)")
      ->required();

  auto prof = std::make_shared<ProfileArgs>();
  CLI::App* p = cmd->add_subcommand("profile", "Elevation profile of a plan (PNG)");
  p->add_option("plan", prof->plan, "Plan from groundstar plan --json")->required();
  p->add_option("--vehicle", prof->vehicle,
                "Vehicle whose step limit is drawn (default: the plan's)");
  p->add_option("--size", prof->size, "WIDTHxHEIGHT in pixels, even (default 1200x600)");
  p->add_option("-o,--output", prof->output, "PNG file to write")->required();
  add_mkdir_flag(*p, prof->mkdir);

  return [cmd, f, r, p, fig, rep, prof]() {
    if (cmd->got_subcommand(f)) return run_figure(*fig);
    if (cmd->got_subcommand(r)) return run_replay(*rep);
    if (cmd->got_subcommand(p)) return run_profile(*prof);
    return int(kExitBadInput);
  };
}

}  // namespace groundstar::cli
