#include "groundstar/vehicles/vehicle.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "groundstar/common/error.hpp"
#include "support/test_util.hpp"

namespace groundstar::vehicles {
namespace {

namespace fs = std::filesystem;

using ::groundstar::testing::FailsWith;

const std::string kLimits = "limits: {max_step_m: 0.1, max_slope_deg: 20, clearance_m: 0.4}\n";

VehicleSpec parse(const std::string& extra) {
  return parse_vehicle_yaml("name: t\n" + kLimits + extra, "bot.yaml");
}

TEST(BuiltinVehicles, AllLoadAndMatchTheirNames) {
  const auto names = builtin_vehicle_names();
  ASSERT_EQ(names.size(), 3u);
  for (const std::string& n :
       {std::string("paper-robot"), std::string("ugv-large"), std::string("ugv-small")}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  for (const std::string& n : names) {
    const VehicleSpec v = builtin_vehicle(n);
    EXPECT_EQ(v.name, n);
    EXPECT_EQ(v.source, "builtin:" + n);
    EXPECT_FALSE(v.description.empty());
    EXPECT_GE(v.limits.clearance_m, v.body.height_m) << n << " needs room for its own body";
    // Every derived quantity is finite and positive for the simulator.
    EXPECT_GT(v.total_mass_kg(), 0.0) << n;
    EXPECT_GT(v.suspension_stiffness_n_m(), 0.0) << n;
    EXPECT_GT(v.suspension_damping_n_s_m(), 0.0) << n;
    EXPECT_GT(v.max_speed_m_s(), 0.0) << n;
    if (v.drive != DriveType::kLegged) {
      EXPECT_LT(v.body.ground_clearance_m, 2.0 * v.wheels.radius_m) << n;
      EXPECT_LT(v.suspension.travel_m, v.wheels.radius_m) << n;
      EXPECT_GT(v.track_m(), v.wheels.width_m) << n;
    }
  }
}

TEST(BuiltinVehicles, PaperRobot) {
  const VehicleSpec v = builtin_vehicle("paper-robot");
  EXPECT_EQ(v.drive, DriveType::kLegged);
  EXPECT_DOUBLE_EQ(v.body.length_m, 1.0);
  EXPECT_DOUBLE_EQ(v.body.width_m, 0.8);
  EXPECT_DOUBLE_EQ(v.body.height_m, 0.9);
  EXPECT_DOUBLE_EQ(v.body.mass_kg, 60.0);
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, 1.5);  // 3 cells of 0.5 m
  EXPECT_DOUBLE_EQ(v.limits.max_slope_deg, 35.0);
  EXPECT_DOUBLE_EQ(v.limits.clearance_m, 1.0);
}

TEST(BuiltinVehicles, UgvSmall) {
  const VehicleSpec v = builtin_vehicle("ugv-small");
  EXPECT_EQ(v.drive, DriveType::kSkidSteer);
  EXPECT_DOUBLE_EQ(v.wheels.radius_m, 0.15);
  EXPECT_EQ(v.wheels.count, 4);
  EXPECT_NEAR(v.body.mass_kg + v.wheels.count * v.wheels.mass_kg, 40.0, 2.0);
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, 0.084);
  EXPECT_DOUBLE_EQ(v.limits.max_slope_deg, 35.0);
  EXPECT_DOUBLE_EQ(v.limits.clearance_m, 0.4);
  EXPECT_NEAR(v.total_mass_kg(), 40.0, 1e-9);  // 30 kg body + 4 x 2.5 kg wheels
  EXPECT_DOUBLE_EQ(v.wheels.rolling_friction, 0.01);
  EXPECT_DOUBLE_EQ(v.suspension.stiffness_n_m, 0.0);  // derived
  EXPECT_DOUBLE_EQ(v.suspension.damping_ratio, 0.7);
  EXPECT_DOUBLE_EQ(v.suspension.travel_m, 0.03);
  EXPECT_DOUBLE_EQ(v.motors.max_torque_nm, 20.0);
  EXPECT_DOUBLE_EQ(v.motors.max_speed_rad_s, 12.0);
  EXPECT_NEAR(v.max_speed_m_s(), 1.8, 1e-12);
}

TEST(BuiltinVehicles, UgvLarge) {
  const VehicleSpec v = builtin_vehicle("ugv-large");
  const VehicleSpec small = builtin_vehicle("ugv-small");
  EXPECT_EQ(v.drive, DriveType::kSkidSteer);
  EXPECT_EQ(v.wheels.count, 4);
  EXPECT_NEAR(v.wheels.radius_m, 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(v.wheels.width_m, 0.2);
  EXPECT_DOUBLE_EQ(v.body.length_m, 1.3);
  EXPECT_DOUBLE_EQ(v.body.width_m, 0.8);
  EXPECT_DOUBLE_EQ(v.body.height_m, 0.5);
  EXPECT_DOUBLE_EQ(v.body.ground_clearance_m, 0.25);
  EXPECT_NEAR(v.total_mass_kg(), 212.0, 1e-9);  // 164 kg body + 4 x 12 kg wheels
  EXPECT_DOUBLE_EQ(v.suspension.travel_m, 0.06);
  EXPECT_DOUBLE_EQ(v.motors.max_torque_nm, 220.0);
  EXPECT_DOUBLE_EQ(v.motors.max_speed_rad_s, 6.0);
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, 0.158);
  EXPECT_DOUBLE_EQ(v.limits.max_slope_deg, 35.0);
  EXPECT_DOUBLE_EQ(v.limits.clearance_m, 0.8);
  // Axles closer than the track, so it can skid-turn; wheels outside the body's sides.
  EXPECT_DOUBLE_EQ(v.wheelbase_m(), 0.8);
  EXPECT_LT(v.wheelbase_m(), v.track_m());
  EXPECT_DOUBLE_EQ(v.track_m(), 1.0);
  // Footprint: half of track plus a wheel width, plus 5 cm.
  EXPECT_NEAR(v.limits.footprint_radius_m, 0.65, 1e-12);
  // Outline: the wheels stick out at the ends (0.8 m wheelbase + 0.7 m) and sides (1.2 m).
  EXPECT_NEAR(v.limits.body_length_m, 1.5, 1e-12);
  EXPECT_NEAR(v.limits.body_width_m, 1.2, 1e-12);
  EXPECT_DOUBLE_EQ(v.limits.body_margin_m, 0.05);
  // Bigger in every way that decides a climb: the same world must judge them differently.
  EXPECT_GT(v.wheels.radius_m, 2.0 * small.wheels.radius_m);
  EXPECT_GT(v.limits.max_step_m, small.limits.max_step_m);
  EXPECT_GT(v.limits.clearance_m, small.limits.clearance_m);
}

TEST(Suspension, DerivedStiffnessSagsAThirdOfTheTravel) {
  for (const std::string& n : {std::string("ugv-small"), std::string("ugv-large")}) {
    const VehicleSpec v = builtin_vehicle(n);
    const double load_n = v.body.mass_kg * 9.81 / v.wheels.count;  // the springs hold the chassis
    EXPECT_NEAR(load_n / v.suspension_stiffness_n_m(), v.suspension.travel_m / 3.0, 1e-12) << n;
  }
  // ugv-small: a 30 kg chassis * 9.81 / 4 wheels = 73.575 N per spring over 0.01 m of sag.
  EXPECT_NEAR(builtin_vehicle("ugv-small").suspension_stiffness_n_m(), 7357.5, 1e-6);
}

TEST(Suspension, ExplicitStiffnessWins) {
  const VehicleSpec v = parse("suspension: {stiffness_n_m: 5000}\n");
  EXPECT_DOUBLE_EQ(v.suspension.stiffness_n_m, 5000.0);
  EXPECT_DOUBLE_EQ(v.suspension_stiffness_n_m(), 5000.0);
}

TEST(Suspension, DampingIsAFractionOfCritical) {
  const VehicleSpec v = builtin_vehicle("ugv-small");
  const double k = v.suspension_stiffness_n_m();
  const double m_share = v.total_mass_kg() / v.wheels.count;  // 10 kg
  EXPECT_NEAR(v.suspension_damping_n_s_m(), 0.7 * 2.0 * std::sqrt(k * m_share), 1e-9);
  EXPECT_NEAR(v.suspension_damping_n_s_m(), 0.7 * 2.0 * std::sqrt(7357.5 * 10.0), 1e-6);
  // Critical damping (ratio 1) of an explicit spring: c = 2 sqrt(k m).
  const VehicleSpec c = parse(
      "body: {mass_kg: 36}\nwheels: {count: 4, mass_kg: 1}\n"
      "suspension: {stiffness_n_m: 4000, damping_ratio: 1}\n");
  EXPECT_NEAR(c.suspension_damping_n_s_m(), 2.0 * std::sqrt(4000.0 * 10.0), 1e-9);
}

TEST(BuiltinVehicles, UnknownName) {
  EXPECT_TRUE(FailsWith([] { (void)builtin_vehicle("tank"); },
                        {"unknown vehicle 'tank'", "paper-robot", "ugv-large", "ugv-small"}));
}

TEST(ParseVehicle, EveryField) {
  const VehicleSpec v = parse_vehicle_yaml(R"(
name: rover
description: "a test rover"
drive: tracked
body: {length_m: 1.2, width_m: 0.7, height_m: 0.5, mass_kg: 80, ground_clearance_m: 0}
wheels: {count: 6, radius_m: 0.2, width_m: 0.1, mass_kg: 2, friction: 0.8, rolling_friction: 0,
         wheelbase_m: 1.1, track_m: 0.75, effective_track_m: 1.3}
suspension: {stiffness_n_m: 12000, damping_ratio: 0.5, travel_m: 0.05}
motors: {max_torque_nm: 30, max_speed_rad_s: 6}
limits: {max_step_m: 0.2, max_slope_deg: 30, clearance_m: 0.6}
)",
                                           "rover.yaml");
  EXPECT_EQ(v.name, "rover");
  EXPECT_EQ(v.description, "a test rover");
  EXPECT_EQ(v.source, "rover.yaml");
  EXPECT_EQ(v.drive, DriveType::kTracked);
  EXPECT_DOUBLE_EQ(v.body.length_m, 1.2);
  EXPECT_DOUBLE_EQ(v.body.ground_clearance_m, 0.0);  // zero is allowed: a belly-crawler
  EXPECT_EQ(v.wheels.count, 6);
  EXPECT_DOUBLE_EQ(v.wheels.radius_m, 0.2);
  EXPECT_DOUBLE_EQ(v.wheels.width_m, 0.1);
  EXPECT_DOUBLE_EQ(v.wheels.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(v.wheels.friction, 0.8);
  EXPECT_DOUBLE_EQ(v.wheels.rolling_friction, 0.0);  // zero is allowed: an ideal wheel
  EXPECT_DOUBLE_EQ(v.wheels.wheelbase_m, 1.1);
  EXPECT_DOUBLE_EQ(v.wheels.track_m, 0.75);
  EXPECT_DOUBLE_EQ(v.wheelbase_m(), 1.1);
  EXPECT_DOUBLE_EQ(v.track_m(), 0.75);
  EXPECT_DOUBLE_EQ(v.wheels.effective_track_m, 1.3);
  EXPECT_DOUBLE_EQ(v.steering_track_m(), 1.3);
  EXPECT_DOUBLE_EQ(v.total_mass_kg(), 92.0);
  EXPECT_DOUBLE_EQ(v.suspension.stiffness_n_m, 12000.0);
  EXPECT_DOUBLE_EQ(v.suspension.damping_ratio, 0.5);
  EXPECT_DOUBLE_EQ(v.suspension.travel_m, 0.05);
  EXPECT_DOUBLE_EQ(v.motors.max_torque_nm, 30.0);
  EXPECT_DOUBLE_EQ(v.motors.max_speed_rad_s, 6.0);
  EXPECT_DOUBLE_EQ(v.max_speed_m_s(), 1.2);
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, 0.2);
  EXPECT_DOUBLE_EQ(v.limits.max_slope_deg, 30.0);
  EXPECT_DOUBLE_EQ(v.limits.clearance_m, 0.6);
}

