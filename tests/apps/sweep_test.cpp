// `groundstar sweep`: cases, results, sharding + merge, resume, bad sweep files, determinism.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;

using Output = ::groundstar::testing::CliOutput;
using ::groundstar::testing::has_line_words;
constexpr auto& run = ::groundstar::testing::run_cli;

using Sweep = ::groundstar::testing::TempDirTest;

const std::string kData = std::string(GS_TEST_DATA_DIR) + "/sweeps/";
const std::string kTiny = kData + "tiny.yaml";  // 6 plan-only cases

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::vector<nlohmann::json> read_jsonl(const fs::path& p) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

std::set<std::string> case_files(const fs::path& dir) {
  std::set<std::string> names;
  if (!fs::exists(dir / "cases")) return names;
  for (const auto& e : fs::directory_iterator(dir / "cases")) {
    names.insert(e.path().filename().string());
  }
  return names;
}

// Each case record in dir/cases by file name: its inode and bytes. A case the sweep skips
// keeps its file; one it runs is written anew (a new file renamed into place).
using CaseRecords = std::map<std::string, std::pair<ino_t, std::string>>;
CaseRecords case_records(const fs::path& dir) {
  CaseRecords records;
  for (const std::string& name : case_files(dir)) {
    struct stat st {};
    EXPECT_EQ(::stat((dir / "cases" / name).c_str(), &st), 0) << name;
    records[name] = {st.st_ino, read(dir / "cases" / name)};
  }
  return records;
}

// Which cases a run over `before` ran (their records new or rewritten) and skipped (kept).
struct RunCases {
  std::set<std::string> ran, skipped;
};
RunCases run_cases(const CaseRecords& before, const CaseRecords& after) {
  RunCases r;
  for (const auto& [name, record] : after) {
    const auto it = before.find(name);
    (it != before.end() && it->second == record ? r.skipped : r.ran).insert(name);
  }
  return r;
}

