// End-to-end checks of `groundstar calibrate` and `groundstar validate`: exit codes, JSON
// fields, bad input. Coarse settings keep each run to a few simulations.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;

using Output = ::groundstar::testing::CliOutput;
constexpr auto& run = ::groundstar::testing::run_cli;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// The `key: value` lines of the YAML block that `calibrate` prints under "limits:" for the
// vehicle file (indented, as YAML nests them), by key; a line's comment is left out.
std::map<std::string, std::string> printed_limits(const std::string& out) {
  std::map<std::string, std::string> values;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line) && line != "limits:") {
  }
  while (std::getline(in, line) && !line.empty() &&
         std::isspace(static_cast<unsigned char>(line[0]))) {
    const auto w = ::groundstar::testing::words(line);
    if (w.size() >= 2 && w[0].back() == ':') values[w[0].substr(0, w[0].size() - 1)] = w[1];
  }
  return values;
}

using CalibrateCli = ::groundstar::testing::TempDirTest;

TEST_F(CalibrateCli, CalibrateWritesTheDocumentedJson) {
  const fs::path json = dir_ / "cal.json";
  const Output r =
      run("calibrate --vehicle ugv-small --speeds 0.3 --step-tolerance 0.02 --slope-tolerance 5 "
          "--json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(json);
  // The block to paste into the vehicle file holds the suggested values (as %g: 6 digits).
  const auto printed = printed_limits(r.out);
  ASSERT_TRUE(printed.count("max_step_m")) << r.out;
  EXPECT_NEAR(std::stod(printed.at("max_step_m")), j["suggested"]["max_step_m"].get<double>(), 1e-6)
      << r.out;
  EXPECT_EQ(j["vehicle"], "ugv-small");
  for (const char* key : {"max_step_m", "max_slope_deg", "suggested", "speeds", "runs",
                          "wall_time_s", "sim_time_s", "safety_margin"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const double max_step = j["max_step_m"].get<double>();
  EXPECT_GT(max_step, 0.0);
  EXPECT_LT(max_step, 0.15);  // below the wheel radius
  EXPECT_GT(j["max_slope_deg"].get<double>(), 5.0);
  EXPECT_LE(j["suggested"]["max_step_m"].get<double>(), max_step);
  EXPECT_LE(j["suggested"]["max_slope_deg"].get<double>(), j["max_slope_deg"].get<double>());
  ASSERT_EQ(j["speeds"].size(), 1u);
  const auto& s = j["speeds"][0];
  EXPECT_DOUBLE_EQ(s["speed_m_s"].get<double>(), 0.3);
  for (const char* key : {"max_step_m", "max_slope_deg", "step", "slope", "runs", "wall_time_s"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(j["runs"].get<int>(), s["runs"].get<int>());
  // The tracking trial: the margin suggested is its 95th percentile stray, rounded up to
  // the centimetre.
  ASSERT_TRUE(j.contains("tracking"));
  EXPECT_EQ(j["tracking"]["outcome"], "reached");
  const double stray = j["tracking"]["p95_m"].get<double>();
  EXPECT_GT(stray, 0.0);
  EXPECT_GE(j["tracking"]["max_m"].get<double>(), stray);
  EXPECT_GE(j["suggested"]["body_margin_m"].get<double>(), stray);
  EXPECT_LT(j["suggested"]["body_margin_m"].get<double>(), stray + 0.01 + 1e-9);
  ASSERT_TRUE(printed.count("body_margin_m")) << r.out;
  EXPECT_NEAR(std::stod(printed.at("body_margin_m")), j["suggested"]["body_margin_m"].get<double>(),
              1e-6)
      << r.out;
  EXPECT_LE(s["step"]["failed_m"].get<double>() - s["step"]["climbed_m"].get<double>(), 0.02);
}

TEST_F(CalibrateCli, ValidateWritesTheDocumentedJson) {
  const fs::path json = dir_ / "val.json";
  // Limit 0.08 m: 0.02 and 0.067 m are climbed by both, 0.113 and 0.16 m by neither.
  const Output r =
      run("validate --vehicle ugv-small --max-step 0.08 --cases 4 --resolution 0.02 --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(::groundstar::testing::has_line_words(r.out, {"agreement", "100.0", "%"})) << r.out;
  const auto j = read_json(json);
  EXPECT_EQ(j["vehicle"], "ugv-small");
  for (const char* key : {"agreement", "cases", "limits", "unsafe", "conservative"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["limits"]["max_step_m"].get<double>(), 0.08);
  EXPECT_DOUBLE_EQ(j["agreement"].get<double>(), 1.0);
  EXPECT_EQ(j["unsafe"], 0);
  EXPECT_EQ(j["conservative"], 0);
  ASSERT_EQ(j["cases"].size(), 4u);
  const char* planner[] = {"climb", "climb", "no_path", "no_path"};
  const char* physics[] = {"climbed", "climbed", "failed", "failed"};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& c = j["cases"][i];
    EXPECT_EQ(c["planner"], planner[i]) << i;
    EXPECT_EQ(c["physics"], physics[i]) << i;
    EXPECT_TRUE(c.contains("height_m"));
  }
  EXPECT_NEAR(j["cases"][0]["height_m"].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(j["cases"][3]["height_m"].get<double>(), 0.16, 1e-12);
}

TEST_F(CalibrateCli, ValidateExitsThreeOnAnUnsafeLimit) {
  // 0.2 m is beyond what ugv-small's 0.15 m wheels climb: the 0.167 m case is unsafe.
  const fs::path json = dir_ / "val.json";
  const Output r =
      run("validate --vehicle ugv-small --max-step 0.2 --cases 4 --resolution 0.05 --json " +
          json.string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("UNSAFE"), std::string::npos) << r.out;  // the table flags it
  const auto j = read_json(json);
  EXPECT_FALSE(j["pass"].get<bool>()) << j.dump();
  EXPECT_GE(j["unsafe"].get<int>(), 1) << j.dump();
  bool unsafe_0167 = false;
  for (const auto& c : j["cases"]) {
    unsafe_0167 |= std::abs(c["height_m"].get<double>() - 0.2 * 5 / 6) < 1e-3 &&
                   c["planner"] == "climb" && c["physics"] == "failed";
  }
  EXPECT_TRUE(unsafe_0167) << j["cases"].dump();
}

TEST_F(CalibrateCli, BadInputExitsOneWithOneClearLine) {
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"calibrate --vehicle no-such-vehicle", "no-such-vehicle"},
      {"validate --vehicle no-such-vehicle", "no-such-vehicle"},
      {"calibrate --vehicle paper-robot", "legged"},
      {"validate --vehicle paper-robot", "legged"},
      {"calibrate", "--vehicle"},
      {"calibrate --vehicle ugv-small --margin 2", "--margin"},
      {"calibrate --vehicle ugv-small --speeds 0", "--speeds"},
      {"calibrate --vehicle ugv-small --json " + dir_.string(), "not a regular file"},
      {"validate --vehicle ugv-small --max-step 0", "--max-step"},
      {"validate --vehicle ugv-small --cases 1", "--cases"},
  };
  for (const Case& c : cases) {
    const Output r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "not one line: " << c.args << "\n" << r.out;
  }
}

}  // namespace
