#include "groundstar/worlds/point_cloud.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

using ::groundstar::testing::FailsWith;
using Points = std::vector<Eigen::Vector3f>;

// A cloud with every kind of coordinate: negative, fractional, large.
Points sample_points() {
  Points p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  for (int i = 0; i < 500; ++i) p.emplace_back(u(rng), u(rng), 0.25f * u(rng));
  p.emplace_back(0.0f, 0.0f, 0.0f);
  p.emplace_back(1234.5f, -0.125f, 7.0f);
  return p;
}

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// liblzf's format, greedy with a 3-byte hash, as PCL writes binary_compressed: literal runs
// of up to 32 bytes and back references of 3 to 264 bytes up to 8192 back.
std::string lzf_compress(const std::string& in) {
  std::string out, lit;
  std::vector<long> last(1 << 16, -1);
  const auto flush = [&] {
    for (std::size_t i = 0; i < lit.size(); i += 32) {
      const std::size_t n = std::min<std::size_t>(32, lit.size() - i);
      out.push_back(char(n - 1));
      out.append(lit, i, n);
    }
    lit.clear();
  };
  std::size_t i = 0;
  while (i < in.size()) {
    if (i + 3 <= in.size()) {
      const unsigned h =
          (unsigned(std::uint8_t(in[i])) << 8 ^ unsigned(std::uint8_t(in[i + 1])) << 4 ^
           unsigned(std::uint8_t(in[i + 2]))) &
          0xffff;
      const long ref = last[h];
      last[h] = long(i);
      if (ref >= 0 && i - std::size_t(ref) <= 8192 &&
          in.compare(std::size_t(ref), 3, in, i, 3) == 0) {
        std::size_t len = 3;
        while (len < 264 && i + len < in.size() && in[std::size_t(ref) + len] == in[i + len]) ++len;
        flush();
        const std::size_t off = i - std::size_t(ref) - 1, l = len - 2;
        if (l < 7) {
          out.push_back(char((l << 5) | (off >> 8)));
        } else {
          out.push_back(char((7 << 5) | (off >> 8)));
          out.push_back(char(l - 7));
        }
        out.push_back(char(off & 0xff));
        i += len;
        continue;
      }
    }
    lit.push_back(in[i++]);
  }
  flush();
  return out;
}

// PCD text of `p` with an extra `intensity` field between y and z (and after x), so the
// reader must find x, y and z among other fields.
std::string pcd(const Points& p, const std::string& data) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y intensity z\n"
    << "SIZE 4 4 2 8\nTYPE F F U F\nCOUNT 1 1 1 1\nWIDTH " << p.size() << "\nHEIGHT 1\n"
    << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << p.size() << "\nDATA " << data << "\n";
  std::string out = h.str();
  if (data == "ascii") {
    std::ostringstream b;
    b.precision(9);
    for (const auto& q : p) b << q.x() << " " << q.y() << " 7 " << q.z() << "\n";
    return out + b.str();
  }
  std::string body;
  if (data == "binary") {
    for (const auto& q : p) {
      put(body, q.x());
      put(body, q.y());
      put(body, std::uint16_t(7));
      put(body, double(q.z()));
    }
    return out + body;
  }
  // binary_compressed: field-major (all x, all y, all intensity, all z), LZF.
  for (const auto& q : p) put(body, q.x());
  for (const auto& q : p) put(body, q.y());
  for (std::size_t i = 0; i < p.size(); ++i) put(body, std::uint16_t(7));
  for (const auto& q : p) put(body, double(q.z()));
  const std::string packed = lzf_compress(body);
  put(out, std::uint32_t(packed.size()));
  put(out, std::uint32_t(body.size()));
  return out + packed;
}

std::string ply(const Points& p, const std::string& format) {
  std::ostringstream h;
  h << "ply\nformat " << format << " 1.0\ncomment made by a test\nelement vertex " << p.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
    << "end_header\n";
  std::string out = h.str();
  if (format == "ascii") {
    std::ostringstream b;
    b.precision(9);
    for (const auto& q : p) b << q.x() << " " << q.y() << " " << q.z() << " 255\n";
    return out + b.str();
  }
  const bool big = format == "binary_big_endian";
  for (const auto& q : p) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t bits = std::bit_cast<std::uint32_t>(q[k]);
      if (big) bits = __builtin_bswap32(bits);
      put(out, bits);
    }
    out.push_back(char(255));
  }
  return out;
}

