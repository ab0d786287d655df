// The renderer against a known scene and camera: pixels where things project, determinism,
// video frame counts (ffprobe), the profile plot and bad inputs.

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/render/profile.hpp"
#include "groundstar/render/renderer.hpp"
#include "groundstar/render/replay_player.hpp"
#include "groundstar/render/replay_render.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "support/test_util.hpp"

namespace groundstar::render {
namespace {

using ::groundstar::testing::FailsWith;
constexpr int kW = 160, kH = 120;

// A 10 m x 10 m floor, a 2 m box in the middle, a ground path along x = 2 and a path over
// the box, start and goal at the ends.
SceneDesc known_scene() {
  SceneDesc s;
  s.floor_z = 0.0;
  s.floor_area.extend(Vec3(0, 0, 0));
  s.floor_area.extend(Vec3(10, 10, 0));
  // A closed box mesh from 12 triangles.
  const Vec3 lo(4, 4, 0), hi(6, 6, 1);
  for (int i = 0; i < 8; ++i) {
    s.mesh.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                                 i & 4 ? hi.z() : lo.z());
  }
  s.mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                      {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  s.path = {{planner::SegmentKind::kGround, {2, 1, 0}, {2, 9, 0}}};
  s.start = Vec3(2, 1, 0);
  s.goal = Vec3(8, 8, 0);
  return s;
}

RenderOptions small() {
  RenderOptions o;
  o.width = kW;
  o.height = kH;
  o.path_half_width_m = 0.15;
  return o;
}

Eigen::Vector2i pixel(const Camera& cam, const Vec3& p) {
  const auto q = cam.project(p, kW, kH);
  EXPECT_TRUE(q.has_value());
  return q ? Eigen::Vector2i(int(q->x()), int(q->y())) : Eigen::Vector2i(0, 0);
}

std::string str(Rgb c) {
  return "(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")";
}

TEST(Camera, TopViewMapsTheBoundsCentreToTheImageCentreWithYUp) {
  Aabb b;
  b.extend(Vec3(0, 0, 0));
  b.extend(Vec3(10, 10, 1));
  const Camera cam = fit_camera(CameraMode::kTop, b, 4.0 / 3.0);
  const auto c = cam.project(Vec3(5, 5, 0), kW, kH);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), kW / 2.0, 1e-6);
  EXPECT_NEAR(c->y(), kH / 2.0, 1e-6);
  const auto far_y = cam.project(Vec3(5, 10, 0), kW, kH);
  ASSERT_TRUE(far_y);
  EXPECT_LT(far_y->y(), c->y());  // +y is up in the image
  EXPECT_GT(far_y->y(), 0.0);     // and inside it, with a margin
}

TEST(Camera, IsoFitKeepsEveryCornerInside) {
  Aabb b;
  b.extend(Vec3(0, 0, 0));
  b.extend(Vec3(20, 20, 2));
  for (const CameraMode m : {CameraMode::kIso, CameraMode::kSide, CameraMode::kOrbit}) {
    const Camera cam = fit_camera(m, b, 16.0 / 9.0, 1.0);
    for (int i = 0; i < 8; ++i) {
      const Vec3 p(i & 1 ? 20 : 0, i & 2 ? 20 : 0, i & 4 ? 2 : 0);
      const auto q = cam.project(p, 1280, 720);
      ASSERT_TRUE(q) << to_string(m);
      EXPECT_GE(q->x(), 0) << to_string(m);
      EXPECT_LE(q->x(), 1280) << to_string(m);
      EXPECT_GE(q->y(), 0) << to_string(m);
      EXPECT_LE(q->y(), 720) << to_string(m);
    }
  }
}

