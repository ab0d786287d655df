#pragma once
// Renders replay frames: the scene, the vehicle's bodies at each frame's poses, a camera of
// the chosen mode and a text overlay (time, speed, the climb in progress, the outcome).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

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

/// A replay file read through once and checked: its header, what ReplayInfo::scan found, and how
/// many frames it plays as at `fps`.
struct ReplayFile {
  sim::ReplayHeader header;
  ReplayInfo info;
  double fps = 0.0;            ///< the output rate (frames per second)
  double expected_frames = 0;  ///< floor(span x fps) + 1
};

/// Reads and checks the whole replay file (at most files::kMaxReplayFileBytes).
/// @param file the groundstar.replay file (JSON lines).
/// @param fps the output rate; empty: the replay's own.
/// @throws InputError for an unreadable, malformed or frameless replay (naming the file).
[[nodiscard]] ReplayFile scan_replay_file(const std::string& file, std::optional<double> fps);

/// Renders every output frame of the replay `file` (as scan_replay_file read it) over `scene`
/// and hands each image, in order, to `sink`; returns how many.
/// @throws InputError if the file changed into a malformed one since the scan; what `sink`
///   throws.
std::size_t render_replay_file(const std::string& file, const ReplayFile& scan, SceneDesc scene,
                               const ReplayRenderOptions& options,
                               const std::function<void(const Image&)>& sink);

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