TEST(PointCloud, PcdInEveryEncodingAndPlyAndXyzReadTheSamePoints) {
  const Points p = sample_points();
  std::ostringstream xyz;
  xyz.precision(9);
  xyz << "# x y z r g b\n";
  for (const auto& q : p) xyz << q.x() << "," << q.y() << "," << q.z() << " 1 2 3\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {".pcd", pcd(p, "ascii")},
      {".pcd", pcd(p, "binary")},
      {".pcd", pcd(p, "binary_compressed")},
      {".ply", ply(p, "ascii")},
      {".ply", ply(p, "binary_little_endian")},
      {".ply", ply(p, "binary_big_endian")},
      {".xyz", xyz.str()}};
  for (const auto& [ext, bytes] : files) {
    const PointCloud c = parse_point_cloud(bytes, ext, "cloud" + ext);
    ASSERT_EQ(c.points.size(), p.size()) << ext;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(c.points[i], p[i]) << ext << " point " << i;  // exactly: floats round-trip
    }
  }
  // The compressed stream really used back references (a cloud of repeated values).
  EXPECT_LT(lzf_compress(std::string(4096, 'a')).size(), 200u);
}

// An ASPRS LAS file: 1.2 with point format 1 (28-byte records), or 1.4 with format 6 (30
// bytes) and the point count only in the 64-bit field, as LAS 1.4 writers leave it.
std::string las(const std::vector<std::array<std::int32_t, 3>>& xyz, bool v14, const Vec3& scale,
                const Vec3& offset) {
  const std::size_t header = v14 ? 375 : 227, record = v14 ? 30 : 28;
  std::string out(header, '\0');
  out.replace(0, 4, "LASF");
  out[24] = 1;
  out[25] = v14 ? 4 : 2;
  const auto at = [&](std::size_t pos, auto v) { std::memcpy(out.data() + pos, &v, sizeof v); };
  at(94, std::uint16_t(header));
  at(96, std::uint32_t(header));
  out[104] = char(v14 ? 6 : 1);
  at(105, std::uint16_t(record));
  at(107, std::uint32_t(v14 ? 0 : xyz.size()));
  for (int k = 0; k < 3; ++k) {
    at(131 + 8 * std::size_t(k), scale[k]);
    at(155 + 8 * std::size_t(k), offset[k]);
  }
  if (v14) at(247, std::uint64_t(xyz.size()));
  for (const auto& p : xyz) {
    std::string r(record, '\x5a');  // intensity, returns, classes...: skipped
    std::memcpy(r.data(), p.data(), 12);
    out += r;
  }
  return out;
}

TEST(PointCloud, LasFilesReadTheirScaledPoints) {
  std::vector<std::array<std::int32_t, 3>> q;
  for (int i = 0; i < 200; ++i) q.push_back({i * 37 - 3000, i * i - 500, -i * 11});
  const Vec3 scale(0.001, 0.002, 0.0005), offset(500000.0, -20.0, 250.0);
  for (const bool v14 : {false, true}) {
    const PointCloud c = parse_point_cloud(las(q, v14, scale, offset), ".las", "scan.las");
    ASSERT_EQ(c.points.size(), q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const double want = q[i][std::size_t(k)] * scale[k] + offset[k];
        ASSERT_EQ(c.points[i][k], float(want)) << i << " " << k;
      }
    }
  }
  std::string laz = las(q, false, scale, offset);
  laz[104] = char(0x81);  // LASzip sets the high bit of the format
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(laz, ".las", "scan.las"); },
                        {"scan.las", "compressed (LAZ)", "laszip"}));
  const std::string full = las(q, false, scale, offset);
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_point_cloud(full.substr(0, full.size() - 40), ".las", "s.las"); },
                {"s.las", "holds 198 of the 200 points"}));
  std::string zero = full;
  std::memset(zero.data() + 139, 0, 8);
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(zero, ".las", "z.las"); },
                        {"z.las", "the y scale or offset is zero"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud("LASF", ".las", "t.las"); },
                        {"t.las", "not a LAS file"}));
}