// Runs `sweep FILE -o OUT -q ARGS`; its results.jsonl rows, none (and a failure) on a bad exit.
std::vector<nlohmann::json> sweep_rows(const fs::path& file, const fs::path& out,
                                       const std::string& args = "") {
  const Output r = run("sweep " + file.string() + " -o " + out.string() + " -q " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  if (r.code != 0) return {};
  return read_jsonl(out / "results.jsonl");
}

// "2of7" (a helper: GCC 12 warns falsely about `"literal" + std::string` in loops).
std::string shard_name(int k, int n) {
  return std::to_string(k).append("of").append(std::to_string(n));
}

// The three α of a scene plan on one map and one footprint mask: with one worker, the
// first case of each scene builds them and the next two reuse them, with the same results as
// when each case built its own.
TEST_F(Sweep, CasesOnTheSameSceneShareItsMapAndFootprint) {
  const fs::path one = dir_ / "one", two = dir_ / "two";
  const auto rows = sweep_rows(kTiny, one, "--jobs 1");
  ASSERT_EQ(rows.size(), 6u);
  std::map<std::string, std::vector<bool>> maps, footprints;  // per scene, in case order
  for (const auto& row : rows) {
    const auto record =
        nlohmann::json::parse(read(one / "cases" / (row["id"].get<std::string>() + ".json")));
    const auto& timing = record["timing"];
    const std::string scene = row["inputs"]["scene"].get<std::string>();
    maps[scene].push_back(timing["map_reused"].get<bool>());
    footprints[scene].push_back(timing["footprint_reused"].get<bool>());
    if (timing["map_reused"].get<bool>()) {
      EXPECT_EQ(timing["voxelize_ms"].get<double>(), 0.0);
    }
    if (timing["footprint_reused"].get<bool>()) {
      EXPECT_EQ(timing["footprint_ms"].get<double>(), 0.0);
    }
  }
  ASSERT_EQ(maps.size(), 2u);
  for (const auto& [scene, flags] : maps) {
    EXPECT_EQ(flags, (std::vector<bool>{false, true, true})) << scene;
    EXPECT_EQ(footprints[scene], (std::vector<bool>{false, true, true})) << scene;
  }
  // Two workers share them across threads; the results are the same bytes.
  sweep_rows(kTiny, two, "--jobs 2");
  EXPECT_EQ(read(one / "results.csv"), read(two / "results.csv"));
  EXPECT_EQ(read(one / "results.jsonl"), read(two / "results.jsonl"));
}

TEST_F(Sweep, RunsEveryCaseAndWritesOneRowPerCaseInOrder) {
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + kTiny + " -o " + out.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has_line_words(r.out, {"ran", "6,", "skipped", "0"})) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("peak RSS"), std::string::npos) << r.out;
  EXPECT_EQ(case_files(out).size(), 6u);

  const auto rows = read_jsonl(out / "results.jsonl");
  ASSERT_EQ(rows.size(), 6u);
  // Times and memory of each case, apart from the deterministic rows.
  const std::string timing = read(out / "timing.csv");
  EXPECT_EQ(timing.rfind("index,id,threads,map_reused,voxelize_ms,", 0), 0u) << timing;
  EXPECT_EQ(std::count(timing.begin(), timing.end(), '\n'), 7) << timing;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row["index"], i);
    const std::string id = row["id"];
    EXPECT_EQ(id.size(), 16u);
    EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
    ids.insert(id);
    EXPECT_FALSE(row.contains("timing")) << "timing must stay out of the deterministic rows";
    // The draped path, for the profiles: from the scene's start (x 0.75 m) onto the step;
    // none where there is no path (ugv-small cannot climb step:0.1).
    const auto& path = row["plan"]["path"];
    if (row["status"] == "ok") {
      ASSERT_TRUE(path.is_array() && path.size() >= 2) << row.dump();
      EXPECT_NEAR(path.front()[0].get<double>(), 0.75, 0.05);
      EXPECT_GT(path.back()[0].get<double>(), 2.0);
    } else {
      EXPECT_TRUE(path.is_array() && path.empty()) << row.dump();
    }
    EXPECT_TRUE(fs::exists(out / "cases" / (id + ".json")));
    for (const char* key : {"label", "inputs", "status", "settings", "plan", "mission"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
  }
  EXPECT_EQ(ids.size(), 6u);
  // The fixed order: scenes outer, alpha innermost.
  EXPECT_EQ(rows[0]["inputs"]["scene"], "step:0.05");
  EXPECT_EQ(rows[0]["inputs"]["alpha"], 0.0);
  EXPECT_EQ(rows[2]["inputs"]["alpha"], 5.0);
  EXPECT_EQ(rows[3]["inputs"]["scene"], "step:0.1");
  // ugv-small climbs 5 cm, not 10 cm (its limit is 0.084 m).
  EXPECT_EQ(rows[0]["status"], "ok");
  EXPECT_GT(rows[0]["plan"]["path_length_m"].get<double>(), 3.0);
  EXPECT_EQ(rows[0]["plan"]["climbs"].size(), 1u);
  EXPECT_EQ(rows[3]["status"], "no_path");
  EXPECT_TRUE(rows[0]["mission"].is_null());  // plan only
  // One plan serializer: a case's plan is `groundstar plan --json` of the same mission, but
  // for its times and memory (the record keeps those in its timing).
  const fs::path plan_file = dir_ / "step-alpha5.json";
  ASSERT_EQ(
      run("plan step:0.05 --vehicle ugv-small --alpha 5 -q --json " + plan_file.string()).code, 0);
  nlohmann::json cli_plan = nlohmann::json::parse(read(plan_file));
  for (const char* key : {"voxelize_ms", "footprint_ms", "build_ms", "search_ms", "total_ms",
                          "drape_ms", "peak_rss_bytes"}) {
    ASSERT_TRUE(cli_plan["stats"].contains(key)) << key;
    cli_plan["stats"].erase(key);
  }
  if (cli_plan.contains("heading")) cli_plan["heading"].erase("ms");
  EXPECT_EQ(rows[2]["plan"], cli_plan);

  // Ids are a hash of the inputs alone, the same on every run and machine: FNV-1a 64 of
  // "groundstar.sweep.case v1\nscene=step:0.05\nseed=\nvehicle=ugv-small\nsim=false\n
  // planner=\nalpha=0\nmax_step_m=\nheuristic=\nneighbors=\n", then MurmurHash3's finaliser.
  EXPECT_EQ(rows[0]["id"], "0212d11f1a1693f8") << rows[0].dump();
  EXPECT_EQ(rows[0]["label"], "step:0.05 ugv-small alpha=0");

  // The case file keeps the timings, apart.
  std::ifstream in(out / "cases" / (rows[0]["id"].get<std::string>() + ".json"));
  const auto rec = nlohmann::json::parse(in);
  EXPECT_EQ(rec["format"], "groundstar.sweep.case");
  for (const char* key : {"search_ms", "build_ms", "case_wall_s", "peak_rss_bytes"}) {
    EXPECT_TRUE(rec["timing"].contains(key)) << key;
  }

  const std::string csv = read(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // header + 6 rows
  EXPECT_EQ(csv.rfind("index,id,label,scene,seed,vehicle,planner,alpha,max_step_m", 0), 0u) << csv;
}

TEST_F(Sweep, ShardsCoverEveryCaseExactlyOnceAndMergeEqualsTheLocalRun) {
  const fs::path local = dir_ / "local";
  ASSERT_EQ(run("sweep " + kTiny + " -o " + local.string() + " -q").code, 0);
  const std::set<std::string> all = case_files(local);
  ASSERT_EQ(all.size(), 6u);
  const std::string jsonl = read(local / "results.jsonl");
  const std::string csv = read(local / "results.csv");
  for (int n = 1; n <= 7; ++n) {
    std::string dirs;
    std::multiset<std::string> seen;
    for (int k = 0; k < n; ++k) {
      const fs::path d = dir_ / ("shard" + shard_name(k, n));
      const std::string shard = std::to_string(k).append("/").append(std::to_string(n));
      const Output r = run("sweep " + kTiny + " -o " + d.string() + " --shard " + shard + " -q");
      ASSERT_EQ(r.code, 0) << shard << "\n" << r.out;
      for (const auto& f : case_files(d)) seen.insert(f);
      dirs.append(" ").append(d.string());
    }
    // Every case ran in exactly one shard.
    EXPECT_EQ(seen.size(), all.size()) << "N = " << n;
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()), all) << "N = " << n;
    const fs::path merged = dir_ / ("merged" + std::to_string(n));
    const Output m = run("sweep merge" + dirs + " -o " + merged.string());
    ASSERT_EQ(m.code, 0) << m.out;
    EXPECT_EQ(read(merged / "results.jsonl"), jsonl) << "N = " << n;
    EXPECT_EQ(read(merged / "results.csv"), csv) << "N = " << n;
    EXPECT_EQ(case_files(merged), all);
    for (const char* plot :
         {"success-vs-alpha.png", "length-vs-alpha.png", "profile-step_0.05.png"}) {
      ASSERT_TRUE(fs::exists(local / "plots" / plot)) << plot;
      EXPECT_EQ(read(merged / "plots" / plot), read(local / "plots" / plot))
          << plot << " N = " << n;
    }
  }
}

