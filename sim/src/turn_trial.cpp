// The turning trial behind measure_effective_track_m.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "groundstar/sim/simulation.hpp"
#include "physics_world.hpp"
#include "vehicle_model.hpp"

namespace groundstar::sim {

double measure_effective_track_m(const vehicles::VehicleSpec& vehicle, const SimParams& params,
                                 double speed_m_s, double turn_radius_m) {
  require_simulable(vehicle);
  vehicles::VehicleSpec v = vehicle;
  v.wheels.effective_track_m = 0.0;  // command through the geometric track
  const double speed = std::min(speed_m_s, 0.8 * v.max_speed_m_s());

  worlds::World floor;
  floor.name = "turn trial";
  floor.source = "builtin:turn-trial";
  floor.floor = true;
  detail::PhysicsWorldOptions wo;
  wo.box_primitives = params.box_primitives;
  wo.friction = params.world_friction;
  wo.solver_iterations = params.solver_iterations;
  detail::PhysicsWorld physics(floor, wo);
  const auto model = detail::make_skid_steer(physics, v, Vec3::Zero(), 0.0);

  DriveCommand cmd;
  cmd.speed_m_s = speed;
  cmd.curvature_1_m = 1.0 / turn_radius_m;
  const WheelSpeeds w =
      skid_steer_wheel_speeds(cmd, v.track_m(), v.wheels.radius_m, v.motors.max_speed_rad_s);
  const double wheel_difference = (w.right_rad_s - w.left_rad_s) * v.wheels.radius_m;

  // Settle braked, reach the steady turn (1.5 s), then average the yaw rate over 2 s.
  const double dt = params.time_step_s;
  const double t_settle = params.settle_time_s, t_from = t_settle + 1.5, t_to = t_from + 2.0;
  const auto yaw = [&] {
    const btMatrix3x3& m = model->chassis().getWorldTransform().getBasis();
    return std::atan2(m[1][0], m[0][0]);
  };
  double turned = 0.0, last_yaw = 0.0;
  for (std::int64_t step = 0; double(step) * dt < t_to; ++step) {
    const double t = double(step) * dt;
    if (step % params.control_every_steps == 0) {
      if (t < t_settle) {
        model->brake();
      } else {
        model->command(cmd);
      }
    }
    physics.dynamics().stepSimulation(dt, 0, dt);
    model->after_step();
    const double y = yaw();
    if (t + dt > t_from) turned += std::remainder(y - last_yaw, 2.0 * std::numbers::pi);
    last_yaw = y;
  }
  const double yaw_rate = turned / (t_to - t_from);
  // A vehicle that does not turn at all (stuck, absurd friction): fall back to the track.
  if (!(yaw_rate > 1e-3)) return v.track_m();
  return wheel_difference / yaw_rate;
}

}  // namespace groundstar::sim
