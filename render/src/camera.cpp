#include "groundstar/render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace groundstar::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::array<Vec3, 8> corners(const Aabb& b) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[std::size_t(i)] = Vec3(i & 1 ? b.max.x() : b.min.x(), i & 2 ? b.max.y() : b.min.y(),
                             i & 4 ? b.max.z() : b.min.z());
  }
  return c;
}

// Sets near and far so the whole box lies between them.
void fit_depth(Camera& cam, const Aabb& b) {
  const Vec3 f = (cam.target - cam.eye).normalized();
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const Vec3& p : corners(b)) {
    const double d = (p - cam.eye).dot(f);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double extent = std::max(b.size().norm(), 1e-3);
  cam.far_m = std::max(hi * 1.05, extent * 1e-3);
  cam.near_m = std::clamp(lo * 0.9, cam.far_m * 1e-4, cam.far_m * 0.5);
}

}  // namespace

std::string_view to_string(CameraMode m) {
  switch (m) {
    case CameraMode::kIso:
      return "iso";
    case CameraMode::kTop:
      return "top";
    case CameraMode::kSide:
      return "side";
    case CameraMode::kChase:
      return "chase";
    case CameraMode::kOrbit:
      return "orbit";
  }
  return "?";
}

std::optional<CameraMode> parse_camera_mode(std::string_view s) {
  for (const CameraMode m : {CameraMode::kIso, CameraMode::kTop, CameraMode::kSide,
                             CameraMode::kChase, CameraMode::kOrbit}) {
    if (s == to_string(m)) return m;
  }
  return std::nullopt;
}

Eigen::Matrix4d Camera::view() const {
  const Vec3 f = (target - eye).normalized();
  Vec3 s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Vec3::UnitY());
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double n = near_m, f = far_m;
  if (orthographic) {
    const double t = half_height_m, r = half_height_m * aspect;
    p(0, 0) = 1.0 / r;
    p(1, 1) = 1.0 / t;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y_deg * kDeg);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

std::optional<Eigen::Vector2d> Camera::project(const Vec3& p, int width, int height) const {
  const Eigen::Vector4d clip =
      projection(double(width) / double(height)) * view() * Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
  if (clip.w() <= 0) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Eigen::Vector2d((x + 1.0) * 0.5 * width, (1.0 - y) * 0.5 * height);
}

Camera fit_camera(CameraMode mode, const Aabb& bounds_in, double aspect, double orbit_angle_rad) {
  Aabb bounds = bounds_in;
  if (bounds.empty()) {
    bounds.extend(Vec3(-1, -1, 0));
    bounds.extend(Vec3(1, 1, 1));
  }
  const Vec3 center = 0.5 * (bounds.min + bounds.max);
  constexpr double kMargin = 1.06;
  Camera cam;
  cam.target = center;
  if (mode == CameraMode::kTop) {
    // Straight down, x to the right and y up in the image.
    cam.orthographic = true;
    cam.up = Vec3::UnitY();
    const Vec3 half = 0.5 * bounds.size();
    cam.half_height_m = kMargin * std::max({half.y(), half.x() / aspect, 1e-3});
    cam.eye = center + Vec3(0, 0, half.z() + std::max(half.norm(), 1.0));
    fit_depth(cam, bounds);
    return cam;
  }
  double azimuth = 240.0 * kDeg, elevation = 35.0 * kDeg;  // iso: from the (-x, -y) corner
  if (mode == CameraMode::kSide) {
    azimuth = 270.0 * kDeg;
    elevation = 12.0 * kDeg;
  } else if (mode == CameraMode::kOrbit) {
    azimuth += orbit_angle_rad;
    elevation = 30.0 * kDeg;
  }
  const Vec3 toward_eye(std::cos(elevation) * std::cos(azimuth),
                        std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const Vec3 f = -toward_eye;
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  const Vec3 u = s.cross(f);
  const double ty = std::tan(0.5 * cam.fov_y_deg * kDeg) / kMargin;
  const double tx = ty * aspect;
  // The smallest distance from the aim point at which every corner is inside the frustum;
  // then move the aim point so the projected box is centred (perspective makes the near
  // corners larger), and fit again.
  Vec3 aim = center;
  double dist = 0.0;
  for (int iter = 0; iter < 4; ++iter) {
    dist = 0.0;
    for (const Vec3& p : corners(bounds)) {
      const Vec3 q = p - aim;
      const double depth = q.dot(f);
      dist = std::max({dist, std::abs(q.dot(s)) / tx - depth, std::abs(q.dot(u)) / ty - depth});
    }
    dist = std::max(dist, 1e-2);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec3& p : corners(bounds)) {
      const Vec3 q = p - aim;
      const double depth = dist + q.dot(f);
      x0 = std::min(x0, q.dot(s) / depth);
      x1 = std::max(x1, q.dot(s) / depth);
      y0 = std::min(y0, q.dot(u) / depth);
      y1 = std::max(y1, q.dot(u) / depth);
    }
    aim += dist * (0.5 * (x0 + x1) * s + 0.5 * (y0 + y1) * u);
  }
  cam.target = aim;
  cam.eye = aim - f * dist;
  cam.up = Vec3::UnitZ();
  fit_depth(cam, bounds);
  return cam;
}

ChaseCamera::ChaseCamera(double vehicle_length_m, const Aabb& scene, double time_constant_s)
    : length_m_(std::max(vehicle_length_m, 0.1)),
      tau_s_(time_constant_s),
      far_m_(std::max(scene.size().norm() * 2.0, 10.0 * length_m_)) {}

Camera ChaseCamera::update(const Vec3& position, const Eigen::Quaterniond& orientation,
                           double time_s) {
  const Vec3 forward = orientation * Vec3::UnitX();
  double heading = std::atan2(forward.y(), forward.x());
  if (!started_) {
    started_ = true;
    target_ = position;
    heading_ = heading;
  } else {
    const double dt = std::max(time_s - last_t_, 0.0);
    const double a = tau_s_ > 0 ? 1.0 - std::exp(-dt / tau_s_) : 1.0;
    target_ += a * (position - target_);
    // Unwrap the heading next to the smoothed one, then follow it.
    while (heading - heading_ > std::numbers::pi) heading -= 2 * std::numbers::pi;
    while (heading - heading_ < -std::numbers::pi) heading += 2 * std::numbers::pi;
    heading_ += a * (heading - heading_);
  }
  last_t_ = time_s;
  const double back = std::max(4.0 * length_m_, 1.5);
  Camera cam;
  cam.fov_y_deg = 50.0;
  cam.target = target_ + Vec3(0, 0, 0.15 * back);
  cam.eye = target_ + Vec3(-std::cos(heading_) * back, -std::sin(heading_) * back, 0.6 * back);
  cam.up = Vec3::UnitZ();
  cam.near_m = 0.02 * back;
  cam.far_m = far_m_;
  return cam;
}

}  // namespace groundstar::render
