#include "groundstar/render/replay_render.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/render/replay_player.hpp"

namespace groundstar::render {
namespace {

SceneDesc with_replay(SceneDesc scene, const sim::ReplayHeader& header) {
  scene.bodies = header.bodies;
  if (!header.path.empty()) {
    scene.path = classify_path(header.path, scene.floor_z);
    scene.start = header.path.front();
    scene.goal = header.path.back();
  }
  return scene;
}

double body_length(const sim::ReplayHeader& h) {
  for (const sim::ReplayBody& b : h.bodies) {
    if (b.shape == sim::ReplayBody::Shape::kBox) return 2.0 * b.half_extents_m.x();
  }
  return 0.6;
}

RenderOptions render_options(const ReplayRenderOptions& o, const sim::ReplayHeader& h) {
  RenderOptions r;
  r.width = o.width;
  r.height = o.height;
  r.samples = o.samples;
  r.layers.octree = false;
  // Close behind the vehicle, a path as wide as the scene would call for hides it.
  if (o.camera == CameraMode::kChase) r.path_half_width_m = 0.05 * body_length(h);
  return r;
}

}  // namespace

ReplayInfo ReplayInfo::scan(sim::ReplayReader& reader) {
  ReplayInfo info;
  sim::ReplayFrame f;
  while (reader.next(f)) {
    if (info.frames == 0) info.first_time_s = f.time_s;
    info.last_time_s = f.time_s;
    ++info.frames;
  }
  info.end = reader.end();
  return info;
}

ReplayRenderer::ReplayRenderer(SceneDesc scene, const sim::ReplayHeader& header,
                               const ReplayInfo& info, const ReplayRenderOptions& options,
                               std::unique_ptr<OffscreenContext> context)
    : header_(header),
      info_(info),
      options_(options),
      bounds_(with_replay(scene, header).bounds()),
      renderer_(with_replay(std::move(scene), header), render_options(options, header),
                std::move(context)) {
  const double aspect = double(options.width) / double(options.height);
  if (options.camera == CameraMode::kChase) {
    chase_.emplace(body_length(header), bounds_);
  } else {
    still_ = fit_camera(options.camera, bounds_, aspect);
  }
}

void ReplayRenderer::render(const sim::ReplayFrame& frame, Image& out) {
  Camera cam = still_;
  if (chase_ && !frame.poses.empty()) {
    cam = chase_->update(frame.poses[0].position_m, frame.poses[0].orientation, frame.time_s);
  } else if (options_.camera == CameraMode::kOrbit) {
    const double angle = 2.0 * std::numbers::pi * (frame.time_s - info_.first_time_s) /
                         std::max(options_.orbit_period_s, 1e-3);
    cam = fit_camera(CameraMode::kOrbit, bounds_, double(options_.width) / double(options_.height),
                     angle);
  }
  renderer_.render(cam, frame.poses, out);
  overlay(frame, out);
}

void ReplayRenderer::overlay(const sim::ReplayFrame& frame, Image& out) const {
  const int scale = std::max(1, out.height() / 240);
  const Rgb fg{255, 255, 255}, bg{20, 24, 32};
  char line[160];
  std::string text = header_.scene + "  " + header_.vehicle + "\n";
  std::snprintf(line, sizeof line, "t %6.2f s   speed %5.2f m/s", frame.time_s, frame.speed_m_s);
  text += line;
  if (frame.climb >= 0 && std::size_t(frame.climb) < header_.climbs.size()) {
    std::snprintf(line, sizeof line, "\nclimb %d of %zu: %.2f m at %.1f m", frame.climb + 1,
                  header_.climbs.size(), header_.climbs[std::size_t(frame.climb)].height_m,
                  header_.climbs[std::size_t(frame.climb)].at_m);
    text += line;
  } else if (!header_.climbs.empty()) {
    std::snprintf(line, sizeof line, "\n%zu climb(s) planned", header_.climbs.size());
    text += line;
  }
  const int margin = 6 * scale;
  draw_label(out, margin, margin, text, fg, bg, scale, 0.6);
  // The outcome over the last two seconds.
  if (info_.end && frame.time_s >= info_.last_time_s - 2.0) {
    std::string o = "outcome: " + info_.end->outcome;
    if (!info_.end->reason.empty()) o += " - " + info_.end->reason;
    const int max_chars = std::max(8, (out.width() - 2 * margin) / (6 * scale));
    if (int(o.size()) > max_chars) o = o.substr(0, std::size_t(max_chars - 3)) + "...";
    const Rgb col = info_.end->outcome == "reached" ? Rgb{120, 240, 120} : Rgb{255, 120, 100};
    draw_label(out, margin, out.height() - margin - text_height(o, scale), o, col, bg, scale, 0.6);
  }
}

namespace {

std::unique_ptr<std::ifstream> open_replay(const std::string& file) {
  files::check_input_file(file, files::kMaxReplayFileBytes, file);
  auto in = std::make_unique<std::ifstream>(file, std::ios::binary);
  if (!*in) throw InputError(file + ": cannot open replay file (unreadable)");
  return in;
}

}  // namespace

ReplayFile scan_replay_file(const std::string& file, std::optional<double> fps) {
  auto in = open_replay(file);
  sim::ReplayReader reader(*in, file);
  ReplayFile r;
  r.header = reader.header();
  r.info = ReplayInfo::scan(reader);
  if (r.info.frames == 0) throw InputError(file + ": the replay has no frames");
  r.fps = fps.value_or(r.header.rate_hz);
  r.expected_frames = std::floor((r.info.last_time_s - r.info.first_time_s) * r.fps) + 1.0;
  return r;
}

std::size_t render_replay_file(const std::string& file, const ReplayFile& scan, SceneDesc scene,
                               const ReplayRenderOptions& options,
                               const std::function<void(const Image&)>& sink) {
  ReplayRenderer renderer(std::move(scene), scan.header, scan.info, options);
  auto in = open_replay(file);
  sim::ReplayReader reader(*in, file);
  ReplayPlayer player(reader, scan.fps);
  sim::ReplayFrame frame;
  Image img;
  std::size_t n = 0;
  while (player.next(frame)) {
    renderer.render(frame, img);
    sink(img);
    ++n;
  }
  return n;
}

}  // namespace groundstar::render