TEST_F(Sweep, ResumeSkipsFinishedCasesAndRerunsATruncatedOne) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("sweep " + kTiny + " -o " + out.string() + " -q").code, 0);
  const std::string jsonl = read(out / "results.jsonl");

  const CaseRecords done = case_records(out);
  ASSERT_EQ(done.size(), 6u);
  const Output again = run("sweep " + kTiny + " -o " + out.string() + " -q");
  ASSERT_EQ(again.code, 0) << again.out;
  const RunCases second = run_cases(done, case_records(out));
  EXPECT_EQ(second.ran.size(), 0u);
  EXPECT_EQ(second.skipped.size(), 6u);
  EXPECT_EQ(read(out / "results.jsonl"), jsonl);

  // Cut one result in half and empty another: both run again, the rest are kept.
  const auto rows = read_jsonl(out / "results.jsonl");
  const fs::path cut = out / "cases" / (rows[1]["id"].get<std::string>() + ".json");
  const fs::path empty = out / "cases" / (rows[4]["id"].get<std::string>() + ".json");
  const std::string text = read(cut);
  std::ofstream(cut, std::ios::binary | std::ios::trunc) << text.substr(0, text.size() / 2);
  std::ofstream(empty, std::ios::binary | std::ios::trunc);
  const CaseRecords damaged = case_records(out);
  const Output fixed = run("sweep " + kTiny + " -o " + out.string() + " -q");
  ASSERT_EQ(fixed.code, 0) << fixed.out;
  const RunCases third = run_cases(damaged, case_records(out));
  EXPECT_EQ(third.ran, (std::set<std::string>{cut.filename().string(), empty.filename().string()}));
  EXPECT_EQ(third.skipped.size(), 4u);
  EXPECT_NE(fixed.out.find("2 of them rerun"), std::string::npos) << fixed.out;
  EXPECT_EQ(read(out / "results.jsonl"), jsonl);
  EXPECT_TRUE(nlohmann::json::accept(read(cut)));

  // A sweep with one more alpha reuses the six cases it shares (ids depend on inputs only).
  const fs::path more = write("more.yaml", R"(
sweep: tiny
scenes: [step:0.05, step:0.1]
vehicles: [ugv-small]
planner:
  alpha: [0, 1, 2, 5]
sim: false
)");
  const CaseRecords six = case_records(out);
  const Output grown = run("sweep " + more.string() + " -o " + out.string() + " -q");
  ASSERT_EQ(grown.code, 0) << grown.out;
  const RunCases fourth = run_cases(six, case_records(out));
  EXPECT_EQ(fourth.ran.size(), 2u);
  EXPECT_EQ(fourth.skipped.size(), 6u);
  const auto grown_rows = read_jsonl(out / "results.jsonl");
  EXPECT_EQ(grown_rows.size(), 8u);
  // The two it ran are the new alpha's.
  for (const auto& row : grown_rows) {
    EXPECT_EQ(fourth.ran.count(row["id"].get<std::string>() + ".json") == 1,
              row["inputs"]["alpha"] == 2.0)
        << row.dump();
  }
}

