#pragma once
// Cameras for figures and replays, fitted to the scene's bounds. z is up.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

#include "groundstar/common/geometry.hpp"

namespace groundstar::render {

enum class CameraMode { kIso, kTop, kSide, kChase, kOrbit };
[[nodiscard]] std::string_view to_string(CameraMode m);
/// "iso", "top", "side", "chase", "orbit"; nullopt otherwise.
[[nodiscard]] std::optional<CameraMode> parse_camera_mode(std::string_view s);

struct Camera {
  Vec3 eye = Vec3(0, -10, 10);
  Vec3 target = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  double fov_y_deg = 35.0;    // perspective
  bool orthographic = false;  // then half_height_m is the visible half height
  double half_height_m = 10.0;
  double near_m = 0.1, far_m = 1000.0;

  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;
  /// Pixel coordinates (x right, y down, pixel centres at +0.5) of a world point in a
  /// width x height image; nullopt when it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Vec3& p, int width, int height) const;
};

/// A still camera of `mode` (iso, top, side; orbit at `orbit_angle_rad` around the scene)
/// that shows all of `bounds` in an image of `aspect` (width / height), with a small margin.
/// Chase has no still form: it is treated as iso.
[[nodiscard]] Camera fit_camera(CameraMode mode, const Aabb& bounds, double aspect,
                                double orbit_angle_rad = 0.0);

/// Follows a vehicle from behind and above, smoothing position and heading with a time
/// constant so the view does not shake with the suspension. Deterministic: the same poses at
/// the same times give the same cameras.
class ChaseCamera {
 public:
  /// `vehicle_length_m` sets the distance; `scene` bounds the far plane.
  ChaseCamera(double vehicle_length_m, const Aabb& scene, double time_constant_s = 0.6);
  Camera update(const Vec3& position, const Eigen::Quaterniond& orientation, double time_s);

 private:
  double length_m_, tau_s_, far_m_;
  bool started_ = false;
  double last_t_ = 0.0;
  Vec3 target_ = Vec3::Zero();
  double heading_ = 0.0;  // radians, unwrapped
};

}  // namespace groundstar::render
