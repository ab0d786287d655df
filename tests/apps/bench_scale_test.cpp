// `groundstar bench scale`: one terrain at growing sizes, one JSON row per size.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;

using Output = ::groundstar::testing::CliOutput;
using ::groundstar::testing::line_words;
constexpr auto& run = ::groundstar::testing::run_cli;

using BenchScale = ::groundstar::testing::TempDirTest;

TEST_F(BenchScale, GrowsWithTheSideAndWritesOneRowPerSize) {
  const fs::path json = dir_ / "scale.json";
  const Output r = run("bench scale --sizes 32,64 --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("growth"), std::string::npos) << r.out;
  // Both sizes start a row of the table, which says each planned.
  for (const char* side : {"32", "64"}) {
    const auto row = line_words(r.out, {side});
    ASSERT_FALSE(row.empty()) << side << "\n" << r.out;
    EXPECT_NE(std::find(row.begin(), row.end(), "ok"), row.end()) << side << "\n" << r.out;
  }
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["size_cells"], 32);
  EXPECT_EQ(j[1]["size_cells"], 64);
  for (const auto& row : j) {
    EXPECT_EQ(row["status"], "ok") << row.dump();
    for (const char* key : {"voxelize_ms", "octree_ms", "column_runs", "map_bytes", "leaves",
                            "internal_nodes", "search_ms", "expanded", "path_length_m",
                            "rss_after_build_bytes", "peak_rss_bytes", "dense_bytes"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
    EXPECT_GT(row["path_length_m"].get<double>(), 0.0);
  }
  EXPECT_GT(j[1]["leaves"].get<std::size_t>(), j[0]["leaves"].get<std::size_t>());
  EXPECT_GT(j[1]["column_runs"].get<std::size_t>(), j[0]["column_runs"].get<std::size_t>());
  EXPECT_GT(j[1]["dense_bytes"].get<double>(), j[0]["dense_bytes"].get<double>());
}

TEST_F(BenchScale, RefusesASizeThatIsNotAPowerOfTwo) {
  for (const char* bad : {"100", "8", "16384", "64,abc", "-32"}) {
    const Output r = run(std::string("bench scale --sizes ") + bad);
    EXPECT_EQ(r.code, 1) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find("--sizes"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
  }
  const Output r = run("bench scale --sizes 100");
  EXPECT_NE(r.out.find("100"), std::string::npos) << r.out;
  // No table: its header names the side.
  const auto out_words = ::groundstar::testing::words(r.out);
  EXPECT_EQ(std::find(out_words.begin(), out_words.end(), "side"), out_words.end())
      << "ran anyway:\n"
      << r.out;
}

TEST_F(BenchScale, LevelsSetsOneLevelBesideCoarseToFine) {
  const fs::path json = dir_ / "levels.json";
  const Output r =
      run("bench scale --levels --scenes paper-s1,terrain-1km --resolutions 1,0.5 "
          "--vehicle ugv-large --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.size(), 8u);  // 2 scenes x 2 resolutions x 2 planners
  for (std::size_t i = 0; i < j.size(); i += 2) {
    const auto &one = j[i], &two = j[i + 1];
    EXPECT_EQ(one["planner"], "octree");
    EXPECT_EQ(two["planner"], "hierarchical");
    EXPECT_EQ(one["scene"], two["scene"]);
    EXPECT_EQ(one["resolution_m"], two["resolution_m"]);
    for (const auto& row : {one, two}) {
      EXPECT_EQ(row["status"], "ok") << row.dump();
      for (const char* key : {"wall_s", "peak_rss_bytes", "path_length_m", "search_ms"}) {
        EXPECT_TRUE(row.contains(key)) << key << " " << row.dump();
      }
    }
    EXPECT_GT(two["windows"].get<int>(), 0);
    // The same route within a few per cent (the hierarchy's is at most a little longer).
    EXPECT_LT(two["path_length_m"].get<double>(), 1.05 * one["path_length_m"].get<double>())
        << two.dump();
  }
  const Output bad = run("bench scale --levels --resolutions 0.1,x");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("--resolutions = '0.1,x': 'x' is not a cell size"), std::string::npos)
      << bad.out;
}

}  // namespace