TEST_F(Sweep, JobsNeverChangeTheResults) {
  const std::string file = kData + "sim-tiny.yaml";  // plan + sim, 4 cases
  const fs::path a = dir_ / "jobs1", b = dir_ / "jobs2";
  const Output r1 = run("sweep " + file + " -o " + a.string() + " --jobs 1 -q");
  const Output r2 = run("sweep " + file + " -o " + b.string() + " --jobs 2 -q");
  ASSERT_EQ(r1.code, 0) << r1.out;
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r2.out.find("2 workers"), std::string::npos) << r2.out;
  const std::string jsonl = read(a / "results.jsonl");
  EXPECT_EQ(read(b / "results.jsonl"), jsonl);
  EXPECT_EQ(read(b / "results.csv"), read(a / "results.csv"));
  const auto rows = read_jsonl(a / "results.jsonl");
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    ASSERT_EQ(row["status"], "ok") << row.dump();
    ASSERT_TRUE(row["mission"].is_object()) << row.dump();
    EXPECT_EQ(row["mission"]["outcome"], "reached") << row.dump();
    EXPECT_EQ(row["mission"]["climbs_climbed"], 1) << row.dump();
    EXPECT_EQ(row["mission"]["climbs_failed"], 0) << row.dump();
    EXPECT_GT(row["mission"]["sim_time_s"].get<double>(), 1.0);
    EXPECT_FALSE(row["mission"].contains("wall_time_s"));  // timing, kept in the case file
    EXPECT_NEAR(row["settings"]["max_step_m"].get<double>(),
                row["inputs"]["max_step_m"].get<double>(), 0.0);
  }
  // The vehicle's effective track is measured by the first case and reused by the rest
  // (one worker: in case order), and every mission steered through the same one.
  std::vector<bool> reused;
  for (const auto& row : rows) {
    const auto record =
        nlohmann::json::parse(read(a / "cases" / (row["id"].get<std::string>() + ".json")));
    reused.push_back(record["timing"]["effective_track_reused"].get<bool>());
    EXPECT_EQ(row["mission"]["effective_track_m"], rows[0]["mission"]["effective_track_m"]);
  }
  EXPECT_EQ(reused, (std::vector<bool>{false, true, true, true}));
  // Per (alpha, max_step_m): four groups, each one case, all reached.
  EXPECT_NE(r1.out.find("100.0%"), std::string::npos) << r1.out;
  EXPECT_NE(r1.out.find("0 of 1"), std::string::npos) << r1.out;
}

TEST_F(Sweep, ASceneThatFailsAtRunTimeIsAnErrorRowNotAFailedSweep) {
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + kData + "with-errors.yaml -o " + out.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 error"), std::string::npos) << r.out;
  const auto rows = read_jsonl(out / "results.jsonl");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["status"], "ok");
  EXPECT_EQ(rows[1]["status"], "error");
  EXPECT_EQ(rows[1]["error_stage"], "load");
  // The path as the sweep file gives it (no machine-specific directory), field and value.
  EXPECT_EQ(rows[1]["error"], "broken-scene.yaml: field 'map.resolution_m' = -2: must be > 0")
      << rows[1].dump();
  EXPECT_NE(r.out.find("map.resolution_m"), std::string::npos) << r.out;
}

struct BadSweep {
  const char* name;
  const char* yaml;
  const char* message;  // a piece of the one-line error
};

class SweepBadFile : public ::groundstar::testing::TempDirTest,
                     public ::testing::WithParamInterface<BadSweep> {};

TEST_P(SweepBadFile, ExitsOneNamingTheFieldBeforeAnyCaseRuns) {
  const fs::path file = write("bad.yaml", GetParam().yaml);
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + file.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(GetParam().message), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line:\n" << r.out;
  EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "wrote output for a bad sweep file";
}

