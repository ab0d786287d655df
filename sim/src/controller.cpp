#include "groundstar/sim/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace groundstar::sim {
namespace {

// Window of arc length searched around the previous projection: generous ahead (the
// vehicle may cut a corner), short behind (it rarely reverses far).
constexpr double kBehindM = 1.0;
constexpr double kAheadM = 3.0;

}  // namespace

PathTracker::PathTracker(const std::vector<Vec3>& points) {
  for (const Vec3& p : points) {
    if (!points_.empty() && (p - points_.back()).norm() < 1e-9) continue;
    points_.push_back(p);
  }
  if (points_.size() == 1) points_.push_back(points_.back() + Vec3(1e-6, 0, 0));
  s_.resize(points_.size(), 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    s_[i] = s_[i - 1] + (points_[i] - points_[i - 1]).norm();
  }
}

PathTracker::Projection PathTracker::project(const Vec3& p) {
  Projection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const double lo = std::max(floor_s_, last_s_ - kBehindM), hi = last_s_ + kAheadM;
  // Segments are few near the window; a linear scan from the first candidate is enough.
  auto first = std::upper_bound(s_.begin(), s_.end(), lo);
  std::size_t i = first == s_.begin() ? 0 : std::size_t(first - s_.begin()) - 1;
  for (; i + 1 < points_.size() && s_[i] <= hi; ++i) {
    const Vec3& a = points_[i];
    const Vec3 ab = points_[i + 1] - a;
    const double len2 = ab.squaredNorm();
    // Within the segment, and not before the floor.
    const double t_floor =
        s_[i + 1] > floor_s_ && s_[i] < floor_s_ ? (floor_s_ - s_[i]) / (s_[i + 1] - s_[i]) : 0.0;
    if (s_[i + 1] < floor_s_) continue;
    const double t = std::clamp((p - a).dot(ab) / len2, t_floor, 1.0);
    const Vec3 q = a + t * ab;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s_m = s_[i] + t * (s_[i + 1] - s_[i]);
      best.point = q;
    }
  }
  best.cross_track_m = std::sqrt(best_d2);
  last_s_ = best.s_m;
  return best;
}

