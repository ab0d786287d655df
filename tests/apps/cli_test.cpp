// End-to-end checks of the groundstar command line: exit codes, messages, JSON fields.

#include "support/cli.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;

using Output = ::groundstar::testing::CliOutput;
using ::groundstar::testing::has_line_words;
using ::groundstar::testing::words;
constexpr auto& run = ::groundstar::testing::run_cli;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

using Cli = ::groundstar::testing::TempDirTest;

TEST_F(Cli, PlanWritesTheDocumentedJson) {
  const fs::path json = dir_ / "plan.json";
  const Output r = run("plan paper-s2 --planner octree --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(json);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["planner"], "octree");
  for (const char* key :
       {"path_length_m", "path_length_cells", "path", "raw_path", "segments", "climbs", "stats"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key :
       {"voxelize_ms", "build_ms", "search_ms", "total_ms", "expanded", "leaves", "structure_bytes",
        "search_bytes", "repaired_edges", "blocked_edges", "measured_edges"}) {
    EXPECT_TRUE(j["stats"].contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["stats"]["total_ms"].get<double>(),
                   j["stats"]["build_ms"].get<double>() + j["stats"]["search_ms"].get<double>());
  EXPECT_FALSE(j["climbs"].empty());
  EXPECT_NEAR(j["path_length_cells"].get<double>(), j["path_length_m"].get<double>() / 0.5, 1e-9);
  EXPECT_FALSE(fs::exists(json.string() + ".tmp." + std::to_string(::getpid())));
}

TEST_F(Cli, CheckVerifiesEveryBuiltinSceneWithEveryPlanner) {
  for (const char* scene : {"paper-s1", "paper-s2", "yard", "ramp", "stairs:0.05"}) {
    for (const char* planner : {"grid", "octree", "hierarchical"}) {
      for (const char* constraints : {"hard", "soft", "soft+hard"}) {
        // The grid's soft+hard search of the yard's air takes 3 s (a minute under the
        // sanitizers); the planner tests check it on the paper scenes.
        if (std::string(scene) == "yard" && std::string(planner) == "grid" &&
            std::string(constraints) == "soft+hard") {
          continue;
        }
        const std::string what = std::string(scene) + " " + planner + " " + constraints;
        const fs::path json = dir_ / "plan.json";
        const Output r =
            run(std::string("plan ") + scene + " --planner " + planner + " --constraints " +
                constraints + " --check -q --json " + json.string());
        ASSERT_EQ(r.code, 0) << what << "\n" << r.out;
        EXPECT_EQ(r.out.find("VIOLATED"), std::string::npos) << r.out;
        const auto checks = read_json(json)["checks"];
        // The hierarchical planner's fine maps exist a window at a time, checked as they do.
        const bool hierarchical = std::string(planner) == "hierarchical";
        ASSERT_TRUE(checks.contains(hierarchical ? "windows" : "path")) << what << checks.dump();
        if (std::string(planner) == "octree") {
          EXPECT_TRUE(checks.contains("octree")) << what;
        }
        if (hierarchical) {
          EXPECT_EQ(checks.size(), 1u) << what << checks.dump();
        }
        for (const auto& [name, check] : checks.items()) {
          EXPECT_TRUE(check["ok"].get<bool>()) << what << " " << name << check.dump();
          EXPECT_TRUE(check["violations"].empty()) << what << " " << name << check.dump();
          EXPECT_GT(check["invariants"].get<std::size_t>(), 0u) << what << " " << name;
        }
      }
    }
  }
}

TEST_F(Cli, HierarchicalPlanListsItsLevels) {
  const fs::path json = dir_ / "plan.json";
  const Output r =
      run("plan yard --planner hierarchical --coarse-resolution 0.2 --corridor-m 3 "
          "--window-m 8 -q --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(json);
  EXPECT_EQ(j["planner"], "hierarchical");
  const auto& levels = j["stats"]["levels"];
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_EQ(levels[0]["level"], "coarse");
  EXPECT_DOUBLE_EQ(levels[0]["resolution_m"].get<double>(), 0.2);
  EXPECT_EQ(levels[1]["level"], "fine");
  EXPECT_DOUBLE_EQ(levels[1]["resolution_m"].get<double>(), 0.05);  // the yard's own cells
  // 3 m, or wider where a window was planned again (the coarse route climbs pallets the
  // vehicle cannot: a 0.2 m cell hides their height).
  EXPECT_GE(levels[1]["corridor_m"].get<double>(), 3.0);
  EXPECT_LE(levels[1]["corridor_m"].get<double>(), 12.0);
  EXPECT_GE(levels[1]["windows"].get<int>(), 3);
  for (const char* key : {"columns", "leaves", "voxelize_ms", "build_ms", "search_ms",
                          "structure_bytes", "search_bytes", "corridor_area_m2", "replans"}) {
    EXPECT_TRUE(levels[1].contains(key)) << key;
  }
  // Bad hierarchy settings are input errors naming the flag.
  const Output bad = run("plan yard --planner hierarchical --coarse-resolution 0.3");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("coarse resolution 0.3 m must be 2, 4, 8, ... or 64 times the map's "
                         "0.05 m"),
            std::string::npos)
      << bad.out;
  const Output negative = run("plan yard --planner hierarchical --corridor-m -2");
  EXPECT_EQ(negative.code, 1);
  EXPECT_NE(negative.out.find("--corridor-m = -2: must be > 0"), std::string::npos) << negative.out;
}

// town-1km at 0.2 m: one level fits, but its octree route keeps an edge no fine detour near
// it repairs and the grid cannot hold the map (4e9 cells); coarse-to-fine answers instead.
TEST_F(Cli, AnUnsoundOctreeRouteIsPlannedAgainCoarseToFine) {
  const fs::path json = dir_ / "plan.json";
  const Output r = run("plan town-1km --resolution 0.2 -q --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the hierarchical planner answered"), std::string::npos) << r.out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["planner"], "hierarchical");
  EXPECT_TRUE(j["fell_back_to_hierarchical"].get<bool>());
  EXPECT_EQ(j["limit_violations"], 0);
}

// ugv-large's outline cannot turn at the corner of an L passage its disc fits (the only
// way): a refusal that says where, in the JSON and on stdout, exit 2.
TEST_F(Cli, APlanTheTurningBodyFitsNoRouteForIsRefusedSayingWhere) {
  const fs::path json = dir_ / "plan.json";
  const Output r =
      run("plan " + (fs::path(GS_TEST_DATA_DIR) / "bad" / "too_narrow_slot.yaml").string() +
          " -q --json " + json.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("too_narrow_at ("), std::string::npos) << r.out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "no_path");
  ASSERT_TRUE(j.contains("heading")) << j.dump();
  EXPECT_TRUE(j["heading"]["too_narrow"].get<bool>());
  ASSERT_TRUE(j["heading"]["too_narrow_at"].is_array());
  EXPECT_NE(j["reason"].get<std::string>().find("too_narrow_at"), std::string::npos);
  // ugv-small's refined route is ok and says where it turns in place.
  const Output s = run("plan yard --vehicle ugv-small -q --check --json " + json.string());
  ASSERT_EQ(s.code, 0) << s.out;
  std::ifstream in2(json);
  const auto k = nlohmann::json::parse(in2);
  EXPECT_EQ(k["status"], "ok");
  EXPECT_EQ(k["headings_rad"].size(), k["path"].size());
  EXPECT_FALSE(k["pivots"].empty());
  EXPECT_FALSE(k["heading"]["too_narrow"].get<bool>());
}