TEST(ParseVehicle, OnlyNameAndLimitsKeepDefaults) {
  const VehicleSpec v = parse("");
  const VehicleSpec d;
  EXPECT_EQ(v.drive, DriveType::kSkidSteer);
  EXPECT_DOUBLE_EQ(v.body.mass_kg, d.body.mass_kg);
  EXPECT_EQ(v.wheels.count, d.wheels.count);
  EXPECT_DOUBLE_EQ(v.motors.max_torque_nm, d.motors.max_torque_nm);
  EXPECT_DOUBLE_EQ(v.wheels.rolling_friction, d.wheels.rolling_friction);
  EXPECT_DOUBLE_EQ(v.wheels.wheelbase_m, 0.0);  // derived from the body
  EXPECT_DOUBLE_EQ(v.wheels.track_m, 0.0);
  EXPECT_DOUBLE_EQ(v.wheelbase_m(), v.body.length_m);
  EXPECT_DOUBLE_EQ(v.track_m(), v.body.width_m + v.wheels.width_m);
  EXPECT_DOUBLE_EQ(v.wheels.effective_track_m, 0.0);  // measured by the simulator
  EXPECT_DOUBLE_EQ(v.steering_track_m(), v.track_m());
  EXPECT_DOUBLE_EQ(v.suspension.stiffness_n_m, d.suspension.stiffness_n_m);
  EXPECT_DOUBLE_EQ(v.suspension.damping_ratio, d.suspension.damping_ratio);
  EXPECT_DOUBLE_EQ(v.suspension.travel_m, d.suspension.travel_m);
  // A partial section keeps the defaults of the fields it leaves out.
  const VehicleSpec p = parse("body: {mass_kg: 12}\n");
  EXPECT_DOUBLE_EQ(p.body.mass_kg, 12.0);
  EXPECT_DOUBLE_EQ(p.body.length_m, d.body.length_m);
}

