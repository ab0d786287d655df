#pragma once
// Draws a SceneDesc off-screen with OpenGL 3.3+ core: a multisampled framebuffer with depth,
// directional plus ambient light, read back as an RGB image with row 0 at the top.

#include <memory>
#include <span>
#include <string>

#include "groundstar/render/camera.hpp"
#include "groundstar/render/context.hpp"
#include "groundstar/render/image.hpp"
#include "groundstar/render/scene.hpp"
#include "groundstar/sim/simulation.hpp"

namespace groundstar::render {

/// The background where nothing is drawn, exactly (a multisample resolve of a uniform
/// region keeps it).
inline constexpr Rgb kBackground{236, 241, 247};
inline constexpr Rgb kObstacleGrey{158, 158, 158};  // before lighting
inline constexpr Rgb kPathGround{214, 28, 28};
inline constexpr Rgb kPathObstacle{20, 20, 20};
inline constexpr Rgb kPathClimb{255, 150, 0};
inline constexpr Rgb kPathDrop{200, 0, 200};
inline constexpr Rgb kStartYellow{250, 210, 0};
inline constexpr Rgb kGoalGreen{20, 180, 40};

/// Largest image side accepted (and what llvmpipe supports).
inline constexpr int kMaxImageSide = 8192;

struct RenderOptions {
  int width = 1280;
  int height = 720;
  int samples = 4;  // multisample anti-aliasing; 1 = none
  Layers layers;
  /// Path tube half width; 0: from the scene's size.
  double path_half_width_m = 0.0;
};

/// Checks a frame size: both sides even, in [2, kMaxImageSide]. Throws InputError naming
/// `what` (e.g. "--size 801x600").
void check_image_size(int width, int height, const std::string& what);

class Renderer {
 public:
  /// Uploads the scene once.
  /// @param scene what to draw (scene_from_world and the layers' data).
  /// @param options frame size, anti-aliasing and layers.
  /// @param context an OpenGL context to draw in; null: make_default_context() (OSMesa).
  /// @throws std::runtime_error if the context or GL setup fails; InputError for a bad size
  ///   (check_image_size).
  Renderer(const SceneDesc& scene, const RenderOptions& options,
           std::unique_ptr<OffscreenContext> context = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6 on llvmpipe ... via OSMesa".
  std::string info() const;
  /// A half width the path tube gets for this scene.
  double path_half_width_m() const;

  /// Draws the scene and the bodies at `poses` (in SceneDesc::bodies order; empty: none)
  /// and reads the frame into `out` (resized as needed).
  void render(const Camera& camera, std::span<const sim::Pose> poses, Image& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace groundstar::render