// The turning outline along a one-level plan: in the JSON and on a summary line; a soft
// plan (on the body space) is not checked.
TEST_F(Cli, PlanChecksTheTurningBodyAlongItsPath) {
  const fs::path json = dir_ / "plan.json";
  const Output r = run("plan yard --vehicle ugv-large --heading off -q --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has_line_words(r.out, {"body", "1.60", "x", "1.30", "m", "(margin", "0.05", "m):"}))
      << r.out;
  const auto j = read_json(json);
  ASSERT_TRUE(j.contains("body")) << j.dump();
  const auto& b = j["body"];
  EXPECT_DOUBLE_EQ(b["half_length_m"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(b["half_width_m"].get<double>(), 0.65);
  EXPECT_DOUBLE_EQ(b["margin_m"].get<double>(), 0.05);
  EXPECT_GT(b["poses"].get<int>(), 100);
  EXPECT_LE(b["deep_hits"].get<int>(), b["straight_hits"].get<int>() + b["turn_hits"].get<int>());
  EXPECT_EQ(b["clear"].get<bool>(), b["straight_hits"] == 0 && b["turn_hits"] == 0);
  const fs::path soft = dir_ / "soft.json";
  ASSERT_EQ(run("plan yard --vehicle ugv-large --constraints soft -q --json " + soft.string()).code,
            0);
  std::ifstream sin(soft);
  EXPECT_FALSE(nlohmann::json::parse(sin).contains("body"));
}

TEST_F(Cli, PlanReportsPeakMemoryAndTheThreadCountNeverChangesIt) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json";
  const Output r1 = run("plan yard --vehicle ugv-small --threads 1 -q --json " + a.string());
  const Output r2 = run("plan yard --vehicle ugv-small --threads 2 --json " + b.string());
  ASSERT_EQ(r1.code, 0) << r1.out;
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r1.out.find("peak memory"), std::string::npos) << r1.out;
  std::ifstream ia(a), ib(b);
  const auto ja = nlohmann::json::parse(ia), jb = nlohmann::json::parse(ib);
  EXPECT_GT(ja["stats"]["peak_rss_bytes"].get<double>(), 1e6);
  EXPECT_EQ(ja["path"], jb["path"]);  // the thread count never changes the plan
  EXPECT_EQ(run("plan yard --threads -1").code, 1);
}

TEST_F(Cli, SeedChangesTheGeneratedSceneAndOnlyIt) {
  const auto plan = [&](const std::string& seed) {
    const fs::path json = dir_ / ("seed" + seed + ".json");
    const Output r = run("plan paper-s1 --seed " + seed + " --json " + json.string());
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(json);
    return nlohmann::json::parse(in)["path"];
  };
  const auto a = plan("3"), b = plan("3"), c = plan("4");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(Cli, ExampleCourtyardClimbsTheCurbAndTakesTheRamp) {
  const fs::path json = dir_ / "courtyard.json";
  const Output r =
      run("plan " + std::string(GS_EXAMPLES_DIR) + "/courtyard.yaml --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["climbs"].size(), 1u);  // the 5 cm curb; the ramp is a slope, the stairs too tall
  EXPECT_NEAR(j["climbs"][0]["height_m"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["path"].back()[2].get<double>(), 0.30, 1e-9);  // on the landing
  EXPECT_LE(j["max_step_m"].get<double>(), 0.084);
}

TEST_F(Cli, JsonReplacesALinkAndNeverWritesOverSpecialFiles) {
  // A link is replaced by the output; what it pointed at (another's file) is never written.
  { std::ofstream(dir_ / "target.json") << "keep"; }
  fs::create_symlink(dir_ / "target.json", dir_ / "link.json");
  EXPECT_EQ(run("plan paper-s1 --json " + (dir_ / "link.json").string()).code, 0);
  EXPECT_FALSE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "link.json"));
  std::ifstream target(dir_ / "target.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(target), {}), "keep");
  const Output r = run("plan paper-s1 --json " + dir_.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("not a regular file"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_directory(dir_));
}

// A stopped run leaves nothing: its temporary files are removed by the signal handler.
TEST_F(Cli, SigtermRemovesTemporaryFiles) {
  const fs::path telemetry = dir_ / "t.csv", replay = dir_ / "r.jsonl";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    // The yard at 5 cm/s: seconds of driving (more under the sanitizers) after a quick plan.
    ::execl(GS_CLI_PATH, GS_CLI_PATH, "sim", "yard", "--vehicle", "ugv-small", "--speed", "0.05",
            "-q", "--telemetry", telemetry.c_str(), "--replay", replay.c_str(), nullptr);
    ::_exit(127);
  }
  const auto temporaries = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) {
      n += e.path().filename().string().find(".tmp.") != std::string::npos;
    }
    return n;
  };
  // Both streams open once the plan is made, long before the drive ends.
  for (int i = 0; i < 600 && temporaries() < 2; ++i) ::usleep(100'000);
  ASSERT_EQ(temporaries(), 2) << "the run never opened its outputs";
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_EQ(temporaries(), 0);
  EXPECT_FALSE(fs::exists(telemetry));
  EXPECT_FALSE(fs::exists(replay));
}

TEST_F(Cli, NoPathExitsTwo) {
  // A pen of tall walls around the goal.
  const fs::path scene = write("pen.yaml", R"(
map: {resolution_m: 1.0, size_cells: [20, 20, 10]}
floor: true
primitives:
  - box: {min_m: [10, 10, 0], max_m: [16, 11, 8]}
  - box: {min_m: [10, 15, 0], max_m: [16, 16, 8]}
  - box: {min_m: [10, 10, 0], max_m: [11, 16, 8]}
  - box: {min_m: [15, 10, 0], max_m: [16, 16, 8]}
start_m: [2, 2, 0]
goal_m: [13, 13, 0]
vehicle: ugv-small
)");
  const fs::path json = dir_ / "plan.json";
  const Output r = run("plan " + scene.string() + " --json " + json.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no_path"), std::string::npos);
  // The plan file is complete and says so: no path, nothing to drive.
  const auto j = read_json(json);
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_TRUE(j["path"].empty()) << j.dump();
}

TEST_F(Cli, BadInputExitsOneWithOneClearLine) {
  struct Case {
    std::string args, expect;
  };
  const fs::path bad_field =
      write("bad.yaml", "map: {resolution_m: -2, size_cells: [4, 4, 4]}\nfloor: true\n");
  const fs::path garbage = write("broken.stl", "this is not a mesh at all");
  const Case cases[] = {
      {"plan no-such-scene", "no-such-scene"},
      {"plan " + bad_field.string(), "resolution_m"},
      {"plan " + garbage.string(), "broken.stl"},
      {"plan paper-s1 --start 1,2", "--start"},
      {"plan paper-s1 --start 500,2,0", "outside the map"},
      {"plan paper-s1 --start 1,2,0,9", "--start"},
      {"plan paper-s1 --seed -1", "--seed"},
      {"plan paper-s1 --bogus", "--bogus"},
      {"plan paper-s1 --alpha 1e300", "--alpha"},
      {"plan paper-s1 --resolution 1e300", "beyond 1e7 m"},
      {"plan paper-s1 --heuristic fast", "fast"},
      {"plan paper-s1 --resolution 0", "--resolution"},
      {"plan paper-s1 --vehicle nope.yaml", "nope.yaml"},
      {"bench nothing", "nothing"},
      // Refused before any planning or output: the paper robot is legged.
      {"bench sim --scene paper-s1 --repeat 1", "legged"},
      {"bench render --scene paper-s1", "legged"},
  };
  for (const Case& c : cases) {
    const Output r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find("terminate"), std::string::npos) << "crashed: " << c.args;
    EXPECT_EQ(r.out.find("groundstar bench"), std::string::npos) << "a table began: " << c.args;
  }
}

TEST_F(Cli, BenchPaperWritesOneRecordPerSceneAndPlanner) {
  const fs::path json = dir_ / "bench.json";
  const Output r = run("bench paper --repeat 1 --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Table 1"), std::string::npos);
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.size(), 12u);  // 3 settings x 2 scenes x 2 planners
  for (const auto& rec : j) {
    for (const char* key : {"scene", "planner", "path_length_m", "total_ms", "structure_bytes",
                            "constraints", "alpha"}) {
      EXPECT_TRUE(rec.contains(key)) << key;
    }
    // The paper's settings are its soft constraint, and with it both planners find a path
    // on both scenarios, never climbing above the robot's 3-cell step.
    if (rec["settings"] == "paper") {
      EXPECT_EQ(rec["constraints"], "soft");
      EXPECT_EQ(rec["status"], "ok") << rec.dump();
    }
  }
  // A table shows "n/a" for the search ratios exactly where one of the two searches of a
  // scene found no path, never a number.
  for (const std::string setting : {"ours", "paper", "soft"}) {
    bool failed = false;
    for (const auto& rec : j) {
      failed |= rec["settings"] == setting && rec["status"] != "ok";
    }
    const std::size_t at = r.out.find("Table 1, settings '" + setting + "'");
    ASSERT_NE(at, std::string::npos) << setting;
    const std::string table = r.out.substr(at, r.out.find("Table 1", at + 1) - at);
    const auto cells = words(table);
    const auto has_cell = [](const std::vector<std::string>& c, const std::string& cell) {
      return std::find(c.begin(), c.end(), cell) != c.end();
    };
    EXPECT_EQ(has_cell(cells, "n/a"), failed) << table;
    // A planner without a path has no length: "-", not 0.00.
    const auto row = ::groundstar::testing::line_words(table, {"Path", "length", "[m]"});
    ASSERT_FALSE(row.empty()) << table;
    EXPECT_EQ(has_cell(row, "-"), failed) << table;
    EXPECT_FALSE(has_cell(row, "0.00")) << table;
  }
}

}  // namespace

