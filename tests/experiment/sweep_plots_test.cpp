// The sweep's plots from synthetic case records: which files, PNGs of the right size,
// byte-identical reruns, plan-only and error cases, and the best and worst alpha.

#include "sweep_plots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_util.hpp"

namespace groundstar::experiment::sweep_detail {
namespace {

namespace fs = std::filesystem;
using SweepPlots = ::groundstar::testing::TempDirTest;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Width and height from a PNG's IHDR chunk; (0, 0) if it is not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& png) {
  if (png.size() < 24 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 ||
      png.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | std::uint8_t(png[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

struct Spec {
  std::string scene = "yard", vehicle = "ugv-small";
  double alpha = 0.0, step_m = 0.084;
  std::string status = "ok";        // "ok", "no_path", "error"
  const char* outcome = "reached";  // nullptr: no mission (plan only, or no path)
  double time_s = 30.0;
  int climbed = 2, failed = 0;
  bool sim = true;
  bool settings = true;  // false: failed to load
  bool path_field = true;
  const char* constraints = nullptr;  // settings.constraints; null: a record before them
  std::optional<int> over_physical;   // climbs_over_physical (calibrate sweeps)
  int drops_tipped = 0;
};

// A record shaped as run_case writes it.
Json record(const Spec& s) {
  Json r;
  r["format"] = kCaseFormat;
  r["version"] = kCaseVersion;
  r["inputs"] = {{"scene", s.scene}, {"vehicle", s.vehicle}, {"sim", s.sim}, {"alpha", nullptr}};
  r["status"] = s.status;
  r["error"] = s.status == "error" ? Json("boom") : Json();
  r["settings"] = nullptr;
  r["plan"] = nullptr;
  r["mission"] = nullptr;
  if (s.settings) {
    r["settings"] = {{"vehicle", s.vehicle}, {"alpha", s.alpha}, {"max_step_m", s.step_m}};
    if (s.constraints) r["settings"]["constraints"] = s.constraints;
  }
  if (s.settings && s.status != "error") {
    const bool ok = s.status == "ok";
    Json plan = {{"status", s.status}, {"path_length_m", ok ? Json(20.0 + s.alpha) : Json()}};
    if (s.path_field) {
      // Up a 0.05 m step half way; higher alphas keep lower, as the penalty asks.
      const double h = 0.05 / (1.0 + s.alpha);
      plan["path"] =
          ok ? Json::array(
                   {{0.5, 0.5, 0.0}, {10.0, 0.5, 0.0}, {10.0, 0.5, h}, {20.0 + s.alpha, 0.5, h}})
             : Json();
    }
    if (s.over_physical) r["climbs_over_physical"] = *s.over_physical;
    r["plan"] = plan;
    if (ok && s.sim && s.outcome) {
      r["mission"] = {{"outcome", s.outcome},          {"sim_time_s", s.time_s},
                      {"climbs_climbed", s.climbed},   {"climbs_failed", s.failed},
                      {"climbs_bypassed", 0},          {"climbs_not_reached", 0},
                      {"drops_tipped", s.drops_tipped}};
    }
  }
  return r;
}

// The cases with index entries that outlive them.
struct Cases {
  std::vector<IndexEntry> entries;
  std::vector<CollectedCase> collected;
  explicit Cases(const std::vector<Spec>& specs) {
    entries.resize(specs.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
      entries[i].index = i;
      entries[i].id = std::to_string(i);
      collected.push_back({&entries[i], record(specs[i])});
    }
  }
};

std::vector<Spec> mixed_sweep() {
  std::vector<Spec> v;
  for (const double alpha : {0.0, 1.0}) {
    Spec s;
    s.alpha = alpha;
    s.time_s = 30.0 + alpha;
    v.push_back(s);  // ugv-small reaches
    Spec big = s;
    big.vehicle = "ugv-big";
    big.step_m = 0.15;
    if (alpha == 1.0) {  // a failed mission: tipped on its climb
      big.outcome = "tipped";
      big.climbed = 0;
      big.failed = 1;
    }
    v.push_back(big);
    Spec other = s;
    other.scene = "scenes/my yard.yaml";
    v.push_back(other);
  }
  Spec no_path;
  no_path.alpha = 1.0;
  no_path.status = "no_path";
  no_path.outcome = nullptr;
  v.push_back(no_path);
  Spec error;
  error.status = "error";
  error.settings = false;
  v.push_back(error);
  Spec sim_error;  // failed in the simulator: settings known, counted as a failure
  sim_error.status = "error";
  sim_error.alpha = 0.0;
  v.push_back(sim_error);
  return v;
}

std::vector<std::string> names(const std::vector<fs::path>& files) {
  std::vector<std::string> n;
  for (const fs::path& f : files) n.push_back(f.filename().string());
  return n;
}

TEST_F(SweepPlots, WritesEveryPlotAsAPngOfTheChartSize) {
  const Cases cases(mixed_sweep());
  const std::vector<fs::path> files = write_sweep_plots(dir_, cases.collected);
  EXPECT_EQ(names(files),
            (std::vector<std::string>{"failed-climbs-vs-alpha.png", "length-vs-alpha.png",
                                      "profile-scenes_my_yard.yaml.png", "profile-yard.png",
                                      "reached-vs-alpha.png", "step-vs-success.png",
                                      "success-vs-alpha.png"}));
  for (const fs::path& f : files) {
    EXPECT_EQ(f.parent_path(), dir_ / "plots");
    ASSERT_TRUE(fs::is_regular_file(f)) << f;
    EXPECT_EQ(png_size(read(f)), (std::pair<std::uint32_t, std::uint32_t>{1000, 600})) << f;
  }
  // No temporary files left beside them.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_ / "plots")) ++entries;
  EXPECT_EQ(entries, files.size());
}

TEST_F(SweepPlots, RerunningGivesByteIdenticalFiles) {
  const Cases cases(mixed_sweep());
  const std::vector<fs::path> a = write_sweep_plots(dir_ / "a", cases.collected);
  const std::vector<fs::path> b = write_sweep_plots(dir_ / "b", cases.collected);
  ASSERT_EQ(names(a), names(b));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(read(a[i]), read(b[i])) << a[i];
  // Over the first run's files, too: the same bytes again.
  const std::string before = read(a[0]);
  write_sweep_plots(dir_ / "a", cases.collected);
  EXPECT_EQ(read(a[0]), before);
}

TEST_F(SweepPlots, DifferentResultsGiveDifferentPlots) {
  std::vector<Spec> specs = mixed_sweep();
  const Cases base(specs);
  specs[0].outcome = "stuck";
  const Cases changed(specs);
  const auto a = write_sweep_plots(dir_ / "a", base.collected);
  const auto b = write_sweep_plots(dir_ / "b", changed.collected);
  ASSERT_EQ(names(a), names(b));
  EXPECT_NE(read(dir_ / "a/plots/success-vs-alpha.png"),
            read(dir_ / "b/plots/success-vs-alpha.png"));
  EXPECT_NE(read(dir_ / "a/plots/step-vs-success.png"), read(dir_ / "b/plots/step-vs-success.png"));
}

TEST_F(SweepPlots, PlanOnlySweepsHaveNoStepPlot) {
  std::vector<Spec> specs;
  for (const double alpha : {0.0, 0.5, 2.0}) {
    Spec s;
    s.sim = false;
    s.outcome = nullptr;
    s.alpha = alpha;
    if (alpha == 2.0) s.status = "no_path";
    specs.push_back(s);
  }
  const Cases cases(specs);
  EXPECT_EQ(names(write_sweep_plots(dir_, cases.collected)),
            (std::vector<std::string>{"length-vs-alpha.png", "profile-yard.png",
                                      "success-vs-alpha.png"}));
}

TEST_F(SweepPlots, RecordsWithoutPathsOrSettingsAreHandled) {
  // Older records have no plan.path: the profile is still written, with no line.
  std::vector<Spec> specs = mixed_sweep();
  for (Spec& s : specs) s.path_field = false;
  const Cases old(specs);
  EXPECT_EQ(write_sweep_plots(dir_ / "old", old.collected).size(), 7u);
  // Only load errors: nothing to plot, nothing written.
  Spec error;
  error.status = "error";
  error.settings = false;
  const Cases errors({error, error});
  EXPECT_TRUE(write_sweep_plots(dir_ / "errors", errors.collected).empty());
  EXPECT_FALSE(fs::exists(dir_ / "errors" / "plots"));
  EXPECT_TRUE(write_sweep_plots(dir_ / "none", {}).empty());
}

// A soft and a soft+hard series per vehicle; the routes over the physical step get a plot.
TEST_F(SweepPlots, ConstraintModesAreSeriesAndTheirFailuresArePlotted) {
  std::vector<Spec> specs;
  for (const char* mode : {"soft", "soft+hard"}) {
    for (const double alpha : {0.0, 10.0}) {
      Spec s;
      s.constraints = mode;
      s.alpha = alpha;
      // Soft at alpha 0 climbs a box too tall and fails on it; soft+hard never does.
      const bool fails = std::string(mode) == "soft" && alpha == 0.0;
      s.over_physical = fails ? 1 : 0;
      s.outcome = fails ? "stuck" : "reached";
      s.failed = fails ? 1 : 0;
      specs.push_back(s);
    }
  }
  const Cases cases(specs);
  const auto files = names(write_sweep_plots(dir_ / "a", cases.collected));
  EXPECT_NE(std::find(files.begin(), files.end(), "over-physical-vs-alpha.png"), files.end());
  EXPECT_NE(std::find(files.begin(), files.end(), "failed-climbs-vs-alpha.png"), files.end());
  // The failure moves from soft to soft+hard: another picture.
  specs[0].constraints = "soft+hard";
  specs[2].constraints = "soft";
  const Cases swapped(specs);
  write_sweep_plots(dir_ / "b", swapped.collected);
  for (const char* plot :
       {"failed-climbs-vs-alpha.png", "over-physical-vs-alpha.png", "reached-vs-alpha.png"}) {
    EXPECT_NE(read(dir_ / "a" / "plots" / plot), read(dir_ / "b" / "plots" / plot)) << plot;
  }
  // A tipped drop is a failure too.
  std::vector<Spec> drops = specs;
  drops[1].drops_tipped = 1;
  const Cases tipped(drops);
  write_sweep_plots(dir_ / "c", tipped.collected);
  EXPECT_NE(read(dir_ / "b" / "plots" / "failed-climbs-vs-alpha.png"),
            read(dir_ / "c" / "plots" / "failed-climbs-vs-alpha.png"));
}

TEST(BestAndWorstAlpha, HighestAndLowestSuccessRate) {
  const std::vector<AlphaScore> s = {
      {0.0, 4, 1, 30.0}, {0.5, 4, 4, 40.0}, {1.0, 2, 1, 20.0}, {10.0, 4, 0, std::nullopt}};
  const auto r = best_and_worst_alpha(s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 1u);   // 100 %
  EXPECT_EQ(r->second, 3u);  // 0 %
}

TEST(BestAndWorstAlpha, TiesGoByMissionTimeThenAlpha) {
  // Equal rates (2/4 == 1/2): the faster is best, the slower worst.
  const std::vector<AlphaScore> s = {{0.0, 4, 2, 35.0}, {1.0, 2, 1, 30.0}, {2.0, 4, 2, 40.0}};
  auto r = best_and_worst_alpha(s);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 1u);
  EXPECT_EQ(r->second, 2u);
  // Equal times too: the lower alpha is best, the higher worst.
  const std::vector<AlphaScore> t = {{5.0, 2, 1, 30.0}, {0.5, 2, 1, 30.0}, {2.0, 2, 1, 30.0}};
  r = best_and_worst_alpha(t);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 1u);
  EXPECT_EQ(r->second, 0u);
  // No reached mission counts as the slowest (plan-only sweeps: alpha decides).
  const std::vector<AlphaScore> u = {{0.0, 2, 0, std::nullopt}, {1.0, 2, 0, 50.0}};
  r = best_and_worst_alpha(u);
  EXPECT_EQ(r->first, 1u);
  EXPECT_EQ(r->second, 0u);
  const std::vector<AlphaScore> plan_only = {{0.0, 3, 3, std::nullopt}, {2.0, 3, 3, std::nullopt}};
  r = best_and_worst_alpha(plan_only);
  EXPECT_EQ(r->first, 0u);
  EXPECT_EQ(r->second, 1u);
}

TEST(BestAndWorstAlpha, OneAlphaIsBothAndNoneIsNothing) {
  const auto r = best_and_worst_alpha({{2.0, 3, 1, 10.0}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 0u);
  EXPECT_EQ(r->second, 0u);
  EXPECT_FALSE(best_and_worst_alpha({}));
}

TEST(SanitizeFileName, KeepsSafeCharactersOnly) {
  EXPECT_EQ(sanitize_file_name("yard"), "yard");
  EXPECT_EQ(sanitize_file_name("paper-s1_2.yaml"), "paper-s1_2.yaml");
  EXPECT_EQ(sanitize_file_name("scenes/my yard"), "scenes_my_yard");
  EXPECT_EQ(sanitize_file_name("a\xc3\xa9"), "a__");
  EXPECT_EQ(sanitize_file_name(""), "_");
}

}  // namespace
}  // namespace groundstar::experiment::sweep_detail
