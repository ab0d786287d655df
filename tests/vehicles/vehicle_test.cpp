#include "groundstar/vehicles/vehicle.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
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
  ASSERT_EQ(names.size(), 2u);
  for (const std::string& n : {std::string("paper-robot"), std::string("ugv-small")}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  for (const std::string& n : names) {
    const VehicleSpec v = builtin_vehicle(n);
    EXPECT_EQ(v.name, n);
    EXPECT_EQ(v.source, "builtin:" + n);
    EXPECT_FALSE(v.description.empty());
    EXPECT_GE(v.limits.clearance_m, v.body.height_m) << n << " needs room for its own body";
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
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, 0.12);
  EXPECT_DOUBLE_EQ(v.limits.max_slope_deg, 25.0);
  EXPECT_DOUBLE_EQ(v.limits.clearance_m, 0.4);
  EXPECT_DOUBLE_EQ(v.motors.max_torque_nm, 12.0);
}

TEST(BuiltinVehicles, UnknownName) {
  EXPECT_TRUE(FailsWith([] { builtin_vehicle("tank"); },
                        {"unknown vehicle 'tank'", "paper-robot", "ugv-small"}));
}

TEST(ParseVehicle, EveryField) {
  const VehicleSpec v = parse_vehicle_yaml(R"(
name: rover
description: "a test rover"
drive: tracked
body: {length_m: 1.2, width_m: 0.7, height_m: 0.5, mass_kg: 80, ground_clearance_m: 0}
wheels: {count: 6, radius_m: 0.2, width_m: 0.1, mass_kg: 2, friction: 0.8}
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
  EXPECT_DOUBLE_EQ(v.wheels.friction, 0.8);
  EXPECT_DOUBLE_EQ(v.motors.max_speed_rad_s, 6.0);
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
        parse_vehicle_yaml(
            "name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20, clearance_m: 0.4, speed: 3}\n",
            "bot.yaml");
      },
      {"field 'limits.speed': unknown field"}));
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
    EXPECT_TRUE(FailsWith([&] { parse_vehicle_yaml(text, "bot.yaml"); },
                          {"field 'limits.max_slope_deg' = ", slope, "between 0 and 90"}));
  }
  EXPECT_TRUE(FailsWith(
      [] {
        parse_vehicle_yaml(
            "name: t\nlimits: {max_step_m: -0.1, max_slope_deg: 20, clearance_m: 0.4}\n",
            "bot.yaml");
      },
      {"field 'limits.max_step_m' = -0.1: must be > 0"}));
}

TEST(ParseVehicle, MissingRequiredParts) {
  EXPECT_TRUE(FailsWith([] { parse_vehicle_yaml(kLimits, "bot.yaml"); },
                        {"bot.yaml: field 'name': missing required field"}));
  EXPECT_TRUE(FailsWith([] { parse_vehicle_yaml("name: t\n", "bot.yaml"); },
                        {"bot.yaml: field 'limits': missing required field"}));
  EXPECT_TRUE(FailsWith(
      [] {
        parse_vehicle_yaml("name: t\nlimits: {max_step_m: 0.1, max_slope_deg: 20}\n", "bot.yaml");
      },
      {"field 'limits.clearance_m': missing required field"}));
  EXPECT_TRUE(
      FailsWith([] { parse_vehicle_yaml("", "bot.yaml"); }, {"bot.yaml", "must be a mapping"}));
  EXPECT_TRUE(FailsWith([] { parse_vehicle_yaml("name: [t\n", "bot.yaml"); },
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
  EXPECT_TRUE(FailsWith([&] { load_vehicle_file(bad); },
                        {bad.string() + ": field 'body.mass_kg' = -1: must be > 0"}));
  const fs::path missing = dir_ / "missing.yaml";
  EXPECT_TRUE(
      FailsWith([&] { load_vehicle_file(missing); }, {missing.string(), "cannot open file"}));
  EXPECT_TRUE(FailsWith(
      [&] { resolve_vehicle("hovercraft"); },
      {"unknown vehicle 'hovercraft': not a built-in (paper-robot, ugv-small) and no such file"}));
}

}  // namespace
}  // namespace groundstar::vehicles
