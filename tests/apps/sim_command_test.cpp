// End-to-end checks of `groundstar sim`: outputs, determinism, exit codes, bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;
using ::groundstar::testing::run_cli;
using SimCli = ::groundstar::testing::TempDirTest;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A ledge 0.3 m high: ugv-small (0.084 m step) has no way down with hard limits; the
// paper's soft constraint drops off it, and physics says what came of that.
constexpr const char* kLedge =
    "name: ledge\n"
    "map: {resolution_m: 0.02, size_cells: [300, 100, 60]}\n"
    "floor: true\n"
    "primitives:\n"
    "  - box: {min_m: [0, 0, 0], max_m: [2.5, 2, 0.3]}\n"
    "start_m: [0.8, 1, 0.3]\n"
    "goal_m: [5, 1, 0]\n"
    "vehicle: ugv-small\n";

TEST_F(SimCli, ASoftPlanDropsOffALedgeAndPhysicsJudgesTheDrop) {
  const fs::path scene = dir_ / "ledge.yaml", plan = dir_ / "plan.json",
                 report = dir_ / "report.json";
  write_text(scene, kLedge);
  EXPECT_EQ(run_cli("plan " + scene.string() + " -q").code, 2);  // hard: no path
  const auto p = run_cli("plan " + scene.string() + " --constraints soft --json " + plan.string());
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("soft constraints"), std::string::npos) << p.out;
  const auto j = read_json(plan);
  EXPECT_EQ(j["params"]["constraints"], "soft");
  ASSERT_EQ(j["drops"].size(), 1u);
  EXPECT_NEAR(j["drops"][0]["height_m"].get<double>(), 0.3, 1e-9);
  // Off the ledge's edge (x 2.5 m): the drop lies where the centre is when the footprint
  // leaves it, its radius (face_lead_m) beyond, along the straight run from x 0.8 m.
  const double drop_x = j["drops"][0]["from"][0].get<double>();
  const double drop_at = j["drops"][0]["at_m"].get<double>();
  EXPECT_NEAR(drop_x, 2.5 + j["face_lead_m"].get<double>(), 0.05) << j["drops"].dump();
  EXPECT_NEAR(drop_at, drop_x - 0.8, 0.05) << j["drops"].dump();
  EXPECT_EQ(j["climbs_over_limit"], 0);
  bool drop_segment = false;
  for (const auto& s : j["segments"]) drop_segment |= s["kind"] == "drop";
  EXPECT_TRUE(drop_segment);
  // Driven from the file, as planned in the run: the same verdict.
  const auto from_file =
      run_cli("sim " + scene.string() + " --plan " + plan.string() + " --json " + report.string());
  EXPECT_EQ(from_file.code, 3) << from_file.out;
  const auto rep = read_json(report);
  EXPECT_EQ(rep["outcome"], "tipped");
  ASSERT_EQ(rep["drops"].size(), 1u);
  EXPECT_EQ(rep["drops"][0]["outcome"], "tipped");
  // The drop the plan file names, where it names it.
  EXPECT_NEAR(rep["drops"][0]["at_m"].get<double>(), drop_at, 1e-9);
  EXPECT_NEAR(rep["drops"][0]["planned_height_m"].get<double>(), 0.3, 1e-9);
  const fs::path planned_report = dir_ / "planned.json";
  const auto planned =
      run_cli("sim " + scene.string() + " --constraints soft -q --json " + planned_report.string());
  EXPECT_EQ(planned.code, 3) << planned.out;
  const auto planned_rep = read_json(planned_report);
  EXPECT_EQ(planned_rep["outcome"], "tipped");
  EXPECT_EQ(planned_rep["plan"]["source"], "planned");
}

TEST_F(SimCli, ConstraintsFlagIsCheckedAndNamed) {
  const auto r = run_cli("plan yard --constraints loose");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--constraints = 'loose': expected hard|soft|soft+hard"), std::string::npos)
      << r.out;
}

