#include "groundstar/worlds/mesh_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "groundstar/common/error.hpp"
#include "support/mesh_checks.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

const fs::path kMeshes = fs::path(GS_TEST_DATA_DIR) / "meshes";

using ::groundstar::testing::FailsWith;

using TempDir = ::groundstar::testing::TempDirTest;

using ::groundstar::testing::closed_and_consistent;
using ::groundstar::testing::signed_volume;

bool has_vertex(const TriangleMesh& m, const Vec3& p) {
  return std::any_of(m.vertices.begin(), m.vertices.end(),
                     [&](const Vec3& v) { return (v - p).norm() < 1e-6; });
}

void expect_bounds(const TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const Aabb b = m.bounds();
  EXPECT_LT((b.min - lo).norm(), 1e-6) << b.min.transpose();
  EXPECT_LT((b.max - hi).norm(), 1e-6) << b.max.transpose();
}

// --- every sample format loads as the same closed unit cube -------------------------------

class CubeFormat : public ::testing::TestWithParam<const char*> {};

TEST_P(CubeFormat, LoadsAsClosedUnitCube) {
  MeshLoadStats stats;
  const TriangleMesh m = load_mesh_file(kMeshes / GetParam(), {}, stats);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);  // joined, whatever the format split by normals
  expect_bounds(m, Vec3::Zero(), Vec3::Ones());
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-9);  // positive: faces still point outwards
  EXPECT_EQ(stats.degenerate_dropped, 0u);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, CubeFormat,
                         ::testing::Values("cube.obj", "cube.stl", "cube.ply", "cube.off",
                                           "cube.ac", "cube.gltf"),
                         [](const auto& param_info) {
                           std::string s = param_info.param;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

// A binary STL repeats each corner per facet; welding must still give 8 vertices.
std::string binary_stl(const TriangleMesh& m, std::uint32_t claimed_triangles) {
  std::string out(80, ' ');
  out.append(reinterpret_cast<const char*>(&claimed_triangles), 4);
  for (const auto& t : m.triangles) {
    float rec[12] = {};
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]])
                       .cross(m.vertices[t[2]] - m.vertices[t[0]])
                       .normalized();
    for (int a = 0; a < 3; ++a) rec[a] = static_cast<float>(n[a]);
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) rec[3 + 3 * k + a] = static_cast<float>(m.vertices[t[k]][a]);
    }
    out.append(reinterpret_cast<const char*>(rec), sizeof rec);
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

TEST_F(TempDir, BinaryStlLoadsAndWelds) {
  const TriangleMesh cube = load_mesh_file(kMeshes / "cube.obj");
  MeshLoadStats stats;
  const TriangleMesh m = load_mesh_file(write("cube_bin.stl", binary_stl(cube, 12)), {}, stats);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_GT(stats.vertices_welded, 0u);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-6);
}

// --- placement ---------------------------------------------------------------------------

TEST_F(TempDir, YUpTurnsYIntoZ) {
  const fs::path f = write("tri.obj", "v 1 2 3\nv 1 2 4\nv 1 3 3\nf 1 2 3\n");
  MeshTransform t;
  t.up_axis = UpAxis::kY;
  const TriangleMesh m = load_mesh_file(f, t);
  ASSERT_EQ(m.vertices.size(), 3u);
  // (x, y, z) -> (x, -z, y)
  EXPECT_TRUE(has_vertex(m, {1, -3, 2}));
  EXPECT_TRUE(has_vertex(m, {1, -4, 2}));
  EXPECT_TRUE(has_vertex(m, {1, -3, 3}));
}

TEST(MeshTransform, UpTurnComesBeforeScale) {
  MeshTransform t;
  t.up_axis = UpAxis::kY;
  t.scale = Vec3(1, 2, 3);
  const TriangleMesh m = load_mesh_file(kMeshes / "cube.obj", t);
  // Turn first: y in [-1, 0], z in [0, 1]; then scale by (1, 2, 3).
  expect_bounds(m, Vec3(0, -2, 0), Vec3(1, 0, 3));
  EXPECT_NEAR(signed_volume(m), 6.0, 1e-9);
}