TEST(Renderer, KnownSceneFromTheTopHasBackgroundObstaclePathAndMarkers) {
  const SceneDesc scene = known_scene();
  Renderer r(scene, small());
  const Camera cam = fit_camera(CameraMode::kTop, scene.bounds(), double(kW) / kH);
  Image img;
  r.render(cam, {}, img);
  ASSERT_EQ(img.width(), kW);
  ASSERT_EQ(img.height(), kH);

  // Background: the 4:3 image is wider than the square floor, so the left edge is empty.
  EXPECT_EQ(img.at(1, kH / 2), kBackground) << str(img.at(1, kH / 2));
  EXPECT_EQ(img.at(kW - 2, 3), kBackground);

  // The obstacle's top at its projected centre: grey, lit, unlike the floor.
  const auto box = pixel(cam, Vec3(5, 5, 1));
  const Rgb g = img.at(box.x(), box.y());
  EXPECT_NEAR(g.r, g.g, 2) << str(g);
  EXPECT_NEAR(g.g, g.b, 2) << str(g);
  EXPECT_GT(g.r, 90) << str(g);
  EXPECT_LE(g.r, kObstacleGrey.r) << str(g);

  // The floor next to it: not grey (warm), not background.
  const auto fl = pixel(cam, Vec3(8, 3, 0));
  const Rgb f = img.at(fl.x(), fl.y());
  EXPECT_NE(f, kBackground);
  EXPECT_GT(f.r, f.b + 5) << str(f);

  // The path: red.
  const auto pa = pixel(cam, Vec3(2, 5, 0));
  const Rgb p = img.at(pa.x(), pa.y());
  EXPECT_GT(p.r, 130) << str(p);
  EXPECT_LT(p.g, 60) << str(p);
  EXPECT_LT(p.b, 60) << str(p);

  // Start yellow, goal green, where they project.
  const auto st = pixel(cam, Vec3(2, 1, 0));
  const Rgb y = img.at(st.x(), st.y());
  EXPECT_GT(y.r, 150) << str(y);
  EXPECT_GT(y.g, 120) << str(y);
  EXPECT_LT(y.b, 60) << str(y);
  const auto go = pixel(cam, Vec3(8, 8, 0));
  const Rgb gr = img.at(go.x(), go.y());
  EXPECT_GT(gr.g, gr.r + 60) << str(gr);
  EXPECT_GT(gr.g, gr.b + 60) << str(gr);
}

TEST(Renderer, PathKindsHaveThePapersColours) {
  SceneDesc scene = known_scene();
  scene.start = scene.goal = std::nullopt;
  scene.path = {{planner::SegmentKind::kObstacle, {5, 4.5, 1}, {5, 5.5, 1}},
                {planner::SegmentKind::kClimb, {8, 2, 0}, {8, 2, 0.8}, 0.8}};
  Renderer r(scene, small());
  const Camera cam = fit_camera(CameraMode::kTop, scene.bounds(), double(kW) / kH);
  Image img;
  r.render(cam, {}, img);
  const auto ob = pixel(cam, Vec3(5, 5, 1));
  const Rgb b = img.at(ob.x(), ob.y());
  EXPECT_LT(int(b.r) + b.g + b.b, 3 * 40) << str(b);  // black on the obstacle
  const auto cl = pixel(cam, Vec3(8, 2, 1));
  const Rgb o = img.at(cl.x(), cl.y());
  EXPECT_GT(o.r, 180) << str(o);  // orange climb
  EXPECT_GT(o.g, 70) << str(o);
  EXPECT_LT(o.b, 40) << str(o);
}

TEST(Renderer, LayersCanBeHidden) {
  SceneDesc scene = known_scene();
  RenderOptions o = small();
  o.layers.mesh = false;
  o.layers.path = false;
  Renderer r(scene, o);
  const Camera cam = fit_camera(CameraMode::kTop, scene.bounds(), double(kW) / kH);
  Image img;
  r.render(cam, {}, img);
  // Off the grid lines (every 0.5 m): floor where the box was, as elsewhere.
  const auto box = pixel(cam, Vec3(5.2, 5.2, 1));
  const auto fl = pixel(cam, Vec3(8.2, 3.2, 0));
  EXPECT_EQ(img.at(box.x(), box.y()), img.at(fl.x(), fl.y()));
}

TEST(Renderer, OctreeLeavesAreDrawn) {
  SceneDesc scene = known_scene();
  scene.mesh = {};
  scene.path.clear();
  scene.start = scene.goal = std::nullopt;
  LeafBox leaf;
  leaf.box.extend(Vec3(1, 1, 0));
  leaf.box.extend(Vec3(9, 9, 2));
  leaf.level = 3;
  scene.leaves = {leaf};
  scene.max_leaf_level = 3;
  RenderOptions o = small();
  o.layers.octree = true;
  o.layers.grid = false;
  Renderer r(scene, o);
  const Camera cam = fit_camera(CameraMode::kTop, scene.bounds(), double(kW) / kH);
  Image img;
  r.render(cam, {}, img);
  const auto edge = pixel(cam, Vec3(1, 5, 2));
  const auto inside = pixel(cam, Vec3(5, 5, 0));
  EXPECT_NE(img.at(edge.x(), edge.y()), img.at(inside.x(), inside.y()));
  EXPECT_GT(img.at(edge.x(), edge.y()).r, img.at(edge.x(), edge.y()).b);  // the largest: red
}