TEST(ParseVehicle, UnknownFields) {
  EXPECT_TRUE(FailsWith([] { parse("colour: red\n"); },
                        {"bot.yaml: field 'colour': unknown field (allowed: name, description"}));
  EXPECT_TRUE(FailsWith([] { parse("body: {lenght_m: 1}\n"); },
                        {"bot.yaml: field 'body.lenght_m': unknown field", "length_m"}));
  EXPECT_TRUE(FailsWith(
      [] {
        (void)parse_vehicle_yaml(
            "name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20, clearance_m: 0.4, speed: 3}\n",
            "bot.yaml");
      },
      {"field 'limits.speed': unknown field"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {spring_n_m: 1000}\n"); },
                        {"bot.yaml: field 'suspension.spring_n_m': unknown field", "stiffness_n_m",
                         "damping_ratio", "travel_m"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {diameter_m: 0.3}\n"); },
                        {"bot.yaml: field 'wheels.diameter_m': unknown field", "rolling_friction",
                         "wheelbase_m", "track_m", "effective_track_m"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: 0.03\n"); },
                        {"bot.yaml: field 'suspension' must be a mapping, got '0.03'"}));
}

TEST(ParseVehicle, BadDynamicsValues) {
  EXPECT_TRUE(FailsWith([] { parse("wheels: {rolling_friction: -0.01}\n"); },
                        {"bot.yaml: field 'wheels.rolling_friction' = -0.01: must be >= 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {wheelbase_m: -1}\n"); },
                        {"bot.yaml: field 'wheels.wheelbase_m' = -1: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {wheelbase_m: 0}\n"); },
                        {"bot.yaml: field 'wheels.wheelbase_m' = 0: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {track_m: -0.5}\n"); },
                        {"bot.yaml: field 'wheels.track_m' = -0.5: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {effective_track_m: -1}\n"); },
                        {"bot.yaml: field 'wheels.effective_track_m' = -1: must be > 0"}));
  EXPECT_TRUE(
      FailsWith([] { parse("wheels: {width_m: 0.2, track_m: 0.15}\n"); },
                {"bot.yaml: field 'wheels.track_m' = 0.15: must be > wheels.width_m = 0.2"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {mass_kg: 0}\n"); },
                        {"bot.yaml: field 'wheels.mass_kg' = 0: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {radius_m: -0.1}\n"); },
                        {"bot.yaml: field 'wheels.radius_m' = -0.1: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {travel_m: 0}\n"); },
                        {"bot.yaml: field 'suspension.travel_m' = 0: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {travel_m: 0.15}\n"); },
                        {"bot.yaml: field 'suspension.travel_m' = 0.15: must be < "
                         "wheels.radius_m = 0.15"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {radius_m: 0.1}\nsuspension: {travel_m: 0.2}\n"); },
                        {"field 'suspension.travel_m' = 0.2: must be < wheels.radius_m = 0.1"}));
  // A travel the file leaves at its default is named as such.
  EXPECT_TRUE(FailsWith([] { parse("wheels: {radius_m: 0.02}\nbody: {ground_clearance_m: 0}\n"); },
                        {"field 'suspension.travel_m' = 0.03", "the default"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {damping_ratio: 0}\n"); },
                        {"bot.yaml: field 'suspension.damping_ratio' = 0: must be > 0 and <= 10"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {damping_ratio: 11}\n"); },
                        {"field 'suspension.damping_ratio' = 11: must be > 0 and <= 10"}));
  EXPECT_NO_THROW(parse("suspension: {damping_ratio: 10}\n"));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {stiffness_n_m: -100}\n"); },
                        {"bot.yaml: field 'suspension.stiffness_n_m' = -100: must be >= 0"}));
  EXPECT_TRUE(FailsWith([] { parse("motors: {max_speed_rad_s: -3}\n"); },
                        {"bot.yaml: field 'motors.max_speed_rad_s' = -3: must be > 0"}));
  // Strings and lists where numbers belong.
  EXPECT_TRUE(FailsWith([] { parse("suspension: {travel_m: short}\n"); },
                        {"bot.yaml: field 'suspension.travel_m' = 'short': expected a number"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {rolling_friction: \"low\"}\n"); },
                        {"field 'wheels.rolling_friction' = 'low': expected a number"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {wheelbase_m: [1, 2]}\n"); },
                        {"field 'wheels.wheelbase_m' = ", "expected a number"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {count: four}\n"); },
                        {"field 'wheels.count' = 'four': expected an integer"}));
  EXPECT_TRUE(FailsWith([] { parse("suspension: {damping_ratio: .nan}\n"); },
                        {"field 'suspension.damping_ratio' = '.nan': not finite"}));
}

TEST(ParseVehicle, WheelsMustReachTheGround) {
  // Wheel centres sit at radius_m, the chassis underside at ground_clearance_m: the wheel
  // tops (one diameter up) must rise above it.
  EXPECT_TRUE(FailsWith(
      [] { parse("body: {ground_clearance_m: 0.3}\nwheels: {radius_m: 0.15}\n"); },
      {"bot.yaml: field 'body.ground_clearance_m' = 0.3: must be < 2 * wheels.radius_m = 0.3",
       "reach the ground"}));
  EXPECT_TRUE(FailsWith([] { parse("body: {ground_clearance_m: 0.5}\n"); },
                        {"field 'body.ground_clearance_m' = 0.5", "2 * wheels.radius_m = 0.3"}));
  // The default clearance is named as such when the wheels shrink under it.
  EXPECT_TRUE(FailsWith(
      [] { parse("wheels: {radius_m: 0.035}\nsuspension: {travel_m: 0.01}\n"); },
      {"field 'body.ground_clearance_m' = 0.08", "2 * wheels.radius_m = 0.07", "the default"}));
  EXPECT_NO_THROW(parse("body: {ground_clearance_m: 0.29}\nwheels: {radius_m: 0.15}\n"));
  EXPECT_TRUE(FailsWith(
      [] {
        (void)parse_vehicle_yaml("name: t\ndrive: tracked\n" + kLimits +
                                     "body: {ground_clearance_m: 0.4}\nwheels: {radius_m: 0.2}\n",
                                 "bot.yaml");
      },
      {"field 'body.ground_clearance_m' = 0.4"}));
}

TEST(ParseVehicle, LeggedVehiclesSkipTheWheelChecks) {
  // paper-robot's 0.3 m clearance is twice the default wheel radius: fine, it has no wheels.
  const VehicleSpec v = parse("drive: legged\nbody: {ground_clearance_m: 0.3}\n");
  EXPECT_EQ(v.drive, DriveType::kLegged);
  EXPECT_DOUBLE_EQ(v.body.ground_clearance_m, 0.3);
  EXPECT_EQ(builtin_vehicle("paper-robot").drive, DriveType::kLegged);
  // Per-field checks still apply to whatever it writes.
  EXPECT_TRUE(FailsWith([] { parse("drive: legged\nsuspension: {travel_m: -1}\n"); },
                        {"field 'suspension.travel_m' = -1: must be > 0"}));
}

TEST(ParseVehicle, BadValues) {
  EXPECT_TRUE(FailsWith([] { parse("body: {mass_kg: -5}\n"); },
                        {"bot.yaml: field 'body.mass_kg' = -5: must be > 0"}));
  EXPECT_TRUE(FailsWith([] { parse("motors: {max_torque_nm: 0}\n"); },
                        {"bot.yaml: field 'motors.max_torque_nm' = 0: must be > 0"}));
  EXPECT_TRUE(
      FailsWith([] { parse("drive: hover\n"); },
                {"bot.yaml: field 'drive' = 'hover': expected skid_steer, tracked or legged"}));
  EXPECT_TRUE(
      FailsWith([] { parse("wheels: {count: 3}\n"); }, {"field 'wheels.count' = 3", "even"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {count: 0}\n"); }, {"field 'wheels.count' = 0"}));
  EXPECT_TRUE(FailsWith([] { parse("wheels: {friction: 0}\n"); }, {"field 'wheels.friction' = 0"}));
  EXPECT_TRUE(FailsWith([] { parse("body: {ground_clearance_m: -0.1}\n"); },
                        {"field 'body.ground_clearance_m' = -0.1: must be >= 0"}));
  EXPECT_TRUE(FailsWith([] { parse("body: {height_m: \"tall\"}\n"); },
                        {"field 'body.height_m' = 'tall': expected a number"}));
  for (const char* slope : {"0", "90", "-10", "120"}) {
    const std::string text = std::string("name: t\nlimits: {max_step_m: 0.1, max_slope_deg: ") +
                             slope + ", clearance_m: 0.4}\n";
    EXPECT_TRUE(FailsWith([&] { (void)parse_vehicle_yaml(text, "bot.yaml"); },
                          {"field 'limits.max_slope_deg' = ", slope, "between 0 and 90"}));
  }
  EXPECT_TRUE(FailsWith(
      [] {
        (void)parse_vehicle_yaml(
            "name: t\nlimits: {max_step_m: -0.1, max_slope_deg: 20, clearance_m: 0.4}\n",
            "bot.yaml");
      },
      {"field 'limits.max_step_m' = -0.1: must be > 0"}));
  EXPECT_TRUE(FailsWith(
      [] {
        (void)parse_vehicle_yaml(
            "name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20, clearance_m: "
            "0.4, body_margin_m: -0.01}\n",
            "bot.yaml");
      },
      {"bot.yaml", "field 'limits.body_margin_m' = -0.01: must be >= 0"}));
  EXPECT_DOUBLE_EQ(parse_vehicle_yaml("name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20, "
                                      "clearance_m: 0.4, body_margin_m: 0.12}\n",
                                      "bot.yaml")
                       .limits.body_margin_m,
                   0.12);
}

TEST(ParseVehicle, MissingRequiredParts) {
  EXPECT_TRUE(FailsWith([] { (void)parse_vehicle_yaml(kLimits, "bot.yaml"); },
                        {"bot.yaml: field 'name': missing required field"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_vehicle_yaml("name: t\n", "bot.yaml"); },
                        {"bot.yaml: field 'limits': missing required field"}));
  EXPECT_TRUE(FailsWith(
      [] {
        (void)parse_vehicle_yaml("name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20}\n",
                                 "bot.yaml");
      },
      {"field 'limits.clearance_m': missing required field"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_vehicle_yaml("", "bot.yaml"); },
                        {"bot.yaml", "must be a mapping"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_vehicle_yaml("name: [t\n", "bot.yaml"); },
                        {"bot.yaml: YAML syntax error at line"}));
}

TEST(DriveType, Names) {
  EXPECT_EQ(to_string(DriveType::kSkidSteer), "skid_steer");
  EXPECT_EQ(to_string(DriveType::kTracked), "tracked");
  EXPECT_EQ(to_string(DriveType::kLegged), "legged");
  // Every name parses back to its value.
  for (DriveType d : {DriveType::kSkidSteer, DriveType::kTracked, DriveType::kLegged}) {
    EXPECT_EQ(parse("drive: " + std::string(to_string(d)) + "\n").drive, d);
  }
}

using VehicleFiles = ::groundstar::testing::TempDirTest;

TEST_F(VehicleFiles, LoadAndResolve) {
  const fs::path f = write("rover.yaml", "name: rover\n" + kLimits);
  const VehicleSpec v = load_vehicle_file(f);
  EXPECT_EQ(v.name, "rover");
  EXPECT_EQ(v.source, f.string());
  EXPECT_EQ(resolve_vehicle(f.string()).name, "rover");
  EXPECT_EQ(resolve_vehicle("ugv-small").source, "builtin:ugv-small");
}

TEST_F(VehicleFiles, ErrorsNameTheFile) {
  const fs::path bad = write("bad.yaml", "name: rover\n" + kLimits + "body: {mass_kg: -1}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_vehicle_file(bad); },
                        {bad.string() + ": field 'body.mass_kg' = -1: must be > 0"}));
  const fs::path ugv =
      write("ugv.yaml", "name: rover\n" + kLimits + "suspension: {travel_m: 0.2}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_vehicle_file(ugv); },
                        {ugv.string() + ": field 'suspension.travel_m' = 0.2: must be < "
                                        "wheels.radius_m = 0.15"}));
  const fs::path missing = dir_ / "missing.yaml";
  EXPECT_TRUE(
      FailsWith([&] { (void)load_vehicle_file(missing); }, {missing.string(), "cannot open file"}));
  EXPECT_TRUE(FailsWith(
      [&] { (void)resolve_vehicle("hovercraft"); },
      {"unknown vehicle 'hovercraft': not a built-in (paper-robot, ugv-large, ugv-small) and no "
       "such file"}));
}

}  // namespace
}  // namespace groundstar::vehicles