INSTANTIATE_TEST_SUITE_P(
    Sweep, SweepBadFile,
    ::testing::Values(
        BadSweep{"UnknownScene", "scenes: [step:0.05, yrd]\n", "field 'scenes[1]' = 'yrd'"},
        BadSweep{"MissingSceneFile", "scenes: [nowhere/scene.yaml]\n",
                 "field 'scenes[0]' = 'nowhere/scene.yaml': cannot open scene file"},
        BadSweep{"BadBuiltinParameter", "scenes: ['step:abc']\n", "field 'scenes[0]' = 'step:abc'"},
        BadSweep{"EmptyScenes", "scenes: []\n", "field 'scenes' = []: empty list"},
        BadSweep{"NoScenes", "sweep: x\n", "field 'scenes': missing required field"},
        BadSweep{"EmptyAlphas", "scenes: [yard]\nplanner: {alpha: []}\n",
                 "field 'planner.alpha' = []: empty list"},
        BadSweep{"NegativeAlpha", "scenes: [yard]\nplanner: {alpha: [0, -1]}\n",
                 "field 'planner.alpha[1]' = '-1': must be >= 0"},
        BadSweep{"ZeroStep", "scenes: [yard]\nplanner: {max_step_m: [0.06, 0]}\n",
                 "field 'planner.max_step_m[1]' = '0': must be > 0"},
        BadSweep{"ZeroStepScale", "scenes: [yard]\nplanner: {max_step_scale: [1, 0]}\n",
                 "field 'planner.max_step_scale[1]' = '0': must be > 0"},
        BadSweep{"StepAndStepScale",
                 "scenes: [yard]\nplanner: {max_step_m: [0.06], max_step_scale: [1.3]}\n",
                 "field 'planner.max_step_scale': give either max_step_m"},
        BadSweep{"NotANumber", "scenes: [yard]\nplanner: {alpha: [one]}\n",
                 "field 'planner.alpha[0]' = 'one': expected a number"},
        BadSweep{"UnknownKey", "scenes: [yard]\nrepeats: 3\n", "field 'repeats': unknown field"},
        BadSweep{"UnknownPlannerKey", "scenes: [yard]\nplanner: {alfa: [1]}\n",
                 "field 'planner.alfa': unknown field"},
        BadSweep{"UnknownVehicle", "scenes: [yard]\nvehicles: [ugv-small, ugv-huge]\n",
                 "field 'vehicles[1]' = 'ugv-huge': unknown vehicle"},
        BadSweep{"LeggedVehicleWithSim", "scenes: [yard]\nvehicles: [paper-robot]\n",
                 "field 'vehicles[0]' = 'paper-robot'"},
        BadSweep{"DuplicateAlpha", "scenes: [yard]\nplanner: {alpha: [1, 1.0]}\n",
                 "field 'planner.alpha[1]' = '1.0': duplicate of planner.alpha[0]"},
        BadSweep{"DuplicateScene", "scenes: [yard, step:0.05, yard]\n",
                 "field 'scenes[2]' = 'yard': duplicate of scenes[0]"},
        BadSweep{"BadHeuristic", "scenes: [yard]\nplanner: {heuristic: [euclid]}\n",
                 "field 'planner.heuristic[0]' = 'euclid'"},
        BadSweep{"BadPlanner", "scenes: [yard]\nplanner: {planner: [astar]}\n",
                 "field 'planner.planner[0]' = 'astar'"},
        BadSweep{"NegativeSeed", "scenes: [paper-s1]\nseeds: [-1]\n", "field 'seeds[0]' = '-1'"},
        BadSweep{"BadSim", "scenes: [yard]\nsim: maybe\n", "field 'sim' = 'maybe'"},
        BadSweep{"NestedList", "scenes: [[yard]]\n", "field 'scenes[0]'"},
        BadSweep{"EntryWithoutScene", "scenes: [{start_m: [1, 1, 0]}]\n",
                 "field 'scenes[0].scene': missing required field"},
        BadSweep{"EntryUnknownKey", "scenes: [{scene: yard, start: [1, 1, 0]}]\n",
                 "field 'scenes[0].start': unknown field"},
        BadSweep{"EntryBadPoint", "scenes: [{scene: yard, start_m: [1, 1]}]\n",
                 "field 'scenes[0].start_m'"},
        BadSweep{"BadConstraints", "scenes: [yard]\nplanner: {constraints: [soft, loose]}\n",
                 "field 'planner.constraints[1]' = 'loose': expected hard|soft|soft+hard"},
        BadSweep{"BadPenalty", "scenes: [yard]\nplanner: {penalty: [additive]}\n",
                 "field 'planner.penalty[0]' = 'additive'"},
        BadSweep{"SceneVehicleNotInTheSweep",
                 "scenes: [{scene: yard, vehicles: [ugv-large]}]\nvehicles: [ugv-small]\n",
                 "field 'scenes[0].vehicles[0]' = 'ugv-large': not one of the sweep's vehicles "
                 "(ugv-small)"},
        BadSweep{"SceneVehiclesWithoutSweepVehicles",
                 "scenes: [{scene: yard, vehicles: [ugv-large]}]\n",
                 "not one of the sweep's vehicles (it lists none)"},
        BadSweep{"BadCalibrate", "scenes: [yard]\ncalibrate: often\n",
                 "field 'calibrate' = 'often'"},
        BadSweep{"Syntax", "scenes: [yard\n", "YAML syntax error"}),
    [](const ::testing::TestParamInfo<BadSweep>& p) { return std::string(p.param.name); });