TEST(PointCloud, AVoxelFilterKeepsEachCubesCentroid) {
  // Four points in one 10 cm cube, one in each of two others (one across zero).
  const Points p = {{0.01f, 0.01f, 0.01f}, {0.03f, 0.05f, 0.07f}, {0.05f, 0.09f, 0.01f},
                    {0.07f, 0.01f, 0.05f}, {0.25f, 0.01f, 0.01f}, {-0.05f, 0.02f, 0.03f}};
  const Points f = voxel_filter(p, 0.1, "c");
  ASSERT_EQ(f.size(), 3u);
  // By cube: (-1, 0, 0), (0, 0, 0), (2, 0, 0).
  EXPECT_FLOAT_EQ(f[0].x(), -0.05f);
  EXPECT_NEAR(f[1].x(), 0.04, 1e-7);
  EXPECT_NEAR(f[1].y(), 0.04, 1e-7);
  EXPECT_NEAR(f[1].z(), 0.035, 1e-7);
  EXPECT_FLOAT_EQ(f[2].x(), 0.25f);
  EXPECT_EQ(voxel_filter(p, 0.1, "c"), f);  // deterministic
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)voxel_filter({{0, 0, 0}, {5000, 0, 0}}, 0.001, "far.pcd");
      },
      {"far.pcd", "voxel_filter_m = 0.001", "2^21 cubes along x"}));
}

TEST(PointCloud, CompressedDataWithLongRepeatsUnpacks) {
  // A flat floor: every z equal, x and y on a lattice, so the LZF stream is mostly references.
  Points p;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) p.emplace_back(0.05f * float(x), 0.05f * float(y), 0.0f);
  }
  const PointCloud c = parse_point_cloud(pcd(p, "binary_compressed"), ".pcd", "floor.pcd");
  ASSERT_EQ(c.points.size(), p.size());
  EXPECT_EQ(c.points.back(), p.back());
}

TEST(PointCloud, BadFilesAreOneLineErrorsNamingTheFileAndWhatIsWrong) {
  const Points p = sample_points();
  const std::string good = pcd(p, "binary");
  // Truncated: the header stops before DATA; the data holds fewer points than declared.
  EXPECT_TRUE(FailsWith(
      [&] { (void)parse_point_cloud(good.substr(0, good.find("POINTS")), ".pcd", "a.pcd"); },
      {"a.pcd", "ends before its DATA line"}));
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_point_cloud(good.substr(0, good.size() - 30), ".pcd", "a.pcd"); },
                {"a.pcd", "holds 500 of the 502 points"}));
  std::string ascii = pcd(p, "ascii");
  const std::string cut = ascii.substr(0, ascii.rfind('\n', ascii.size() - 2) + 1);
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(cut, ".pcd", "a.pcd"); },
                        {"a.pcd", "holds 501 of the 502 points"}));
  // WIDTH x HEIGHT must be POINTS.
  std::string count = good;
  count.replace(count.find("POINTS 502"), 10, "POINTS 503");
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(count, ".pcd", "a.pcd"); },
                        {"a.pcd", "WIDTH x HEIGHT = 502 x 1 is not POINTS = 503"}));
  // A NaN point is refused with its index, or skipped when asked.
  Points with_nan = p;
  with_nan[3].y() = std::nanf("");
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(pcd(with_nan, "binary"), ".pcd", "n.pcd"); },
                        {"n.pcd", "point 3", "not finite", "skip_invalid"}));
  PointCloudReadOptions skip;
  skip.skip_invalid = true;
  const PointCloud skipped = parse_point_cloud(pcd(with_nan, "binary"), ".pcd", "n.pcd", skip);
  EXPECT_EQ(skipped.points.size(), p.size() - 1);
  EXPECT_EQ(skipped.invalid_skipped, 1u);
  // A corrupt compressed stream, a wrong unpacked size.
  std::string packed = pcd(p, "binary_compressed");
  packed.resize(packed.size() - 5);
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_point_cloud(packed, ".pcd", "c.pcd"); }, {"c.pcd", "truncated"}));
  std::string bad_lzf = pcd(p, "binary_compressed");
  bad_lzf[bad_lzf.find("binary_compressed\n") + 18 + 8] = char(0xff);  // a reference to nothing
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_point_cloud(bad_lzf, ".pcd", "c.pcd"); }, {"c.pcd", "corrupt"}));
  // Fields: no z, or z stored as an integer.
  std::string no_z = good;
  no_z.replace(no_z.find("FIELDS x y intensity z"), 22, "FIELDS x y intensity w");
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(no_z, ".pcd", "a.pcd"); },
                        {"a.pcd", "no x, y and z"}));
  std::string int_z = good;
  int_z.replace(int_z.find("TYPE F F U F"), 12, "TYPE F F U I");
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(int_z, ".pcd", "a.pcd"); },
                        {"a.pcd", "field 'z' is TYPE I"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud("VERSION 0.7\nBOGUS 1\n", ".pcd", "a.pcd"); },
                        {"a.pcd", "unknown PCD header line 'BOGUS 1'"}));
  // A PLY with faces is a mesh; a PLY cut in its header; an XYZ line that is not x y z.
  const std::string mesh_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud(mesh_ply, ".ply", "m.ply"); },
                        {"m.ply", "has faces"}));
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_point_cloud("ply\nformat ascii 1.0\n", ".ply", "t.ply"); },
                {"t.ply", "no end_header"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud("1 2 3\n4 five 6\n", ".xyz", "p.xyz"); },
                        {"p.xyz", "line 2", "y = 'five'"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_point_cloud("# nothing\n", ".xyz", "e.xyz"); },
                        {"e.xyz", "no points"}));
}

