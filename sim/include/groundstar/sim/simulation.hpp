#pragma once
// A headless physics run of one vehicle driving one path through one world.
//
// The World and VehicleSpec are immutable inputs; a Simulation owns the mutable state and
// advances it in fixed control ticks. The same inputs always give bit-identical results:
// bodies are created in a fixed order, the time step never varies and nothing is random.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>

#include "groundstar/sim/mission.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::sim {

/// A rigid-body pose in the world frame.
struct Pose {
  Vec3 position_m = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// What the controller sees and does at one control tick.
struct SimState {
  double time_s = 0.0;
  std::uint64_t step = 0;
  Pose chassis;
  double speed_m_s = 0.0;  // chassis speed along its heading (negative when reversing)
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double progress_m = 0.0;     // arc length of the closest path point
  double cross_track_m = 0.0;  // distance to the path
  double cmd_speed_m_s = 0.0;
  double cmd_curvature_1_m = 0.0;
  double left_wheel_cmd_rad_s = 0.0, right_wheel_cmd_rad_s = 0.0;
  double max_motor_torque_nm = 0.0;  // largest |torque| of any motor over the last tick
  double max_wheel_slip = 0.0;
  int active_climb = -1;  // index into the path's climbs while on one, else -1
  bool chassis_contact = false;
  bool finished = false;
};

/// One wheel's suspension and ground contact over the last physics step (SI units).
struct WheelState {
  /// The hub's rise above its unloaded place on the chassis, along the chassis' z (the
  /// spring's compression; negative when extended).
  double compression_m = 0.0;
  /// What the suspension joint pushes the wheel down with, along the chassis' z (spring,
  /// damper and travel stops).
  double suspension_force_n = 0.0;
  /// The normal force the world's static bodies (floor, boxes, mesh) press the wheel with.
  double ground_force_n = 0.0;
  /// Spin about the axle relative to the chassis, positive rolling forward.
  double spin_rad_s = 0.0;
};

/// Optional streams a run writes as it goes (nullptr: not written).
struct SimOutputs {
  std::ostream* telemetry_csv = nullptr;  // one row per control tick
  std::ostream* replay = nullptr;         // groundstar.replay v1, JSON lines
  /// The seed the world was generated with, recorded in the replay so a renderer loads the
  /// same world (a generated scene's source names no seed).
  std::optional<std::uint64_t> scene_seed;
};

class Simulation {
 public:
  /// Builds the physics world and places the vehicle at the path's start, facing along it.
  /// Throws InputError if the vehicle cannot be simulated (legged) or the path has fewer
  /// than two points. `world`, `vehicle` and `path` are copied where needed; outputs must
  /// outlive the Simulation.
  Simulation(const worlds::World& world, const vehicles::VehicleSpec& vehicle, MissionPath path,
             const SimParams& params = {}, const SimOutputs& outputs = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one control tick. Returns false once the mission has ended.
  bool tick();
  /// Runs ticks until the mission ends; returns the report.
  MissionReport run();
  /// Back to time zero with a freshly built physics world. The outputs are detached: they
  /// hold the first run, and streams cannot be rewound.
  void reset();

  const SimState& state() const;
  /// The report so far (final once state().finished).
  MissionReport report() const;
  /// Bodies in replay order, their current poses (chassis first, then wheels).
  std::vector<Pose> body_poses() const;
  /// The wheels in body_poses order (left side front to back, then the right side).
  std::vector<WheelState> wheel_states() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Throws InputError unless the simulator can drive `vehicle` (it drives wheeled vehicles:
/// skid_steer and tracked, not legged ones). Call it before expensive work.
void require_simulable(const vehicles::VehicleSpec& vehicle);

/// How far either side of a planned climb's arc length the simulator judges it (metres):
/// from the first wheel touching the edge to the last one past it, for any crossing angle
/// (the wheels' half-diagonal plus a wheel radius and 5 cm).
[[nodiscard]] double climb_window_m(const vehicles::VehicleSpec& vehicle);

/// The distance to the goal at which the simulator counts it reached (metres):
/// params.goal_tolerance_m, raised to half the vehicle's body length.
[[nodiscard]] double goal_tolerance_m(const vehicles::VehicleSpec& vehicle,
                                      const SimParams& params);

/// The track the vehicle's yaw rate follows (WheelSpec::effective_track_m), measured: on a
/// flat floor it drives a circle of `turn_radius_m` at `speed_m_s` with wheel speeds set
/// through the geometric track, and returns (v_right - v_left) / the yaw rate it reached.
/// Skid-steer wheels slip sideways in a turn, so this exceeds the track (1.6x and 1.7x for
/// the shipped UGVs). A vehicle that does not turn at all in the trial gets its geometric
/// track back. Deterministic; about 20 ms. Throws InputError for a vehicle
/// require_simulable refuses.
[[nodiscard]] double measure_effective_track_m(const vehicles::VehicleSpec& vehicle,
                                               const SimParams& params = {}, double speed_m_s = 0.5,
                                               double turn_radius_m = 1.5);

/// `vehicle` with wheels.effective_track_m measured (measure_effective_track_m) when it is
/// 0; as given otherwise. Simulation does this itself; callers that run many missions of
/// one vehicle measure once with it.
[[nodiscard]] vehicles::VehicleSpec with_effective_track(const vehicles::VehicleSpec& vehicle,
                                                         const SimParams& params = {});

/// Drives `path` on `world` with `vehicle`, start to finish (a Simulation run until it ends),
/// and judges every planned climb and drop.
/// @param world the world the path was planned on (its meshes and boxes become the ground).
/// @param vehicle a wheeled vehicle (legged ones are refused).
/// @param path the plan to follow (MissionPath::from_draped of a PlanResult's path), metres.
/// @param params time step, controller and failure thresholds.
/// @param outputs telemetry and replay streams to write while driving (may be empty).
/// @throws InputError for a vehicle the simulator cannot drive or a path of fewer than two
///   distinct points.
/// @return the outcome (MissionOutcome), why it ended, and a verdict per climb and drop. The
///   same inputs give the same report, bit for bit.
[[nodiscard]] MissionReport run_mission(const worlds::World& world,
                                        const vehicles::VehicleSpec& vehicle,
                                        const MissionPath& path, const SimParams& params = {},
                                        const SimOutputs& outputs = {});

}  // namespace groundstar::sim
