// groundstar render figure|replay|profile end to end: outputs appear, bad inputs are one-line
// errors with exit code 1.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "groundstar/render/image.hpp"
#include "groundstar/render/renderer.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/sim/replay.hpp"
#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace groundstar {
namespace {

using testing::run_cli;

class RenderCli : public testing::TempDirTest {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A replay of `n` frames in the built-in step scene.
  std::string write_replay(int n, int version = 1) const {
    sim::ReplayHeader h;
    h.rate_hz = 30;
    h.scene = "builtin:step";
    h.vehicle = "ugv-small";
    sim::ReplayBody chassis;
    chassis.name = "chassis";
    chassis.half_extents_m = {0.3, 0.225, 0.15};
    h.bodies = {chassis};
    h.path = {{0.75, 1, 0}, {2, 1, 0}, {2, 1, 0.1}, {4.5, 1, 0.1}};
    h.climbs = {{1.25, 0.1}};
    std::stringstream io;
    sim::ReplayWriter w(io, h);
    for (int i = 0; i < n; ++i) {
      sim::ReplayFrame f;
      f.time_s = i / 30.0;
      f.speed_m_s = 0.5;
      f.poses = {{Vec3(0.75 + 0.02 * i, 1, 0.3), Eigen::Quaterniond::Identity()}};
      w.write(f);
    }
    w.finish({"reached", "test"});
    std::string text = io.str();
    if (version != 1) {
      const auto pos = text.find("\"version\":1");
      text.replace(pos, 11, "\"version\":" + std::to_string(version));
    }
    return write("replay.jsonl", text).string();
  }

  static std::string read(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static bool is_png(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    return in && std::string(sig + 1, 3) == "PNG";
  }
};

int probe_frames(const std::string& file) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      file + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[64] = {};
  const bool ok = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  return ok ? std::atoi(buf) : -1;
}

TEST_F(RenderCli, FigureWritesAPng) {
  const auto r = run_cli("render figure step --size 160x120 --camera side -o " + path("f.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(is_png(path("f.png")));
}

TEST_F(RenderCli, FigureAndProfileOfAPlan) {
  const auto plan = run_cli("plan step:0.06 --json " + path("p.json"));
  ASSERT_EQ(plan.code, 0) << plan.out;
  const auto fig =
      run_cli("render figure step:0.06 --plan " + path("p.json") +
              " --show mesh,octree,path,grid --camera top --size 160x120 -o " + path("fig.png"));
  ASSERT_EQ(fig.code, 0) << fig.out;
  EXPECT_NE(fig.out.find("free leaves"), std::string::npos) << fig.out;
  EXPECT_TRUE(is_png(path("fig.png")));
  // Decoded, from the top: the path's colours as lit (ground red, climb orange) are there,
  // and only because of the path: without its layer, none.
  const auto shade_of = [](render::Rgb c, render::Rgb k) {
    const double s = double(std::max({c.r, c.g, c.b})) / std::max({k.r, k.g, k.b});
    if (s < 0.6 || s > 1.05) return false;
    return std::abs(c.r - s * k.r) <= 3 && std::abs(c.g - s * k.g) <= 3 &&
           std::abs(c.b - s * k.b) <= 3;
  };
  const auto count = [&](const std::string& file, render::Rgb k) {
    const render::Image img = render::decode_png(read(file));
    EXPECT_EQ(img.width(), 160);
    EXPECT_EQ(img.height(), 120);
    int n = 0;
    for (int y = 0; y < img.height(); ++y) {
      for (int x = 0; x < img.width(); ++x) n += shade_of(img.at(x, y), k);
    }
    return n;
  };
  for (const char* show : {"mesh,path", "mesh"}) {
    const auto f = run_cli("render figure step:0.06 --plan " + path("p.json") + " --show " + show +
                           " --camera top --size 160x120 -o " + path("top.png"));
    ASSERT_EQ(f.code, 0) << f.out;
    const bool with_path = std::string(show) == "mesh,path";
    for (const render::Rgb k : {render::kPathGround, render::kPathClimb}) {
      if (with_path) {
        EXPECT_GE(count(path("top.png"), k), 10) << show;
      } else {
        EXPECT_EQ(count(path("top.png"), k), 0) << show;
      }
    }
  }
  const auto prof =
      run_cli("render profile " + path("p.json") + " --vehicle ugv-small -o " + path("prof.png"));
  ASSERT_EQ(prof.code, 0) << prof.out;
  EXPECT_TRUE(is_png(path("prof.png")));
}

TEST_F(RenderCli, ReplayToVideoHasEveryFrame) {
  if (!render::program_available("ffmpeg") || !render::program_available("ffprobe")) {
    GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  }
  const std::string replay = write_replay(9);
  const auto r = run_cli("render replay " + replay + " --size 160x120 -o " + path("v.mp4"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(probe_frames(path("v.mp4")), 9);
  // At twice the rate: interpolated frames in between.
  const auto r2 = run_cli("render replay " + replay +
                          " --camera orbit --fps 60 --size 160x120 -o " + path("v.webm"));
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_EQ(probe_frames(path("v.webm")), 17);
}

TEST_F(RenderCli, ReplayToADirectoryWritesAPngSequence) {
  const std::string replay = write_replay(4);
  const auto r = run_cli("render replay " + replay + " --camera top --size 160x120 -o " +
                         path("frames") + "/");
  ASSERT_EQ(r.code, 0) << r.out;
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame_%06d.png", i);
    EXPECT_TRUE(is_png(path(name))) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(path("frames/frame_000004.png")));
}

TEST_F(RenderCli, BadInputsAreOneLineErrors) {
  const std::string replay = write_replay(3);
  const struct {
    std::string args, needle;
  } cases[] = {
      {"render replay " + path("missing.jsonl") + " -o " + path("v.mp4"), "no such file"},
      {"render replay " + replay + " --size 161x120 -o " + path("v.mp4"), "even"},
      {"render replay " + replay + " --size 0x120 -o " + path("v.mp4"), "> 0"},
      {"render replay " + replay + " --size 100000x100 -o " + path("v.mp4"), "at most 8192"},
      {"render replay " + replay + " --size 9000x100 -o " + path("v.mp4"), "at most 8192"},
      {"render replay " + replay + " --size big -o " + path("v.mp4"), "WIDTHxHEIGHT"},
      {"render replay " + replay + " -o " + path("v.avi"), "FILE.mp4"},
      {"render replay " + replay + " --camera side -o " + path("v.mp4"), "chase"},
      {"render figure step --camera chase -o " + path("f.png"), "iso, top or side"},
      {"render figure step --show mesh,cats -o " + path("f.png"), "cats"},
      {"render figure step --plan " + path("missing.json") + " -o " + path("f.png"),
       "missing.json"},
      {"render profile " + path("missing.json") + " -o " + path("p.png"), "missing.json"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(path("v.mp4")));
}

TEST_F(RenderCli, WrongReplayVersionIsAnError) {
  const std::string replay = write_replay(3, 2);
  const auto r = run_cli("render replay " + replay + " -o " + path("v.mp4"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("version"), std::string::npos) << r.out;
}

TEST_F(RenderCli, MissingFfmpegIsAClearError) {
  const std::string replay = write_replay(3);
  // No ffmpeg on an empty PATH; the binary itself is run by its full path.
  const std::string cmd = "PATH=" + path("empty") + " " + std::string(GS_CLI_PATH) +
                          " render replay " + replay + " --size 160x120 -o " + path("v.mp4") +
                          " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_NE(out.find("'ffmpeg' not found"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(path("v.mp4")));
}

}  // namespace
}  // namespace groundstar