TEST_F(SimCli, YardMissionWritesReportTelemetryAndReplay) {
  const fs::path report = dir_ / "report.json", tel = dir_ / "tel.csv", rep = dir_ / "r.jsonl";
  const auto r = run_cli("sim yard --vehicle ugv-small --json " + report.string() +
                         " --telemetry " + tel.string() + " --replay " + rep.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(report);
  EXPECT_EQ(j["format"], "groundstar.report");
  EXPECT_EQ(j["outcome"], "reached");
  for (const char* key :
       {"sim_time_s", "wall_time_s", "distance_m", "cross_track_rms_m", "max_roll_deg",
        "max_pitch_deg", "time_at_torque_cap_s", "chassis_strikes", "effective_track_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // ugv-small's file leaves it to the simulator, which measures it wider than the track.
  EXPECT_GT(j["effective_track_m"].get<double>(), 0.53);
  EXPECT_NE(r.out.find("steering track"), std::string::npos) << r.out;
  ASSERT_FALSE(j["climbs"].empty());  // the yard's route climbs a curb and a low step
  for (const auto& c : j["climbs"]) {
    for (const char* key : {"at_m", "planned_height_m", "outcome", "time_s"}) {
      EXPECT_TRUE(c.contains(key)) << key;
    }
    EXPECT_EQ(c["outcome"], "climbed");
  }
  const std::string csv = slurp(tel);
  EXPECT_EQ(csv.rfind("t_s,x_m,y_m,z_m,", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1000);  // 60 Hz over ~35 s
  std::ifstream replay(rep);
  std::string first;
  std::getline(replay, first);
  const auto h = nlohmann::json::parse(first);
  EXPECT_EQ(h["format"], "groundstar.replay");
  EXPECT_EQ(h["version"], 1);
  EXPECT_EQ(h["bodies"].size(), 5u);  // chassis and four wheels
}

TEST_F(SimCli, TwoRunsGiveIdenticalOutputs) {
  std::string tel[2], rep[2];
  nlohmann::json report[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path base = dir_ / std::to_string(i);
    const auto r =
        run_cli("sim step:0.05 --vehicle ugv-small --json " + base.string() + ".json --telemetry " +
                base.string() + ".csv --replay " + base.string() + ".jsonl");
    ASSERT_EQ(r.code, 0) << r.out;
    tel[i] = slurp(base.string() + ".csv");
    rep[i] = slurp(base.string() + ".jsonl");
    report[i] = read_json(base.string() + ".json");
    // Wall-clock figures are the only fields that may differ (docs/formats.md, "Outputs").
    report[i].erase("wall_time_s");
    report[i].erase("real_time_factor");
    report[i]["plan"].erase("search_ms");
  }
  EXPECT_EQ(tel[0], tel[1]);
  EXPECT_EQ(rep[0], rep[1]);
  EXPECT_EQ(report[0].dump(), report[1].dump());
}

TEST_F(SimCli, DrivesAPlanFileAndFailsAClimbTooHighWithExit3) {
  // The planner refuses a 0.3 m step for ugv-small; a hand-made plan drives at it anyway.
  const fs::path plan = dir_ / "plan.json", report = dir_ / "report.json";
  write_text(plan, R"({"format":"groundstar.plan","version":1,"status":"ok","planner":"manual",
    "path_length_m":4.05,"limits":{"max_step_m":0.084},"path":[[0.75,1.0,0.0],[2.0,1.0,0.0],[2.0,1.0,0.3],[4.5,1.0,0.3]],
    "climbs":[{"at_m":1.25,"height_m":0.3}]})");
  const auto r = run_cli("sim step:0.3 --vehicle ugv-small --plan " + plan.string() + " --json " +
                         report.string());
  EXPECT_EQ(r.code, 3) << r.out;
  const auto j = read_json(report);
  EXPECT_NE(j["outcome"], "reached");
  ASSERT_EQ(j["climbs"].size(), 1u);
  EXPECT_EQ(j["climbs"][0]["outcome"], "failed");
}

TEST_F(SimCli, NoPathIsExit2) {
  const auto r = run_cli("sim step:0.3 --vehicle ugv-small");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no_path"), std::string::npos) << r.out;
}

TEST_F(SimCli, BadInputIsOneClearLineAndExit1) {
  const fs::path report = dir_ / "report.json";
  const fs::path bad_version = dir_ / "v2.json", no_path = dir_ / "none.json",
                 bad_point = dir_ / "point.json";
  write_text(bad_version, R"({"format":"groundstar.plan","version":2,"status":"ok"})");
  write_text(no_path, R"({"format":"groundstar.plan","version":1,"status":"no_path"})");
  write_text(bad_point, R"({"format":"groundstar.plan","version":1,"status":"ok","path_length_m":1,
    "path":[[0,0,0],[1,"x",0]]})");
  const std::pair<std::string, std::string> cases[] = {
      {"sim yard --plan " + (dir_ / "missing.json").string(), "no such file"},
      {"sim yard --plan " + bad_version.string(), "field 'version' = 2"},
      {"sim yard --plan " + no_path.string(), "field 'status' = \"no_path\""},
      {"sim yard --plan " + bad_point.string(), "path[1]"},
      {"sim paper-s2", "legged"},
      {"sim yard --vehicle ugv-small --speed -1", "--speed"},
      {"sim yard --vehicle no-such-vehicle", "unknown vehicle 'no-such-vehicle'"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run_cli(args + " --json " + report.string());
    EXPECT_EQ(r.code, 1) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(report)) << args;
  }
}

}  // namespace
