// The simulated vehicle against values worked out by hand from its parameters: the static
// sag, the wheel loads, rolling without slip and the friction angle of a braked vehicle.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/world.hpp"
#include "sim_worlds.hpp"

namespace groundstar::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
const char* const kVehicles[] = {"ugv-small", "ugv-large"};

using test_worlds::flat_world;
using test_worlds::straight;

// Braked for the whole run: while settling, the motors hold the wheels still.
SimParams parked(double duration_s) {
  SimParams p;
  p.settle_time_s = duration_s;
  p.timeout_s = duration_s;
  return p;
}

void run_until(Simulation& sim, double t_s) {
  while (sim.state().time_s < t_s - 1e-9 && sim.tick()) {
  }
}

double gravity() { return SimParams{}.gravity_m_s2.norm(); }

TEST(Physics, AParkedVehicleSagsByAThirdOfItsSuspensionTravel) {
  for (const char* name : kVehicles) {
    const auto v = vehicles::builtin_vehicle(name);
    // The derived stiffness's design: the chassis' weight, shared by the springs,
    // compresses each by a third of the travel.
    ASSERT_EQ(v.suspension.stiffness_n_m, 0.0) << name << ": stiffness derived";
    const double sag_m = v.suspension.travel_m / 3.0;
    ASSERT_NEAR(v.body.mass_kg * gravity() / v.wheels.count / v.suspension_stiffness_n_m(), sag_m,
                1e-12)
        << name;
    Simulation sim(flat_world(), v, straight({3, 3, 0}, {9, 3, 0}), parked(2.0));
    run_until(sim, 2.0);
    double mean_m = 0.0;
    for (const WheelState& w : sim.wheel_states()) {
      // Static friction holds the drop's small front-to-rear squeeze: loads differ by ~3 %.
      EXPECT_NEAR(w.compression_m, sag_m, 0.05 * sag_m) << name;
      mean_m += w.compression_m / v.wheels.count;
    }
    EXPECT_NEAR(mean_m, sag_m, 0.02 * sag_m) << name;
    // The chassis is placed with unloaded springs: it sinks by the sag (and the wheels'
    // sub-millimetre contact penetration).
    const double unloaded_z = v.body.ground_clearance_m + v.body.height_m / 2;
    EXPECT_NEAR(unloaded_z - sim.state().chassis.position_m.z(), sag_m, 0.03 * sag_m) << name;
  }
}

TEST(Physics, WheelLoadsSumToTheVehiclesWeight) {
  for (const char* name : kVehicles) {
    const auto v = vehicles::builtin_vehicle(name);
    Simulation sim(flat_world(), v, straight({3, 3, 0}, {9, 3, 0}), parked(2.0));
    run_until(sim, 2.0);  // the suspension settles in a few tenths of a second
    const std::vector<WheelState> wheels = sim.wheel_states();
    ASSERT_EQ(wheels.size(), std::size_t(v.wheels.count)) << name;
    double ground_n = 0.0, springs_n = 0.0;
    for (const WheelState& w : wheels) {
      ground_n += w.ground_force_n;
      springs_n += w.suspension_force_n;
    }
    // The floor carries everything; the springs only the chassis (the wheels hang below).
    const double weight_n = v.total_mass_kg() * gravity();
    const double chassis_n = v.body.mass_kg * gravity();
    EXPECT_NEAR(ground_n, weight_n, 0.01 * weight_n) << name;
    EXPECT_NEAR(springs_n, chassis_n, 0.01 * chassis_n) << name;
  }
}

TEST(Physics, OnFlatGroundTheChassisMovesAtWheelSpeedTimesRadius) {
  for (const char* name : kVehicles) {
    const auto v = vehicles::builtin_vehicle(name);
    const double r = v.wheels.radius_m;
    Simulation sim(flat_world(), v, straight({1, 3, 0}, {11, 3, 0}));
    // Means over the cruise: from 3 m (well past the acceleration) to 8 m (before the
    // slowdown for the goal).
    double speed = 0.0, spin = 0.0, commanded = 0.0;
    int n = 0;
    while (sim.tick()) {
      const SimState& s = sim.state();
      if (s.progress_m < 2.0 || s.progress_m > 7.0) continue;
      speed += s.speed_m_s;
      commanded += 0.5 * (s.left_wheel_cmd_rad_s + s.right_wheel_cmd_rad_s);
      const std::vector<WheelState> wheels = sim.wheel_states();
      for (const WheelState& w : wheels) spin += w.spin_rad_s / double(wheels.size());
      ++n;
    }
    ASSERT_GT(n, 200) << name;  // 5 m at 1 m/s, 60 ticks a second
    speed /= n;
    spin /= n;
    commanded /= n;
    EXPECT_NEAR(speed, 1.0, 0.01) << name << ": cruises at its default 1 m/s";
    EXPECT_NEAR(spin, commanded, 0.01 * commanded) << name << ": the motors hold their speed";
    EXPECT_NEAR(speed, spin * r, 0.01 * spin * r) << name << ": rolls without slip";
  }
}

TEST(Physics, ABrakedVehicleHoldsBelowTheFrictionAngleAndSlidesAboveIt) {
  // A flat floor under gravity tilted by theta is a ramp of theta. Wheel against world,
  // Bullet multiplies the two frictions: mu = 0.5 x 1, a friction angle of 26.6 degrees,
  // below the angle where the vehicles would tip over instead.
  constexpr double kMu = 0.5;
  const double friction_angle = std::atan(kMu);
  for (const char* name : kVehicles) {
    auto v = vehicles::builtin_vehicle(name);
    v.wheels.friction = kMu;
    v.wheels.effective_track_m = v.track_m();  // no turning trial: it would run on the slope
    for (const double offset_deg : {-3.0, 3.0}) {
      const double theta = friction_angle + offset_deg * kDegToRad;
      SimParams p = parked(3.0);
      // At the default 12 iterations the solver stops short of static friction: a parked
      // vehicle creeps downhill at 1-3 cm/s on a 15-25 degree slope. 40 converge.
      p.solver_iterations = 40;
      p.gravity_m_s2 = gravity() * Vec3(-std::sin(theta), 0, -std::cos(theta));  // down: -x
      Simulation sim(flat_world(), v, straight({6, 3, 0}, {9, 3, 0}), p);
      std::vector<double> x;  // at 1, 2 and 3 s
      for (double t : {1.0, 2.0, 3.0}) {
        run_until(sim, t);
        x.push_back(sim.state().chassis.position_m.x());
      }
      // The motors must hold the wheels: a braked wheel slides, it does not roll.
      for (const WheelState& w : sim.wheel_states()) EXPECT_NEAR(w.spin_rad_s, 0.0, 0.01) << name;
      const double slide_m_s2 = -(x[2] - 2 * x[1] + x[0]);  // over 1 s steps
      const std::string at = std::string(name) + " at " + std::to_string(theta / kDegToRad);
      if (offset_deg < 0) {
        EXPECT_LT(std::abs(x[2] - x[0]), 0.002) << at << " deg moved in 2 s";
      } else {
        // Coulomb: a = g (sin theta - mu cos theta), 0.574 m/s^2 at 3 degrees past.
        const double a = gravity() * (std::sin(theta) - kMu * std::cos(theta));
        EXPECT_NEAR(slide_m_s2, a, 0.03 * a) << at << " deg";
      }
    }
  }
}

}  // namespace
}  // namespace groundstar::sim