TEST(Renderer, BadSizesAreClearErrors) {
  const SceneDesc scene = known_scene();
  for (const auto& [w, h] :
       {std::pair{161, 120}, std::pair{0, 120}, std::pair{160, -2}, std::pair{20000, 120}}) {
    RenderOptions o = small();
    o.width = w;
    o.height = h;
    EXPECT_TRUE(FailsWith([&] { Renderer r(scene, o); }, {"image size", std::to_string(w)}));
  }
  EXPECT_TRUE(
      FailsWith([] { check_image_size(801, 600, "--size 801x600"); }, {"--size 801x600", "even"}));
  EXPECT_TRUE(FailsWith([] { check_image_size(0, 600, "--size 0x600"); }, {"> 0"}));
  EXPECT_TRUE(FailsWith([] { check_image_size(100000, 600, "--size"); }, {"at most 8192"}));
}

// ---- replays ----

sim::ReplayHeader replay_header() {
  sim::ReplayHeader h;
  h.rate_hz = 10;
  h.scene = "test";
  h.vehicle = "ugv-test";
  sim::ReplayBody chassis;
  chassis.name = "chassis";
  chassis.half_extents_m = {0.6, 0.4, 0.2};
  sim::ReplayBody wheel;
  wheel.name = "wheel_0";
  wheel.shape = sim::ReplayBody::Shape::kCylinder;
  wheel.radius_m = 0.3;
  wheel.width_m = 0.2;
  h.bodies = {chassis, wheel};
  h.path = {{1, 1, 0}, {5, 1, 0}, {5, 1, 1}, {5, 3, 1}, {9, 9, 0}};
  h.climbs = {{4.0, 1.0}};
  return h;
}

// N frames of the vehicle driving along x, turning a little.
std::string replay_text(int n) {
  std::stringstream io;
  sim::ReplayWriter w(io, replay_header());
  for (int i = 0; i < n; ++i) {
    sim::ReplayFrame f;
    f.time_s = i / 10.0;
    f.speed_m_s = 1.0;
    f.climb = i >= n / 2 ? 0 : -1;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.05 * i, Vec3::UnitZ()));
    f.poses = {{Vec3(1 + 0.1 * i, 2, 0.5), q}, {Vec3(1 + 0.1 * i, 2.5, 0.3), q}};
    w.write(f);
  }
  w.finish({"reached", "within 0.3 m of the goal"});
  return io.str();
}

std::vector<std::uint64_t> render_replay_hashes(const std::string& text, CameraMode mode) {
  std::istringstream scan_in(text);
  sim::ReplayReader scan(scan_in, "test.jsonl");
  const ReplayInfo info = ReplayInfo::scan(scan);
  ReplayRenderOptions o;
  o.width = kW;
  o.height = kH;
  o.camera = mode;
  ReplayRenderer r(known_scene(), scan.header(), info, o);
  std::istringstream in(text);
  sim::ReplayReader reader(in, "test.jsonl");
  ReplayPlayer player(reader, 0);
  sim::ReplayFrame f;
  Image img;
  std::vector<std::uint64_t> hashes;
  while (player.next(f)) {
    r.render(f, img);
    hashes.push_back(hash_pixels(img));
  }
  return hashes;
}

TEST(ReplayRender, TheSameReplayRendersToIdenticalFramesTwice) {
  const std::string text = replay_text(6);
  for (const CameraMode m : {CameraMode::kChase, CameraMode::kOrbit, CameraMode::kIso}) {
    const auto a = render_replay_hashes(text, m);
    const auto b = render_replay_hashes(text, m);
    ASSERT_EQ(a.size(), 6u) << to_string(m);
    EXPECT_EQ(a, b) << to_string(m);
    EXPECT_NE(a.front(), a.back()) << to_string(m);  // the vehicle moved
  }
}