TEST(MeshTransform, RotationIsXThenYThenZAboutFixedAxes) {
  MeshTransform t;
  t.rotation_deg = Vec3(90, 0, 90);
  const Eigen::Matrix3d r = mesh_transform_matrix(t);
  // Rx(90) leaves x alone, then Rz(90) sends x to y.
  EXPECT_LT((r * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  // Rx(90) sends y to z, and Rz leaves z alone.
  EXPECT_LT((r * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(MeshTransform, ScaleRotateTranslateOnAFile) {
  MeshTransform t;
  t.scale = Vec3(2, 1, 1);
  t.rotation_deg = Vec3(0, 0, 90);
  t.translation_m = Vec3(10, 20, 30);
  const TriangleMesh m = load_mesh_file(kMeshes / "cube.obj", t);
  // Scaled to [0,2]x[0,1]x[0,1], turned: x in [-1,0], y in [0,2], then moved.
  expect_bounds(m, Vec3(9, 20, 30), Vec3(10, 22, 31));
  EXPECT_NEAR(signed_volume(m), 2.0, 1e-9);
}

TEST(MeshTransform, RejectsNonPositiveScale) {
  MeshTransform t;
  t.scale = Vec3(1, 0, 1);
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(kMeshes / "cube.obj", t); },
                        {"cube.obj", "scale", "> 0"}));
}

// --- bad input ---------------------------------------------------------------------------

TEST_F(TempDir, MissingFile) {
  const fs::path f = dir_ / "missing.obj";
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(f); }, {f.string(), "cannot open file (no such file)"}));
}

TEST_F(TempDir, DirectoryIsNotAMesh) {
  fs::create_directories(dir_ / "folder.obj");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(dir_ / "folder.obj"); }, {"folder.obj", "directory"}));
}

TEST_F(TempDir, EmptyFiles) {
  for (const char* name : {"empty.obj", "empty.stl", "empty.ply"}) {
    const fs::path f = write(name, "");
    EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); }, {name, "empty"}));
  }
}

TEST_F(TempDir, GarbageBytesWithMeshExtensions) {
  std::string garbage;
  for (int i = 0; i < 203; ++i) garbage.push_back(static_cast<char>((i * 37 + 11) % 256));
  for (const char* name : {"garbage.stl", "garbage.ply", "garbage.glb"}) {
    const fs::path f = write(name, garbage);
    EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); }, {name, "assimp cannot read it: "}));
  }
}

TEST_F(TempDir, TruncatedBinaryStl) {
  const TriangleMesh cube = load_mesh_file(kMeshes / "cube.obj");
  std::string bytes = binary_stl(cube, 12);
  bytes.resize(84 + 50 * 5 + 17);  // header says 12 triangles, body stops mid-record
  const fs::path f = write("truncated.stl", bytes);
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(f); }, {"truncated.stl", "assimp cannot read it"}));
}

TEST_F(TempDir, NanVertex) {
  const fs::path f = write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(f); }, {"nan.obj", "vertex", "not finite", "nan"}));
}

TEST_F(TempDir, InfiniteVertex) {
  const fs::path f = write("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); }, {"inf.obj", "not finite", "inf"}));
}

TEST_F(TempDir, FarAwayVertex) {
  const fs::path f = write("far.obj", "v 2e7 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); }, {"far.obj", "beyond 1e7 m"}));
  // In range in the file, out of range once scaled.
  const fs::path g = write("near.obj", "v 2e6 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  MeshTransform t;
  t.scale = Vec3::Constant(10);
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(g, t); }, {"near.obj", "beyond 1e7 m"}));
}

TEST_F(TempDir, FaceIndexOutOfRange) {
  const fs::path f = write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); }, {"bad_index.obj"}));
}

TEST_F(TempDir, OnlyPointsAndLines) {
  const fs::path f = write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); },
                        {"lines.obj: no triangles (only points/lines or empty)"}));
  const fs::path g = write("verts.obj", "# vertices, no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(g); }, {"verts.obj", "no triangles"}));
}

TEST_F(TempDir, PointsAndLinesAreDroppedBesideTriangles) {
  const fs::path f = write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\nl 3 4\n");
  const TriangleMesh m = load_mesh_file(f);
  EXPECT_EQ(m.triangles.size(), 1u);
  expect_bounds(m, Vec3::Zero(), Vec3(1, 1, 0));  // the line's far end is gone
}