// A 4 x 4 m floor at z = 0.1 and a 1 m box top at 0.3 m, sampled as a lidar would (a few
// points per cell, jittered inside it), with two stray points in the air.
World sampled_world(std::uint32_t min_points, double fill_depth_m) {
  Points p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(0.005f, 0.045f);
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 80; ++x) {
      const bool box = x >= 30 && x < 50 && y >= 30 && y < 50;
      for (int k = 0; k < 3; ++k) {
        p.emplace_back(0.05f * float(x) + jitter(rng), 0.05f * float(y) + jitter(rng),
                       box ? 0.32f : 0.12f);
      }
    }
  }
  p.emplace_back(1.02f, 1.02f, 0.82f);
  p.emplace_back(3.02f, 0.52f, 0.92f);
  World w;
  w.source = "sampled";
  w.grid.resolution_m = 0.05;
  w.grid.size_cells = {80, 80, 24};
  w.add_points(p, "cloud", min_points, fill_depth_m);
  return w;
}

TEST(PointCloudVoxels, PointsMarkTheirCellsAndFillBelowAsTheDenseReferenceDoes) {
  const World w = sampled_world(1, std::numeric_limits<double>::infinity());
  const ColumnOccupancy reference = to_columns(voxelize(w));
  for (const int threads : {1, 3}) {
    VoxelizeOptions o;
    o.threads = threads;
    EXPECT_TRUE(voxelize_columns(w, o) == reference) << threads;
  }
  // The floor is solid from the map's bottom to its surface cell (z 2); the box to z 6; a
  // stray point makes a pillar under it.
  const auto top = [&](int x, int y) {
    const auto runs = reference.column(x, y);
    return runs.empty() ? -1 : int(runs.back().z_end) - 1;
  };
  EXPECT_EQ(reference.column(5, 5).size(), 1u);
  EXPECT_EQ(reference.column(5, 5)[0].z_begin, 0);
  EXPECT_EQ(top(5, 5), 2);
  EXPECT_EQ(top(40, 40), 6);
  EXPECT_EQ(top(20, 20), 16);  // the stray point at 0.82 m
  // Windows of a tiled voxeliser hold the same columns.
  TiledVoxelizer tiles(w);
  GridSpec window = w.grid;
  window.origin_m.x() += 0.05 * 10;
  window.size_cells[0] = 64;
  const ColumnOccupancy part = tiles.voxelize(window, nullptr);
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 64; ++x) {
      const auto a = part.column(x, y), b = reference.column(x + 10, y);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end(),
                             [](const ColumnRun& l, const ColumnRun& r) {
                               return l.z_begin == r.z_begin && l.z_end == r.z_end;
                             }))
          << x << " " << y;
    }
  }
}

