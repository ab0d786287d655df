#include "groundstar/sim/replay.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "groundstar/common/error.hpp"
#include "support/test_util.hpp"

namespace groundstar::sim {
namespace {

using ::groundstar::testing::FailsWith;

ReplayHeader header() {
  ReplayHeader h;
  h.rate_hz = 30;
  h.scene = "builtin:yard";
  h.vehicle = "ugv-small";
  ReplayBody box;
  box.name = "chassis";
  box.half_extents_m = {0.3, 0.2, 0.1};
  ReplayBody wheel;
  wheel.name = "wheel_0";
  wheel.shape = ReplayBody::Shape::kCylinder;
  wheel.radius_m = 0.15;
  wheel.width_m = 0.08;
  h.bodies = {box, wheel};
  h.path = {{0, 0, 0}, {1, 0, 0}};
  h.climbs = {{0.5, 0.1}};
  return h;
}

TEST(Replay, RoundTripsHeaderFramesAndEnd) {
  std::stringstream io;
  ReplayWriter w(io, header());
  ReplayFrame f;
  f.time_s = 0.5;
  f.speed_m_s = 0.25;
  f.climb = 0;
  Pose p;
  p.position_m = {1.5, 2.25, 0.125};
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  f.poses = {p, p};
  w.write(f);
  w.finish({"reached", "within 0.3 m of the goal"});

  ReplayReader r(io, "mem");
  EXPECT_EQ(r.header().scene, "builtin:yard");
  ASSERT_EQ(r.header().bodies.size(), 2u);
  EXPECT_EQ(r.header().bodies[1].shape, ReplayBody::Shape::kCylinder);
  EXPECT_DOUBLE_EQ(r.header().bodies[1].radius_m, 0.15);
  ASSERT_EQ(r.header().climbs.size(), 1u);
  ReplayFrame g;
  ASSERT_TRUE(r.next(g));
  EXPECT_DOUBLE_EQ(g.time_s, 0.5);
  EXPECT_EQ(g.climb, 0);
  EXPECT_TRUE(g.poses[0].position_m.isApprox(p.position_m, 1e-6));
  EXPECT_TRUE(g.poses[0].orientation.isApprox(p.orientation, 1e-6));
  EXPECT_FALSE(r.next(g));
  ASSERT_TRUE(r.end().has_value());
  EXPECT_EQ(r.end()->outcome, "reached");
}

// A generated scene's source ("builtin:paper-s2") names no seed: the header carries it, so a
// renderer can load the world the vehicle drove in. Older replays have none.
TEST(Replay, TheSceneSeedRoundTripsAndIsOptional) {
  for (const std::optional<std::uint64_t> seed :
       {std::optional<std::uint64_t>(), std::optional<std::uint64_t>(12345678901234567890ull)}) {
    ReplayHeader h = header();
    h.seed = seed;
    std::stringstream io;
    ReplayWriter w(io, h);
    w.finish({"reached", ""});
    EXPECT_EQ(io.str().find("\"seed\"") != std::string::npos, seed.has_value()) << io.str();
    ReplayReader r(io, "mem");
    EXPECT_EQ(r.header().seed, seed);
  }
}

TEST(Replay, BadFilesAreClearErrors) {
  auto read_all = [](const std::string& text) {
    std::istringstream in(text);
    ReplayReader r(in, "bad.jsonl");
    ReplayFrame f;
    while (r.next(f)) {
    }
  };
  EXPECT_TRUE(FailsWith([&] { read_all(""); }, {"bad.jsonl: line 1: empty file"}));
  EXPECT_TRUE(FailsWith([&] { read_all("{\"format\":\"groundstar.plan\",\"version\":1}\n"); },
                        {"not a replay file"}));
  EXPECT_TRUE(FailsWith([&] { read_all("{\"format\":\"groundstar.replay\",\"version\":2}\n"); },
                        {"field 'version' = 2: this build reads version 1"}));
  std::stringstream good;
  ReplayWriter(good, header());
  EXPECT_TRUE(FailsWith([&] { read_all(good.str() + "{\"t\":0,\"poses\":[[0,0,0,1,0,0,0]]}\n"); },
                        {"line 2: frame has 1 poses for 2 bodies"}));
  EXPECT_TRUE(FailsWith([&] { read_all(good.str() + "{\"t\":0,\"poses\":[[0,0,0,1,0"); },
                        {"line 2: not valid JSON (truncated file?): parse error at column 27"}));
  // A pose far from the planned path is a corrupt file: it would draw every later frame blank.
  std::stringstream path_header;
  ReplayHeader with_path = header();
  with_path.path = {Vec3(0, 0, 0), Vec3(10, 0, 0)};
  ReplayWriter(path_header, with_path);
  EXPECT_TRUE(FailsWith(
      [&] {
        read_all(path_header.str() + "{\"t\":0,\"poses\":[[1e300,0,0,1,0,0,0],[0,0,0,1,0,0,0]]}\n");
      },
      {"line 2: pose 0", "over 1000 m from the planned path"}));
}

}  // namespace
}  // namespace groundstar::sim