TEST(ReplayRender, ScanCountsFramesAndReadsTheOutcome) {
  std::istringstream in(replay_text(7));
  sim::ReplayReader reader(in, "test.jsonl");
  const ReplayInfo info = ReplayInfo::scan(reader);
  EXPECT_EQ(info.frames, 7u);
  EXPECT_DOUBLE_EQ(info.last_time_s, 0.6);
  ASSERT_TRUE(info.end);
  EXPECT_EQ(info.end->outcome, "reached");
}

TEST(ReplayPlayer, PassesFramesThroughAtTheReplaysRateAndInterpolatesOthers) {
  const std::string text = replay_text(5);  // t = 0 .. 0.4 at 10 Hz
  {
    std::istringstream in(text);
    sim::ReplayReader reader(in, "t");
    ReplayPlayer p(reader, 10.0);
    sim::ReplayFrame f;
    int n = 0;
    while (p.next(f)) ++n;
    EXPECT_EQ(n, 5);
  }
  std::istringstream in(text);
  sim::ReplayReader reader(in, "t");
  ReplayPlayer p(reader, 20.0);
  sim::ReplayFrame f;
  std::vector<double> xs, ts;
  while (p.next(f)) {
    xs.push_back(f.poses[0].position_m.x());
    ts.push_back(f.time_s);
  }
  ASSERT_EQ(xs.size(), 9u);  // 0, 0.05, ..., 0.4
  EXPECT_NEAR(ts[1], 0.05, 1e-12);
  EXPECT_NEAR(xs[1], 1.05, 1e-9);  // halfway between frames 0 and 1
  EXPECT_NEAR(xs.back(), 1.4, 1e-9);
}

TEST(ReplayRender, WrongVersionIsAClearError) {
  std::string text = replay_text(2);
  const auto pos = text.find("\"version\":1");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 11, "\"version\":7");
  std::istringstream in(text);
  EXPECT_TRUE(FailsWith([&] { sim::ReplayReader r(in, "bad.jsonl"); }, {"bad.jsonl", "version"}));
}

// ---- video ----

bool have_ffmpeg() { return program_available("ffmpeg") && program_available("ffprobe"); }

int probe_frames(const std::filesystem::path& file) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      file.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[64] = {};
  const bool ok = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  return ok ? std::atoi(buf) : -1;
}

class Video : public ::groundstar::testing::TempDirTest {};

TEST_F(Video, NReplayFramesMakeAnNFrameVideo) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const std::string text = replay_text(12);
  for (const char* name : {"out.mp4", "out.webm"}) {
    const std::filesystem::path file = dir_ / name;
    std::istringstream scan_in(text);
    sim::ReplayReader scan(scan_in, "t");
    const ReplayInfo info = ReplayInfo::scan(scan);
    ReplayRenderOptions o;
    o.width = kW;
    o.height = kH;
    ReplayRenderer r(known_scene(), scan.header(), info, o);
    VideoOptions v;
    v.width = kW;
    v.height = kH;
    v.fps = scan.header().rate_hz;
    v.format = *video_format_for(file);
    VideoEncoder enc(file, v);
    std::istringstream in(text);
    sim::ReplayReader reader(in, "t");
    sim::ReplayFrame f;
    Image img;
    while (reader.next(f)) {
      r.render(f, img);
      enc.write(img);
    }
    EXPECT_FALSE(std::filesystem::exists(file));  // only under a temporary name so far
    enc.finish();
    ASSERT_TRUE(std::filesystem::exists(file)) << name;
    EXPECT_EQ(probe_frames(file), 12) << name;
    // Nothing else is left beside it.
    int entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) entries += e.is_regular_file();
    EXPECT_EQ(entries, name == std::string("out.mp4") ? 1 : 2);
  }
}