Vec3 PathTracker::point_at(double s) const {
  if (s <= 0.0) return points_.front();
  if (s >= s_.back()) return points_.back();
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = std::size_t(it - s_.begin()) - 1;
  const double t = (s - s_[i]) / (s_[i + 1] - s_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

PurePursuit::PurePursuit(const Config& config, std::vector<PlannedClimb> climbs,
                         std::vector<PlannedPivot> pivots)
    : config_(config), climbs_(std::move(climbs)), pivots_(std::move(pivots)) {}

DriveCommand PurePursuit::update(const PlanarState& state, double progress_m,
                                 const PathTracker& path, double dt_s) {
  const Config& c = config_;
  const double lookahead = std::clamp(c.lookahead_time_s * std::abs(state.speed_m_s),
                                      c.lookahead_min_m, c.lookahead_max_m);
  const double remaining = std::max(0.0, path.length_m() - progress_m);
  // A planned pivot ahead: turn there once arrived; until then aim along the arriving
  // segment (its line beyond the corner), so the corner is not cut.
  const PlannedPivot* pivot = next_pivot_ < pivots_.size() ? &pivots_[next_pivot_] : nullptr;
  pivoting_ = false;
  // Once arrived the turn holds until done: the progress measured while turning jitters
  // across the arrival mark.
  if (pivot && (turning_ || progress_m >= pivot->at_m - kPivotArriveM)) {
    turning_ = true;
    const double err = std::remainder(pivot->heading_rad - state.yaw_rad, 2.0 * std::numbers::pi);
    if (std::abs(err) > kPivotDoneRad) {
      DriveCommand cmd;
      last_speed_ = 0.0;
      pivoting_ = true;
      // Stopped first: a turn started rolling skids the body sideways off the line.
      if (std::abs(state.speed_m_s) > kPivotStopMS) return cmd;
      cmd.turn_in_place = true;
      // Slower near the end, so it stops on the heading instead of past it.
      const double rate = std::clamp(2.0 * std::abs(err), 0.15, c.turn_rate_rad_s);
      cmd.yaw_rate_rad_s = std::copysign(rate, err);
      return cmd;
    }
    ++next_pivot_;
    turning_ = false;
    pivot = next_pivot_ < pivots_.size() ? &pivots_[next_pivot_] : nullptr;
  }
  Vec3 target = path.point_at(progress_m + lookahead);
  if (pivot && progress_m + lookahead > pivot->at_m) {
    const Vec3 corner = path.point_at(pivot->at_m);
    Vec3 in = corner - path.point_at(pivot->at_m - 0.1);
    in.z() = 0.0;
    if (in.norm() > 1e-9)
      target = corner + (progress_m + lookahead - pivot->at_m) * in.normalized();
  }
  const Eigen::Vector2d d = target.head<2>() - state.position_m;
  // The target in the vehicle's frame.
  const double cy = std::cos(state.yaw_rad), sy = std::sin(state.yaw_rad);
  const double x = cy * d.x() + sy * d.y();
  const double y = -sy * d.x() + cy * d.y();
  const double dist2 = std::max(x * x + y * y, 1e-6);
  const double heading_error = std::atan2(y, x);

  DriveCommand cmd;
  if (std::abs(heading_error) > c.turn_in_place_rad && remaining > 1e-3) {
    cmd.turn_in_place = true;
    cmd.yaw_rate_rad_s = std::copysign(c.turn_rate_rad_s, heading_error);
    last_speed_ = 0.0;
    return cmd;
  }
  cmd.curvature_1_m = 2.0 * y / dist2;

  double v = c.cruise_speed_m_s;
  const double radius = 1.0 / std::max(std::abs(cmd.curvature_1_m), 1e-9);
  if (radius < c.min_turn_radius_m) v *= radius / c.min_turn_radius_m;
  for (const PlannedClimb& climb : climbs_) {
    const double ahead = climb.at_m - progress_m;
    if (ahead <= c.climb_slowdown_m && ahead >= -c.climb_pass_m) {
      v = std::min(v, c.climb_speed_m_s);
    }
  }
  v = std::min(v, std::sqrt(2.0 * c.goal_decel_m_s2 * remaining) + 0.05);
  if (pivot) {
    const double to_pivot = std::max(0.0, pivot->at_m - progress_m);
    v = std::min(v, std::sqrt(2.0 * c.goal_decel_m_s2 * to_pivot) + 0.02);
  }
  // Acceleration limit (braking is left to the motors' torque cap).
  v = std::min(v, last_speed_ + c.accel_m_s2 * dt_s);
  v = std::max(v, 0.0);
  last_speed_ = v;
  cmd.speed_m_s = v;
  return cmd;
}

WheelSpeeds skid_steer_wheel_speeds(const DriveCommand& cmd, double track_m, double wheel_radius_m,
                                    double max_wheel_speed_rad_s) {
  const double yaw_rate =
      cmd.turn_in_place ? cmd.yaw_rate_rad_s : cmd.speed_m_s * cmd.curvature_1_m;
  const double v = cmd.turn_in_place ? 0.0 : cmd.speed_m_s;
  WheelSpeeds w{(v - yaw_rate * track_m / 2) / wheel_radius_m,
                (v + yaw_rate * track_m / 2) / wheel_radius_m};
  const double peak = std::max(std::abs(w.left_rad_s), std::abs(w.right_rad_s));
  if (peak > max_wheel_speed_rad_s) {
    const double k = max_wheel_speed_rad_s / peak;
    w.left_rad_s *= k;
    w.right_rad_s *= k;
  }
  return w;
}

}  // namespace groundstar::sim