TEST_F(TempDir, DegenerateTrianglesAreDroppedAndCounted) {
  std::ifstream in(kMeshes / "cube.obj");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "v 0.5 0 0\nf 1 2 9\n";  // three collinear points on an edge
  MeshLoadStats stats;
  const TriangleMesh m = load_mesh_file(write("cube_sliver.obj", text), {}, stats);
  EXPECT_EQ(stats.degenerate_dropped, 1u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);  // the sliver's own vertex is unreferenced, so removed
  EXPECT_TRUE(closed_and_consistent(m));
}

TEST_F(TempDir, CopiesOfATriangleAreDroppedButOppositeWindingIsKept) {
  // Two copies of the unit square's halves (separate vertices, same positions), and one half
  // again with the opposite winding: the copies go, the reversed face (a touching solid) stays.
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  const std::string text = v + v + "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 7 5 6\nf 5 7 8\nf 1 3 2\n";
  MeshLoadStats stats;
  const TriangleMesh m = load_mesh_file(write("copies.obj", text), {}, stats);
  EXPECT_EQ(stats.duplicates_dropped, 3u);  // f 5 6 7, f 7 5 6 (rotated), f 5 7 8
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.vertices.size(), 4u);
}

TEST_F(TempDir, AllDegenerateIsAnError) {
  const fs::path f = write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(f); }, {"flat.obj", "no triangles with non-zero area"}));
}

TEST(ValidateMesh, InMemoryChecks) {
  TriangleMesh m;
  EXPECT_TRUE(FailsWith([&] { validate_mesh(m, "generator"); }, {"generator", "no triangles"}));
  m.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  m.triangles = {{0, 1, 99}};
  EXPECT_TRUE(FailsWith([&] { validate_mesh(m, "generator"); }, {"generator", "99", "3 vertices"}));
  m.triangles = {{0, 1, 2}};
  EXPECT_NO_THROW(validate_mesh(m, "generator"));
  m.vertices[1] = Vec3(std::nan(""), 0, 1);
  EXPECT_TRUE(FailsWith([&] { validate_mesh(m, "generator"); },
                        {"generator: vertex 1 is not finite (nan, 0, 1)"}));
}

}  // namespace
}  // namespace groundstar::worlds