TEST_F(Sweep, SoftAndSoftHardOnAStepTooTallAreJudgedAgainstThePhysicalStep) {
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + kData + "soft-tiny.yaml -o " + out.string() + " --jobs 1 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_jsonl(out / "results.jsonl");
  // Two modes x two alphas for ugv-small; ugv-large does not drive this scene.
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["label"], "step:0.15 ugv-small soft alpha=0");
  EXPECT_EQ(rows[2]["label"], "step:0.15 ugv-small soft+hard alpha=0");
  std::vector<bool> reused;
  for (const auto& row : rows) {
    EXPECT_EQ(row["settings"]["vehicle"], "ugv-small");
    const double physical = row["settings"]["physical_max_step_m"].get<double>();
    EXPECT_GT(physical, 0.084);  // the file's limit is 95 % of it
    EXPECT_LT(physical, 0.11);
    EXPECT_EQ(row["settings"]["physical_max_step_m"], rows[0]["settings"]["physical_max_step_m"]);
    const auto record =
        nlohmann::json::parse(read(out / "cases" / (row["id"].get<std::string>() + ".json")));
    reused.push_back(record["timing"]["calibration_reused"].get<bool>());
    if (row["settings"]["constraints"] == "soft") {
      // Over the step at any alpha: there is no way around it.
      ASSERT_EQ(row["status"], "ok") << row.dump();
      EXPECT_EQ(row["plan"]["climbs_over_limit"], 1);
      EXPECT_EQ(row["climbs_over_physical"], 1);
      EXPECT_EQ(row["mission"]["climbs_failed"], 1) << row["mission"].dump();
      EXPECT_NE(row["mission"]["outcome"], "reached");
    } else {
      EXPECT_EQ(row["settings"]["constraints"], "soft+hard");
      EXPECT_EQ(row["status"], "no_path");
    }
  }
  EXPECT_EQ(reused, (std::vector<bool>{false, true, true, true}));
  // The summary has a row per mode and alpha, and the routes over the physical step.
  EXPECT_NE(r.out.find("constraints"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over phys."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("soft+hard"), std::string::npos) << r.out;
  const std::string csv = read(out / "results.csv");
  EXPECT_NE(csv.find(",constraints,penalty,physical_max_step_m,climbs_over_limit,"),
            std::string::npos);
  for (const char* plot :
       {"failed-climbs-vs-alpha.png", "reached-vs-alpha.png", "over-physical-vs-alpha.png"}) {
    EXPECT_TRUE(fs::exists(out / "plots" / plot)) << plot;
  }
}

TEST_F(Sweep, ConstraintsAndPenaltiesAreAxesWhoseIdsLeaveOldSweepsAlone) {
  const fs::path file = write("axes.yaml",
                              "scenes: [yard]\nvehicles: [ugv-small]\nsim: false\n"
                              "planner: {constraints: [hard, soft], penalty: [priority, "
                              "accumulated], alpha: [1]}\n");
  const Output r = run("sweep " + file.string() + " --list");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* label : {"yard ugv-small hard priority-penalty alpha=1",
                            "yard ugv-small hard accumulated-penalty alpha=1",
                            "yard ugv-small soft priority-penalty alpha=1",
                            "yard ugv-small soft accumulated-penalty alpha=1"}) {
    EXPECT_NE(r.out.find(label), std::string::npos) << label << "\n" << r.out;
  }
  // A sweep that does not name them keeps the ids it always had.
  const fs::path plain = write("plain.yaml",
                               "scenes: [yard]\nvehicles: [ugv-small]\nsim: false\n"
                               "planner: {alpha: [1]}\n");
  const fs::path hard = write("hard.yaml",
                              "scenes: [yard]\nvehicles: [ugv-small]\nsim: false\n"
                              "planner: {alpha: [1], constraints: [hard]}\n");
  const Output a = run("sweep " + plain.string() + " --list"),
               b = run("sweep " + hard.string() + " --list");
  // "     0 f25394c97b491ec9 yard ugv-small alpha=1": the first case's id.
  const auto id = [](const std::string& out) {
    std::istringstream in(out);
    std::string index, first;
    in >> index >> first;
    return first;
  };
  ASSERT_EQ(id(a.out).size(), 16u) << a.out;
  EXPECT_NE(id(a.out), id(b.out)) << "naming a mode is another case";
  // The plain sweep's id is what its inputs always hashed to (no constraints line).
  EXPECT_EQ(id(a.out), id(run("sweep " + plain.string() + " --list").out));
}

