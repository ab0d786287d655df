#pragma once
// Path following for ground vehicles: arc-length progress tracking and regulated pure
// pursuit (Macenski et al., 2023) with skid-steer wheel speeds. No physics in here.

#include <algorithm>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/sim/mission.hpp"

namespace groundstar::sim {

/// A polyline with arc length, and the vehicle's progress along it.
class PathTracker {
 public:
  /// Preconditions: at least two points. Repeated points are dropped.
  explicit PathTracker(const std::vector<Vec3>& points);

  struct Projection {
    double s_m = 0.0;            // arc length of the closest point
    double cross_track_m = 0.0;  // distance to it (3D)
    Vec3 point = Vec3::Zero();
  };
  /// The closest path point to `p` within a window around the previous projection, so a
  /// path that passes over or near itself (a bridge, a hairpin) is followed in order.
  Projection project(const Vec3& p);
  /// From now on projections lie at or beyond arc length `s_m`: a turn in place made there
  /// is not gone back over, where the route doubles back on itself after it.
  void keep_beyond(double s_m) { floor_s_ = std::max(floor_s_, s_m); }

  double length_m() const { return s_.back(); }
  /// The point at arc length s (clamped to the path).
  Vec3 point_at(double s) const;
  const std::vector<Vec3>& points() const { return points_; }

 private:
  std::vector<Vec3> points_;
  std::vector<double> s_;  // cumulative arc length at each point
  double last_s_ = 0.0;
  double floor_s_ = 0.0;
};

/// A planar vehicle state for the controller.
struct PlanarState {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double speed_m_s = 0.0;
};

struct DriveCommand {
  double speed_m_s = 0.0;
  double curvature_1_m = 0.0;
  bool turn_in_place = false;
  double yaw_rate_rad_s = 0.0;  // only when turning in place
};

/// Regulated pure pursuit: look-ahead scaled with speed, speed cut on tight curves, before
/// planned climbs and near the goal, and acceleration-limited.
class PurePursuit {
 public:
  using Config = PursuitConfig;
  /// `pivots`: turns in place the plan asks for, in path order. Before one the controller
  /// aims along the arriving segment, not past the corner, and slows to stop on it; there it
  /// stops, turns in place to the planned heading (within kPivotDoneRad), then drives on.
  PurePursuit(const Config& config, std::vector<PlannedClimb> climbs,
              std::vector<PlannedPivot> pivots = {});

  /// One control step of `dt_s`, from the vehicle's state and its progress on `path`.
  DriveCommand update(const PlanarState& state, double progress_m, const PathTracker& path,
                      double dt_s);
  /// Standstill, as after a tilt guard stop; the pivots done stay done.
  void reset() { last_speed_ = 0.0; }
  /// Planned pivots done so far, and whether the last command was (stopping for) one.
  std::size_t pivots_done() const { return next_pivot_; }
  bool pivoting() const { return pivoting_; }
  /// Where the last pivot made lies (arc length, metres); 0 before the first.
  double pivoted_at_m() const { return next_pivot_ > 0 ? pivots_[next_pivot_ - 1].at_m : 0.0; }

  static constexpr double kPivotDoneRad = 0.03;
  /// A pivot waits until the vehicle rolls slower than this (m/s).
  static constexpr double kPivotStopMS = 0.05;
  /// A pivot starts once the progress is this close to it (metres).
  static constexpr double kPivotArriveM = 0.02;

 private:
  Config config_;
  std::vector<PlannedClimb> climbs_;
  std::vector<PlannedPivot> pivots_;
  std::size_t next_pivot_ = 0;
  bool pivoting_ = false;
  bool turning_ = false;  // arrived at the next pivot, turning until done
  double last_speed_ = 0.0;
};

struct WheelSpeeds {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

/// Skid-steer wheel speeds for a command: v ± ω·track/2 over the wheel radius, scaled down
/// together so neither side exceeds `max_wheel_speed_rad_s`.
[[nodiscard]] WheelSpeeds skid_steer_wheel_speeds(const DriveCommand& cmd, double track_m,
                                                  double wheel_radius_m,
                                                  double max_wheel_speed_rad_s);

}  // namespace groundstar::sim
