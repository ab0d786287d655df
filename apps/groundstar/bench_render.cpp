// `groundstar bench render`: frames per second of off-screen rendering and of rendering plus
// H.264 encoding, for a mission's replay at 1280x720.

#include "bench_render.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_scale.hpp"
#include "bench_sim.hpp"
#include "commands.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/render/replay_render.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/sim/simulation.hpp"
#include "render_cli.hpp"

namespace groundstar::cli {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

int run_render_bench(const RenderBenchArgs& args) {
  constexpr int kWidth = 1280, kHeight = 720;
  const BenchMission mission = plan_bench_mission(args.scene, args.vehicle, "bench render");
  const worlds::World& world = mission.world;
  const vehicles::VehicleSpec& vehicle = mission.vehicle;
  const planner::PlanResult& plan = mission.plan;
  std::stringstream replay_text;
  sim::SimOutputs outputs;
  outputs.replay = &replay_text;
  const sim::MissionReport report = sim::run_mission(
      world, vehicle, sim::MissionPath::from_draped(plan.path), sim::SimParams{}, outputs);
  const std::string replay = replay_text.str();

  const auto reader_for = [&](std::istringstream& in) { return sim::ReplayReader(in, "bench"); };
  std::istringstream scan_in(replay);
  sim::ReplayReader scan = reader_for(scan_in);
  const sim::ReplayHeader header = scan.header();
  const render::ReplayInfo info = render::ReplayInfo::scan(scan);
  const double duration = info.last_time_s - info.first_time_s + 1.0 / header.rate_hz;

  render::ReplayRenderOptions ropt;
  ropt.width = kWidth;
  ropt.height = kHeight;
  ropt.camera = render::CameraMode::kChase;
  std::printf(
      "groundstar bench render: %s, %s, %s; %zu frames (%.1f s at %g Hz), %dx%d, chase camera, "
      "4x MSAA\n",
      world.source.c_str(), vehicle.name.c_str(),
      std::string(sim::to_string(report.outcome)).c_str(), info.frames, duration, header.rate_hz,
      kWidth, kHeight);

  nlohmann::json records = nlohmann::json::array();
  const auto run = [&](bool encode) {
    render::ReplayRenderer renderer(replay_scene(header, args.scene, "bench"), header, info, ropt);
    std::istringstream in(replay);
    sim::ReplayReader reader = reader_for(in);
    const std::filesystem::path video_path =
        std::filesystem::temp_directory_path() /
        ("groundstar-bench-render-" + std::to_string(::getpid()) + ".mp4");
    std::unique_ptr<render::VideoEncoder> video;
    if (encode) {
      render::VideoOptions vopt;
      vopt.width = kWidth;
      vopt.height = kHeight;
      vopt.fps = header.rate_hz;
      video = std::make_unique<render::VideoEncoder>(video_path, vopt);
    }
    sim::ReplayFrame frame;
    render::Image img;
    std::size_t n = 0;
    const auto t0 = Clock::now();
    while (reader.next(frame)) {
      renderer.render(frame, img);
      if (video) video->write(img);
      ++n;
    }
    if (video) video->finish();
    const double wall = seconds_since(t0);
    std::uintmax_t bytes = 0;
    if (video) {
      std::error_code ec;
      bytes = std::filesystem::file_size(video_path, ec);
      std::filesystem::remove(video_path, ec);
    }
    const double fps = wall > 0 ? double(n) / wall : 0.0;
    const char* name = encode ? "render + mp4" : "render";
    std::printf("%-14s %6zu frames %8.2f s %8.1f frames/s %7.2fx real time%s\n", name, n, wall, fps,
                fps / header.rate_hz, encode ? (", " + format_bytes(double(bytes))).c_str() : "");
    if (!encode) std::printf("%-14s %s\n", "context", renderer.renderer().info().c_str());
    records.push_back({{"case", name},
                       {"scene", world.source},
                       {"frames", n},
                       {"wall_s", wall},
                       {"frames_per_s", fps},
                       {"real_time_factor", fps / header.rate_hz},
                       {"width", kWidth},
                       {"height", kHeight}});
  };
  run(false);
  if (render::program_available("ffmpeg")) {
    run(true);
  } else {
    std::printf("%-14s skipped: ffmpeg not found\n", "render + mp4");
  }
  if (!args.json.empty()) write_file_atomic(args.json, records.dump(1) + "\n");
  return kExitOk;
}

}  // namespace groundstar::cli