TEST_F(Sweep, AMeshFileNeedsAStartAndGoalInItsEntry) {
  // In the sweep's folder: a sweep reads only files there (or in an --allow-dir).
  fs::copy_file(std::string(GS_EXAMPLES_DIR) + "/meshes/crate.obj", dir_ / "crate.obj");
  const std::string mesh = "crate.obj";
  const fs::path bare = write("mesh.yaml", "scenes: [" + mesh + "]\nsim: false\n");
  const Output r = run("sweep " + bare.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("field 'scenes[0]'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a mesh file has no start and goal"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  // On top of the 1 m crate (the mesh's fitted map has no floor), and the same mesh again
  // with other endpoints: a different case, not a duplicate.
  const fs::path ok =
      write("mesh-ok.yaml", "scenes:\n  - {scene: " + mesh +
                                ", start_m: [0.2, 0.2, 1.05], goal_m: [0.8, 0.8, 1.05]}\n"
                                "  - {scene: " +
                                mesh +
                                ", start_m: [0.8, 0.2, 1.05], goal_m: [0.2, 0.8, 1.05]}\n"
                                "vehicles: [ugv-small]\nsim: false\n");
  const auto rows = sweep_rows(ok, dir_ / "ok");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    EXPECT_EQ(row["status"], "ok") << row.dump();
    EXPECT_NEAR(row["plan"]["path_length_m"].get<double>(), 0.85, 0.05) << row.dump();
  }
  EXPECT_EQ(rows[0]["inputs"]["start_m"], nlohmann::json::array({0.2, 0.2, 1.05}));
  EXPECT_NE(rows[0]["id"], rows[1]["id"]);
  EXPECT_NE(rows[0]["label"].get<std::string>().find("start=0.2,0.2,1.05"), std::string::npos);
}

TEST_F(Sweep, RefusesBadShardsAndIncompleteOrMixedMerges) {
  for (const char* bad : {"2/2", "1/0", "a/b", "3", "-1/2"}) {
    const fs::path out = dir_ / "never";
    const Output r = run("sweep " + kTiny + " -o " + out.string() + " --shard " + bad);
    EXPECT_EQ(r.code, 1) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find("--shard"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const fs::path half = dir_ / "half";
  ASSERT_EQ(run("sweep " + kTiny + " -o " + half.string() + " --shard 0/2 -q").code, 0);
  const Output partial = run("sweep merge " + half.string() + " -o " + (dir_ / "m").string());
  EXPECT_EQ(partial.code, 1) << partial.out;
  EXPECT_NE(partial.out.find("have no result"), std::string::npos) << partial.out;
  EXPECT_FALSE(fs::exists(dir_ / "m"));

  const fs::path other = dir_ / "other";
  ASSERT_EQ(run("sweep " + kData + "with-errors.yaml -o " + other.string() + " -q").code, 0);
  const Output mixed =
      run("sweep merge " + half.string() + " " + other.string() + " -o " + (dir_ / "m").string());
  EXPECT_EQ(mixed.code, 1) << mixed.out;
  EXPECT_NE(mixed.out.find("merge only shards of one sweep"), std::string::npos) << mixed.out;

  const Output none =
      run("sweep merge " + (dir_ / "nothing").string() + " -o " + (dir_ / "m").string());
  EXPECT_EQ(none.code, 1) << none.out;
  EXPECT_NE(none.out.find("sweep.json"), std::string::npos) << none.out;
}

}  // namespace

namespace {

TEST_F(Sweep, StepScaleMultipliesEachVehiclesOwnLimit) {
  const fs::path file = write("scale.yaml",
                              "scenes: [step:0.05]\nvehicles: [ugv-small, ugv-large]\n"
                              "planner: {max_step_scale: [0.5, 1]}\nsim: false\n");
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + file.string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_jsonl(out / "results.jsonl");
  ASSERT_EQ(rows.size(), 4u);
  // ugv-small's file says 0.084 m, ugv-large's 0.158 m.
  const double expected[] = {0.042, 0.084, 0.079, 0.158};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(rows[i]["settings"]["max_step_m"].get<double>(), expected[i], 1e-12) << i;
    EXPECT_EQ(rows[i]["inputs"]["max_step_m"], nullptr);
  }
  EXPECT_EQ(rows[0]["label"], "step:0.05 ugv-small max_step=x0.5");
  EXPECT_EQ(rows[0]["inputs"]["max_step_scale"], 0.5);
  // Half of ugv-small's limit is under the 5 cm step: no path; the others climb it.
  EXPECT_EQ(rows[0]["status"], "no_path");
  EXPECT_EQ(rows[1]["status"], "ok");
  // The summary groups by the factor, not by four different heights.
  EXPECT_NE(r.out.find("x0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("F times each vehicle's own limit"), std::string::npos) << r.out;
}

TEST_F(Sweep, TheBuiltInSoftStudiesListTheirCases) {
  const Output soft = run("sweep penalty-soft --list");
  ASSERT_EQ(soft.code, 0) << soft.out;
  // (2 layouts x 5 seeds x 2 scales, one vehicle each, + yard and 5 steps x 2 vehicles)
  // x 2 modes x 11 alphas.
  EXPECT_NE(soft.out.find("704 of 704 cases in sweep penalty-soft"), std::string::npos);
  for (const char* label :
       {"paper-s2:large seed=5 ugv-large soft alpha=0.05", "yard ugv-small soft+hard alpha=50",
        "stairs:0.15 ugv-large soft alpha=1"}) {
    EXPECT_NE(soft.out.find(label), std::string::npos) << label;
  }
  // Each layout scale is driven by its own vehicle only.
  EXPECT_EQ(soft.out.find("paper-s2:large seed=1 ugv-small"), std::string::npos);
  EXPECT_EQ(soft.out.find("paper-s1:small seed=1 ugv-large"), std::string::npos);
  const Output alpha = run("sweep paper-alpha --list");
  ASSERT_EQ(alpha.code, 0) << alpha.out;
  EXPECT_NE(alpha.out.find("480 of 480 cases in sweep paper-alpha"), std::string::npos);
  EXPECT_NE(alpha.out.find("paper-s2 seed=12 octree soft alpha=50 manhattan paper"),
            std::string::npos)
      << alpha.out.substr(0, 400);
}

TEST_F(Sweep, TheBuiltInPenaltyStudyListsItsCasesWithoutRunning) {
  const Output r = run("sweep penalty-study --list");
  ASSERT_EQ(r.code, 0) << r.out;
  // 3 scenes (two of them with 2 seeds) x 2 vehicles x 3 step factors x 6 alphas.
  EXPECT_NE(r.out.find("180 of 180 cases in sweep penalty-study"), std::string::npos) << r.out;
  for (const char* label : {"yard ugv-small alpha=0 max_step=x0.7",
                            "paper-s2:small seed=2 ugv-large alpha=10 max_step=x1.3"}) {
    EXPECT_NE(r.out.find(label), std::string::npos) << label;
  }
  // --list honours --shard: the shards' lists add up to the whole.
  std::size_t total = 0;
  for (int k = 0; k < 3; ++k) {
    const Output s = run("sweep penalty-study --list --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(s.code, 0) << s.out;
    total += std::count(s.out.begin(), s.out.end(), '\n') - 1;
  }
  EXPECT_EQ(total, 180u);
  const Output bad = run("sweep penalty-stdy -o " + (dir_ / "out").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(
      bad.out.find("not a built-in sweep (penalty-study, held-out, penalty-soft, paper-alpha)"),
      std::string::npos)
      << bad.out;
}

TEST_F(Sweep, ReplaysRenderTheWorstCasesDrivenAgain) {
  // ugv-small physically climbs about 0.09 m: with a 0.15 m limit it plans over the 0.12 m
  // step and stalls at its face, while the 5 cm step goes fine.
  const fs::path file = write("replays.yaml",
                              "scenes: [step:0.05, step:0.12]\nvehicles: [ugv-small]\n"
                              "planner: {max_step_m: [0.15]}\n");
  const fs::path out = dir_ / "out";
  const Output r = run("sweep " + file.string() + " -o " + out.string() +
                       " -q --replays worst:1 --replay-size 160x90");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_jsonl(out / "results.jsonl");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["mission"]["outcome"], "reached");
  ASSERT_NE(rows[1]["mission"]["outcome"], "reached") << rows[1].dump();
  const std::string worst = rows[1]["id"];
  EXPECT_TRUE(has_line_words(r.out, {"replays", "1/1", worst, "step:0.12"})) << r.out;
  EXPECT_EQ(r.out.find("drove differently"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(out / "replays" / (worst + ".mp4")), 1000u);
  EXPECT_TRUE(fs::exists(out / "replays" / (worst + ".replay.jsonl")));
  EXPECT_FALSE(fs::exists(out / "replays" / (rows[0]["id"].get<std::string>() + ".mp4")));
}

TEST_F(Sweep, RefusesBadReplaysBeforeAnyCaseRuns) {
  const fs::path out = dir_ / "never";
  for (const char* bad : {"worst:0", "worst:101", "best:3", "worst:", "3"}) {
    const Output r =
        run("sweep " + kData + "sim-tiny.yaml -o " + out.string() + " --replays " + bad);
    EXPECT_EQ(r.code, 1) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find("--replays = '" + std::string(bad) + "'"), std::string::npos) << r.out;
  }
  const Output plan_only = run("sweep " + kTiny + " -o " + out.string() + " --replays worst:1");
  EXPECT_EQ(plan_only.code, 1);
  EXPECT_NE(plan_only.out.find("does not simulate"), std::string::npos) << plan_only.out;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