TEST_F(Video, AnUnfinishedVideoLeavesNothing) {
  if (!have_ffmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  {
    VideoOptions v;
    v.width = kW;
    v.height = kH;
    VideoEncoder enc(dir_ / "x.mp4", v);
    enc.write(Image(kW, kH));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(Video, MissingFfmpegOddSizesAndWrongFramesAreClearErrors) {
  VideoOptions v;
  v.width = kW;
  v.height = kH;
  v.ffmpeg = "groundstar-no-such-ffmpeg";
  EXPECT_TRUE(FailsWith([&] { VideoEncoder e(dir_ / "x.mp4", v); },
                        {"x.mp4", "groundstar-no-such-ffmpeg", "not found"}));
  v.ffmpeg = "ffmpeg";
  v.width = 161;
  EXPECT_TRUE(FailsWith([&] { VideoEncoder e(dir_ / "x.mp4", v); }, {"161x120", "even"}));
  v.width = 0;
  EXPECT_TRUE(FailsWith([&] { VideoEncoder e(dir_ / "x.mp4", v); }, {"0x120"}));
  if (!have_ffmpeg()) return;
  v.width = kW;
  VideoEncoder e(dir_ / "x.mp4", v);
  EXPECT_TRUE(FailsWith([&] { e.write(Image(kW + 2, kH)); }, {"does not match"}));
  EXPECT_EQ(video_format_for("a.WEBM"), VideoFormat::kWebm);
  EXPECT_FALSE(video_format_for("a.avi"));
}

// ---- images, text, profile ----

TEST(Image, PngRoundTripsEveryPixel) {
  Image img(37, 11, {10, 20, 30});
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      img.set(x, y, {std::uint8_t(7 * x), std::uint8_t(23 * y), std::uint8_t(x * y)});
    }
  }
  const std::string png = encode_png(img);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const Image back = decode_png(png);
  ASSERT_EQ(back.width(), img.width());
  ASSERT_EQ(back.height(), img.height());
  EXPECT_EQ(back.bytes(), img.bytes());
  // Not a PNG, or cut short: an error, not an image.
  EXPECT_TRUE(FailsWith([&] { (void)decode_png("not a png"); }, {"not a PNG"}));
  EXPECT_TRUE(FailsWith([&] { (void)decode_png(std::string_view(png).substr(0, png.size() / 2)); },
                        {"damaged"}));
}

TEST(Image, TextUsesTheBuiltInFont) {
  Image img(64, 16, {0, 0, 0});
  draw_text(img, 1, 1, "A1", {255, 255, 255});
  // 'A': a flat top over the three middle columns, blank top corners, a left leg.
  EXPECT_EQ(img.at(1, 1), (Rgb{0, 0, 0}));
  EXPECT_EQ(img.at(1 + 4, 1), (Rgb{0, 0, 0}));
  EXPECT_EQ(img.at(1 + 2, 1), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.at(1, 1 + 3), (Rgb{255, 255, 255}));
  EXPECT_EQ(text_width("A1"), 12);
  EXPECT_EQ(text_height("a\nb", 2), 32);
}

TEST(Profile, PlotsThePathTheClimbAndTheLimit) {
  ProfileData d;
  d.path = {{0, 0}, {5, 0}, {5, 0.5}, {10, 0.5}};
  d.surface = {{0, 0}, {4.9, 0}, {5.1, 0.5}, {10, 0.5}};
  d.climbs = {{5.0, 0.5}};
  d.max_step_m = 0.6;
  const Image img = render_profile(d, 400, 300);
  int red = 0, orange = 0, blue = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const Rgb c = img.at(x, y);
      red += c.r > 180 && c.g < 60 && c.b < 60;
      orange += c.r > 230 && c.g > 110 && c.g < 170 && c.b < 40;
      blue += c.b > 150 && c.r < 80;
    }
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(orange, 20);
  EXPECT_GT(blue, 20);
  EXPECT_TRUE(FailsWith([&] { (void)render_profile(d, 10, 10); }, {"10x10"}));
}

TEST(Profile, ArcLengthsCountVerticalSegments) {
  const ProfileData d = profile_from_path({{0, 0, 0}, {3, 4, 0}, {3, 4, 1}}, {{5.0, 1.0}}, nullptr);
  ASSERT_EQ(d.path.size(), 3u);
  EXPECT_DOUBLE_EQ(d.path[1].x(), 5.0);
  EXPECT_DOUBLE_EQ(d.path[2].x(), 6.0);
  EXPECT_DOUBLE_EQ(d.path[2].y(), 1.0);
}

TEST(Scene, ClassifyPathFindsClimbsDescentsAndObstacleTops) {
  const auto s = classify_path({{0, 0, 0}, {1, 0, 0}, {1, 0, 0.5}, {2, 0, 0.5}, {2, 0, 0}}, 0.0);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].kind, planner::SegmentKind::kGround);
  EXPECT_EQ(s[1].kind, planner::SegmentKind::kClimb);
  EXPECT_EQ(s[2].kind, planner::SegmentKind::kObstacle);
  EXPECT_EQ(s[3].kind, planner::SegmentKind::kDescent);
}

}  // namespace
}  // namespace groundstar::render
