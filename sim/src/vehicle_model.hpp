#pragma once
// Vehicles made of rigid bodies in a PhysicsWorld. Internal to groundstar::sim; the seam is
// VehicleModel, so other drive types can join without touching the simulation loop.

#include <memory>
#include <vector>

#include "groundstar/sim/controller.hpp"
#include "groundstar/sim/replay.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "physics_world.hpp"

namespace groundstar::sim::detail {

/// Actuator figures gathered over the physics steps of one control tick.
struct ActuatorSample {
  double max_torque_nm = 0.0;
  double max_slip = 0.0;
  bool at_torque_cap = false;
};

class VehicleModel {
 public:
  virtual ~VehicleModel() = default;
  /// Turns a drive command into actuator targets (held until the next call).
  virtual void command(const DriveCommand& cmd) = 0;
  /// Brakes every wheel (motors hold zero speed).
  virtual void brake() = 0;
  /// Called after every physics step.
  virtual void after_step() = 0;
  /// Returns and clears what after_step gathered.
  virtual ActuatorSample take_sample() = 0;

  virtual const btRigidBody& chassis() const = 0;
  virtual std::vector<ReplayBody> describe_bodies() const = 0;
  virtual std::vector<Pose> body_poses() const = 0;
  /// After the last physics step, wheels in body_poses order.
  virtual std::vector<WheelState> wheel_states() const = 0;
  /// Any body's state is not finite.
  virtual bool unstable(double max_speed_m_s) const = 0;
};

/// A skid-steer vehicle: a box chassis, cylinder wheels on sprung 6-DoF joints with velocity
/// motors. `tracked` vehicles use the same model (their wheels stand in for road wheels).
/// The chassis is placed with its wheels `drop_m` above the surface at `start`, facing `yaw`.
std::unique_ptr<VehicleModel> make_skid_steer(PhysicsWorld& world,
                                              const vehicles::VehicleSpec& spec,
                                              const Vec3& start_on_surface_m, double yaw_rad);

}  // namespace groundstar::sim::detail