namespace groundstar::worlds {
namespace {

using ::groundstar::testing::FailsWith;
using BrokenFiles = ::groundstar::testing::TempDirTest;

TEST_F(BrokenFiles, HeadersClaimingMoreElementsThanBytesAreRefusedUpFront) {
  const auto off = write("huge.off", "OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(off); }, {"huge.off", "declares", "bytes"}));
  const auto ply = write("huge.ply",
                         "ply\nformat ascii 1.0\nelement vertex 4294967295\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n0 0 0\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(ply); }, {"huge.ply", "declares"}));
}

// assimp 5.2's PLY reader corrupts the heap on malformed headers (fuzz_mesh found a crash
// in a later free), so a header must follow the PLY grammar before assimp reads it.
TEST_F(BrokenFiles, MalformedPlyHeadersAreRefusedNamingTheLine) {
  const std::string body =
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string vertex =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  // The grammar's variants load: comments, obj_info, CRLF lines, sized type names.
  const auto ok = write("ok.ply",
                        "ply\r\nformat ascii 1.0\r\ncomment c\nobj_info o\n"
                        "element vertex 3\nproperty float32 x\nproperty float32 y\n"
                        "property float32 z\nelement face 1\n"
                        "property list uint8 int32 vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(load_mesh_file(ok).triangles.size(), 1u);
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  for (const Case& c : {
           Case{"format.ply", "ply\nformat ascii\n" + vertex + body, "line 2 'format ascii'"},
           Case{"keyword.ply", "ply\nformat ascii 1.0\ncommnit x\n" + vertex + body,
                "line 3 'commnit x': not comment"},
           Case{"type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\n" + body,
                "line 4 'property flot x'"},
           Case{"list.ply",
                "ply\nformat ascii 1.0\n" + vertex +
                    "element face 1\nproperty list float int vertex_indices\nend_header\n",
                "line 8 'property list float int vertex_indices'"},
           Case{"orphan.ply", "ply\nformat ascii 1.0\nproperty float x\n" + vertex + body,
                "a property before any element"},
           Case{"count.ply", "ply\nformat ascii 1.0\nelement vertex 3.5\n" + body,
                "'element vertex 3.5': expected 'element NAME COUNT'"},
       }) {
    const auto file = write(c.name, c.text);
    EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(file); }, {c.name, "PLY header", c.message}))
        << c.name;
  }
}

// assimp offers a file whose own readers decline it to every other reader: a .gltf holding
// PLY text reached the PLY reader and hung. A file is read as its extension says or not at all.
TEST_F(BrokenFiles, ContentOfAnotherFormatIsNotReadUnderAnExtension) {
  const auto ply = write("hang.gltf", "ply\nformat ascii 1.0");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(ply); },
                        {"hang.gltf", "assimp cannot read it: its content is not glTF"}));
  // The fuzz_mesh input: magic "ply" then a control byte, which the PLY reader took.
  const auto magic = write("magic.gltf", std::string("ply\x1a"
                                                     "format ascii 1.0\nend_header\n"));
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(magic); }, {"magic.gltf", "content is not glTF"}));
  const auto off = write("huge.gltf", "OFF\n1000000000 1 0\n0 0 0\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(off); }, {"huge.gltf", "content is not glTF"}));
  const auto obj = write("obj.glb", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(obj); }, {"obj.glb", "content is not glTF"}));
  // The same OBJ text under its own extension loads, and a real glTF file still does.
  EXPECT_EQ(
      load_mesh_file(write("obj.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).triangles.size(),
      1u);
  EXPECT_EQ(load_mesh_file(kMeshes / "cube.gltf").triangles.size(), 12u);
}

TEST_F(BrokenFiles, UnknownExtensionNamesTheFormatsAssimpReads) {
  const auto f = write("tri.mymesh", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(f); },
                        {"tri.mymesh", "unknown mesh format '.mymesh'", "*.obj", "*.gltf"}));
  const auto none = write("noextension", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(none); }, {"noextension", "unknown mesh format ''"}));
}

TEST_F(BrokenFiles, BadIndicesAndTruncationAreErrorsNotCrashes) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  const auto neg = write("neg.ply", header + "3 0 1 -1\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(neg); }, {"neg.ply"}));
  const std::string cube = [] {
    std::ifstream in(kMeshes / "cube.ply");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const auto cut = write("cut.ply", cube.substr(0, cube.find("end_header") + 40));
  EXPECT_TRUE(FailsWith([&] { (void)load_mesh_file(cut); }, {"cut.ply"}));
  const auto off = write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_mesh_file(off); }, {"bad.off", "face 0", "vertex 7 of 3"}));
}

// assimp clamps out-of-range OFF indices in every header variant (colours, normals, a
// dimension line, no keyword at all): each is checked, so none loads as silently wrong
// geometry, and the same files with good indices still load.
TEST_F(BrokenFiles, OffHeaderVariantsAreCheckedForFaceIndices) {
  struct Variant {
    const char* name;
    std::string head, vertex;
  };
  for (const Variant& v : {Variant{"colour.off", "COFF\n3 1 0\n", " 255 0 0 255"},
                           Variant{"normal.off", "NOFF\n3 1 0\n", " 0 0 1"},
                           Variant{"dimension.off", "nOFF\n3\n3 1 0\n", ""},
                           Variant{"bare.off", "# no keyword\n3 1 0\n", ""}}) {
    SCOPED_TRACE(v.name);
    std::string body = v.head;
    for (const char* p : {"0 0 0", "1 0 0", "0 1 0"}) body += p + v.vertex + "\n";
    const auto bad = write(v.name, body + "3 0 1 7\n");
    EXPECT_TRUE(
        FailsWith([&] { (void)load_mesh_file(bad); }, {v.name, "face 0 uses vertex 7 of 3"}));
    EXPECT_EQ(load_mesh_file(write(v.name, body + "3 0 1 2\n")).triangles.size(), 1u);
  }
}

}  // namespace
}  // namespace groundstar::worlds