namespace {

TEST_F(Cli, ABareCloudsFlagsFilterItsPoints) {
  // A floor scanned densely (4 points a 5 cm cell) and a wall of lone points across it (one a
  // cell, sensor noise): every point counts by default, so the wall blocks the way; with
  // --min-points 2 it is noise and the route goes straight through.
  const fs::path scan = dir_ / "ghost.xyz";
  {
    std::ofstream f(scan);
    for (int i = 0; i < 80; ++i) {
      for (int j = 0; j < 40; ++j) {
        for (int k = 0; k < 4; ++k) {
          f << 0.05 * i + 0.0125 + 0.025 * (k % 2) << ' ' << 0.05 * j + 0.0125 + 0.025 * (k / 2)
            << " 0\n";
        }
      }
    }
    for (int j = 0; j < 40; ++j) {
      for (int h = 1; h <= 20; ++h)
        f << "2.025 " << 0.05 * j + 0.025 << ' ' << 0.05 * h + 0.01 << '\n';
    }
  }
  const std::string plan = "plan " + scan.string() +
                           " --resolution 0.05 --vehicle ugv-small --start 0.5,1,0 "
                           "--goal 3.5,1,0 -q --json ";
  const fs::path all = dir_ / "all.json", filtered = dir_ / "filtered.json";
  EXPECT_EQ(run(plan + all.string()).code, 2);  // no path
  EXPECT_EQ(read_json(all)["status"], "no_path");
  ASSERT_EQ(run(plan + filtered.string() + " --min-points 2").code, 0);
  const nlohmann::json f = read_json(filtered);
  EXPECT_EQ(f["status"], "ok");
  EXPECT_NEAR(f["path_length_m"].get<double>(), 3.0, 0.1);
  // The plan says how its scene was read, so a figure of it reads the same cells.
  EXPECT_EQ(f["load"]["min_points"], 2);
  EXPECT_FALSE(read_json(all).contains("load"));
  // A voxel filter of 5 cm leaves one point a cell: the floor too is then under two points.
  EXPECT_EQ(run(plan + filtered.string() + " --min-points 2 --voxel-filter 0.05").code, 2);
}

TEST_F(Cli, AnExportedScanPlansAndDrivesAsItsScene) {
  // The scene at 5 cm cells, and a scan of it (5 points per cell) planned and driven between
  // the same endpoints: the same climb, climbed. (The step's faces lie on cell boundaries,
  // where a face's points may land in the column on either side: lengths agree to a cell.)
  const fs::path mesh_json = dir_ / "mesh.json", cloud_json = dir_ / "cloud.json";
  const fs::path scan = dir_ / "scan.pcd";
  ASSERT_EQ(
      run("plan step:0.05 --vehicle ugv-small --resolution 0.05 -q --json " + mesh_json.string())
          .code,
      0);
  const Output e = run("export step:0.05 -o " + scan.string() + " --points-per-m2 2000");
  ASSERT_EQ(e.code, 0) << e.out;
  EXPECT_TRUE(has_line_words(e.out, {"export", "builtin:step:0.05:"})) << e.out;
  const nlohmann::json mesh = read_json(mesh_json);
  const auto point = [](const nlohmann::json& p) {
    return std::to_string(p[0].get<double>()) + "," + std::to_string(p[1].get<double>()) + "," +
           std::to_string(p[2].get<double>());
  };
  const std::string ends =
      " --start " + point(mesh["start"]["used_m"]) + " --goal " + point(mesh["goal"]["used_m"]);
  ASSERT_EQ(run("plan " + scan.string() + " --vehicle ugv-small --resolution 0.05 -q" + ends +
                " --json " + cloud_json.string())
                .code,
            0);
  const nlohmann::json cloud = read_json(cloud_json);
  ASSERT_EQ(cloud["status"], "ok");
  ASSERT_EQ(cloud["climbs"].size(), mesh["climbs"].size());
  EXPECT_NEAR(cloud["climbs"][0]["height_m"].get<double>(),
              mesh["climbs"][0]["height_m"].get<double>(), 1e-9);
  EXPECT_NEAR(cloud["path_length_m"].get<double>(), mesh["path_length_m"].get<double>(), 0.05);
  const Output s = run("sim " + scan.string() + " --vehicle ugv-small --resolution 0.05 -q" + ends);
  EXPECT_EQ(s.code, 0) << s.out;
  EXPECT_NE(s.out.find("planned: climbed"), std::string::npos) << s.out;
  // Only .pcd, and never over an input.
  const Output xyz = run("export step:0.05 -o " + (dir_ / "a.xyz").string());
  EXPECT_EQ(xyz.code, 1);
  EXPECT_NE(xyz.out.find("expected FILE.pcd"), std::string::npos) << xyz.out;
  const Output over = run("export " + scan.string() + " -o " + scan.string());
  EXPECT_EQ(over.code, 1) << over.out;
}

// The plan JSON of step:0.05 at 5 cm for ugv-small, the reference the map formats meet.
nlohmann::json plan_step_at_5cm(const fs::path& dir) {
  const fs::path json = dir / "mesh.json";
  const Output r =
      run("plan step:0.05 --vehicle ugv-small --resolution 0.05 -q --json " + json.string());
  EXPECT_EQ(r.code, 0) << r.out;
  return read_json(json);
}

// --start and --goal at the endpoints a plan used.
std::string endpoints_of(const nlohmann::json& plan) {
  const auto point = [](const nlohmann::json& p) {
    return std::to_string(p[0].get<double>()) + "," + std::to_string(p[1].get<double>()) + "," +
           std::to_string(p[2].get<double>());
  };
  return " --start " + point(plan["start"]["used_m"]) + " --goal " + point(plan["goal"]["used_m"]);
}

TEST_F(Cli, AnExportedOctoMapPlansAndDrivesAsItsScene) {
  // The scene's voxelisation at 5 cm as a .bt and a .ot, planned (unknown space occupied)
  // and driven between the scene's endpoints: the same climb, a length within 1 %, climbed.
  const nlohmann::json mesh = plan_step_at_5cm(dir_);
  const std::string ends = " --vehicle ugv-small -q" + endpoints_of(mesh);
  for (const char* name : {"map.bt", "map.ot"}) {
    const fs::path map = dir_ / name, out = dir_ / (std::string(name) + ".json");
    const Output e = run("export step:0.05 --resolution 0.05 -o " + map.string());
    ASSERT_EQ(e.code, 0) << e.out;
    EXPECT_TRUE(has_line_words(e.out, {"export", "builtin:step:0.05:", "3200", "occupied"}))
        << e.out;
    ASSERT_EQ(run("plan " + map.string() + ends + " --json " + out.string()).code, 0);
    const nlohmann::json j = read_json(out);
    ASSERT_EQ(j["status"], "ok");
    EXPECT_DOUBLE_EQ(j["grid"]["resolution_m"].get<double>(), 0.05);  // the tree's
    ASSERT_EQ(j["climbs"].size(), mesh["climbs"].size());
    EXPECT_NEAR(j["climbs"][0]["height_m"].get<double>(),
                mesh["climbs"][0]["height_m"].get<double>(), 1e-9);
    EXPECT_NEAR(j["path_length_m"].get<double>(), mesh["path_length_m"].get<double>(),
                0.01 * mesh["path_length_m"].get<double>());
    const Output s = run("sim " + map.string() + ends);
    EXPECT_EQ(s.code, 0) << s.out;
    EXPECT_NE(s.out.find("planned: climbed"), std::string::npos) << s.out;
  }
  // Never over an input.
  const Output over =
      run("export " + (dir_ / "map.bt").string() + " -o " + (dir_ / "map.bt").string());
  EXPECT_EQ(over.code, 1) << over.out;
}

TEST_F(Cli, AnExportedRasterPlansAsItsScene) {
  // The tops of step:0.05's 5 cm columns as a GeoTIFF and an ASCII grid, planned at their
  // pixel between the scene's endpoints: the map's resolution and extent, a path as long
  // within a cell. (At 5 cm the kerb is a 26.6 deg slope between samples: a ramp, no climb.)
  const nlohmann::json mesh = plan_step_at_5cm(dir_);
  const std::string ends = " --vehicle ugv-small -q" + endpoints_of(mesh);
  for (const char* name : {"dem.tif", "dem.asc"}) {
    const fs::path dem = dir_ / name, out = dir_ / (std::string(name) + ".json");
    const Output e = run("export step:0.05 --resolution 0.05 -o " + dem.string());
    ASSERT_EQ(e.code, 0) << e.out;
    EXPECT_TRUE(has_line_words(
        e.out, {"export", "builtin:step:0.05:", "the", "tops", "of", "120", "x", "40"}))
        << e.out;
    const Output p = run("plan " + dem.string() + ends + " --json " + out.string());
    ASSERT_EQ(p.code, 0) << p.out;
    const nlohmann::json j = read_json(out);
    ASSERT_EQ(j["status"], "ok");
    EXPECT_DOUBLE_EQ(j["grid"]["resolution_m"].get<double>(), 0.05);  // the raster's pixel
    EXPECT_NEAR(j["path_length_m"].get<double>(), mesh["path_length_m"].get<double>(), 0.05);
  }
}

}  // namespace