TEST(PointCloudVoxels, MinPointsDropsStrayReturnsAndFillDepthLimitsTheSolid) {
  const World filtered = sampled_world(2, 0.1);
  const ColumnOccupancy c = voxelize_columns(filtered);
  EXPECT_TRUE(c == to_columns(voxelize(filtered)));
  // Three points per surface cell pass min_points 2; the single stray points do not.
  ASSERT_EQ(c.column(20, 20).size(), 1u);
  EXPECT_EQ(c.column(20, 20)[0].z_end, 3);
  // fill_depth_m 0.1 at 0.05 m cells: the surface cell and two below it.
  EXPECT_EQ(c.column(20, 20)[0].z_begin, 0);
  EXPECT_EQ(c.column(40, 40)[0].z_begin, 4);
  EXPECT_EQ(c.column(40, 40)[0].z_end, 7);
  // Without fill, only the surface cells.
  const ColumnOccupancy shell = voxelize_columns(sampled_world(1, 0.0));
  EXPECT_EQ(shell.column(40, 40)[0].z_begin, 6);
  EXPECT_EQ(shell.column(40, 40)[0].z_end, 7);
}

TEST(PointCloudVoxels, APointWrittenAsAFloatOnACellsTopFaceMarksThatCell) {
  // 0.1 as a float is 0.10000000149, above the face at 0.1 m; on a grid whose origin is not
  // zero the division rounds too. Neither lifts a floor by a cell.
  for (const double origin_z : {0.0, -1.0, -0.45, -3.7}) {
    World w;
    w.source = "faces";
    w.grid.resolution_m = 0.05;
    w.grid.origin_m = Vec3(0, 0, origin_z);
    w.grid.size_cells = {4, 4, 200};
    Points p;
    for (int i = 0; i < 4; ++i) p.emplace_back(0.05f * float(i) + 0.01f, 0.02f, 0.1f);
    w.add_points(p, "floor at 0.1 m");
    const ColumnOccupancy c = voxelize_columns(w);
    ASSERT_FALSE(c.column(0, 0).empty()) << origin_z;
    const double top = origin_z + 0.05 * c.column(0, 0).back().z_end;
    EXPECT_NEAR(top, 0.1, 1e-9) << origin_z;
  }
}

TEST(PointCloudVoxels, TheSurfaceOfTheCellsEnclosesExactlyThem) {
  for (const double depth : {std::numeric_limits<double>::infinity(), 0.1, 0.0}) {
    const World w = sampled_world(1, depth);
    const ColumnOccupancy cells = voxelize_columns(w);
    const TriangleMesh surface = surface_mesh(cells);
    // Closed but for the map's bottom: every edge is shared by two triangles there.
    World shell;
    shell.source = "shell";
    shell.grid = w.grid;
    shell.add_part(surface, "shell", true);
    const ColumnOccupancy again = voxelize_columns(shell);
    for (int y = 0; y < 80; ++y) {
      for (int x = 0; x < 80; ++x) {
        const auto a = cells.column(x, y), b = again.column(x, y);
        ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end(),
                               [](const ColumnRun& l, const ColumnRun& r) {
                                 return l.z_begin == r.z_begin && l.z_end == r.z_end;
                               }))
            << depth << ": column " << x << " " << y;
      }
    }
    // Only the columns asked for: a mask of one column draws its faces only.
    std::vector<std::uint8_t> open(80 * 80, 0);
    open[40 * 80 + 40] = 1;
    const TriangleMesh one = surface_mesh(cells, open);
    EXPECT_GE(one.triangles.size(), 2u + 8u);  // its top and four sides at least
    EXPECT_LT(one.triangles.size(), 20u);
  }
}

