#pragma once
// Renders replay frames: the scene, the vehicle's bodies at each frame's poses, a camera of
// the chosen mode and a text overlay (time, speed, the climb in progress, the outcome).

#include <memory>
#include <optional>

#include "groundstar/render/renderer.hpp"
#include "groundstar/sim/replay.hpp"

namespace groundstar::render {

struct ReplayRenderOptions {
  int width = 1280, height = 720;
  int samples = 4;
  CameraMode camera = CameraMode::kChase;
  double orbit_period_s = 30.0;  // one turn of the orbit camera
};

/// What a first pass over the replay found (ReplayInfo::scan): how many frames, when the
/// last one is, and how it ended.
struct ReplayInfo {
  std::size_t frames = 0;
  double first_time_s = 0.0, last_time_s = 0.0;
  std::optional<sim::ReplayEnd> end;
  static ReplayInfo scan(sim::ReplayReader& reader);
};

class ReplayRenderer {
 public:
  /// `scene`: the world (its bodies are replaced by the header's); the header's path is
  /// drawn, classified by classify_path. `context` null: the default off-screen context.
  ReplayRenderer(SceneDesc scene, const sim::ReplayHeader& header, const ReplayInfo& info,
                 const ReplayRenderOptions& options,
                 std::unique_ptr<OffscreenContext> context = nullptr);

  /// One frame with its overlay, into `out`.
  void render(const sim::ReplayFrame& frame, Image& out);
  const Renderer& renderer() const { return renderer_; }

 private:
  void overlay(const sim::ReplayFrame& frame, Image& out) const;

  sim::ReplayHeader header_;
  ReplayInfo info_;
  ReplayRenderOptions options_;
  Aabb bounds_;
  Renderer renderer_;
  std::optional<ChaseCamera> chase_;
  Camera still_;
};

}  // namespace groundstar::render