TEST(PointCloudVoxels, ASlopeScannedHasTheSlopeOfItsPlane) {
  // A 20 degree ramp as points (8 per cell, a millimetre of noise): each top cell's slope is
  // the plane fitted to its column's patch of points, so slope limits apply to clouds as to
  // meshes. Eight points give an estimate good to a few degrees.
  World w;
  w.source = "ramp";
  w.grid.resolution_m = 0.05;
  w.grid.size_cells = {40, 20, 40};
  Points p;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 2.0f), v(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  const float tilt = std::tan(20.0f * 3.14159265f / 180.0f);
  for (int i = 0; i < 8 * 40 * 20; ++i) {
    const float x = u(rng), y = v(rng);
    p.emplace_back(x, y, 0.1f + tilt * x + noise(rng));
  }
  w.add_points(p, "ramp");
  const ColumnOccupancy c = voxelize_columns(w);
  EXPECT_TRUE(c == to_columns(voxelize(w)));  // the same slopes, dense and tiled
  std::vector<double> error;
  for (int y = 2; y < 18; ++y) {
    for (int x = 2; x < 38; ++x) {
      const auto runs = c.column(x, y);
      ASSERT_EQ(runs.size(), 1u);
      error.push_back(std::abs(runs[0].top_slope_cdeg / 100.0 - 20.0));
    }
  }
  std::sort(error.begin(), error.end());
  EXPECT_LT(error[error.size() / 2], 1.5);       // the median cell within 1.5 degrees
  EXPECT_LT(error[error.size() * 9 / 10], 5.0);  // nine in ten within 5
  // A flat floor stays flat: no tilt from noise alone worth a ramp's.
  const ColumnOccupancy floor = voxelize_columns(sampled_world(1, 0.1));
  EXPECT_LT(floor.column(10, 10)[0].top_slope_cdeg, 1500);
}

class PointCloudScene : public ::groundstar::testing::TempDirTest {};

TEST_F(PointCloudScene, ASceneNamesACloudLikeAMeshWithItsOptions) {
  Points p;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x)
      p.emplace_back(0.1f * float(x) + 0.05f, 0.1f * float(y) + 0.05f, 0.0f);
  }
  write("scan.pcd", pcd(p, "binary_compressed"));
  const auto scene = write("scene.yaml",
                           "map: {resolution_m: 0.1}\n"
                           "meshes:\n"
                           "  - file: scan.pcd\n"
                           "    translation_m: [0, 0, 0.55]\n"
                           "    fill_depth_m: 0.3\n"
                           "    min_points: 1\n"
                           "start_m: [0.5, 0.5, 0.7]\n"
                           "goal_m: [3.5, 3.5, 0.7]\n");
  const World w = load_world(scene.string());
  ASSERT_EQ(w.point_parts.size(), 1u);
  EXPECT_EQ(w.points.size(), p.size());
  EXPECT_FLOAT_EQ(w.points[0].z(), 0.55f);
  EXPECT_EQ(w.input_files.size(), 2u);  // the scene and its cloud
  EXPECT_DOUBLE_EQ(w.point_parts[0].fill_depth_m, 0.3);
  // Fitted to the points (plus the margin).
  EXPECT_LT(w.grid.origin_m.x(), 0.05);
  // A bare cloud file loads the same way.
  LoadOptions at_10cm;
  at_10cm.resolution_m = 0.1;
  const World bare = load_world((dir_ / "scan.pcd").string(), at_10cm);
  EXPECT_EQ(bare.points.size(), p.size());
  EXPECT_TRUE(std::isinf(bare.point_parts[0].fill_depth_m));

  // Bad options name the field.
  const auto bad = [&](const std::string& item) {
    return write("bad.yaml",
                 "map: {resolution_m: 0.1}\nmeshes:\n  - {file: scan.pcd, " + item + "}\n")
        .string();
  };
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad("min_points: 0")); },
                        {"bad.yaml", "meshes[0].min_points", "= 0"}));
  // A voxel filter of 0.2 m keeps a point per 2 x 2 of the 10 cm lattice.
  EXPECT_EQ(load_world(bad("voxel_filter_m: 0.2")).points.size(), p.size() / 4);
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad("voxel_filter_m: -1")); },
                        {"bad.yaml", "meshes[0].voxel_filter_m", "= -1"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad("fill: up")); },
                        {"meshes[0].fill", "'up'", "expected below"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad("solid: true")); }, {"meshes[0]", "solid"}));
  write("broken.pcd", "VERSION 0.7\nFIELDS x y z\n");
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)load_world(
            write("b.yaml", "map: {resolution_m: 0.1}\nmeshes:\n  - file: broken.pcd\n").string());
      },
      {"b.yaml", "field 'meshes[0].file' = 'broken.pcd'", "ends before its DATA line"}));
}

}  // namespace
}  // namespace groundstar::worlds
