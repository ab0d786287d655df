#include "groundstar/worlds/octomap.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxel_grid.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

using ::groundstar::testing::FailsWith;
using ::groundstar::testing::TempDirTest;

// A tree as octomap_server makes one: rays from a sensor into a rough surface (free cells
// along each ray, an occupied cell where it ends), plus a solid slab pruned to big leaves,
// then pruned. Coordinates negative and positive, off the tree's origin.
octomap::OcTree sample_tree(double res, unsigned seed) {
  octomap::OcTree tree(res);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const octomap::point3d sensor(0.3f, -0.2f, 1.2f);
  for (int i = 0; i < 400; ++i) {
    const double x = 1.5 * u(rng), y = 1.5 * u(rng);
    const double z = 0.2 * std::sin(3 * x) + 0.1 * u(rng);
    tree.insertRay(sensor, octomap::point3d(float(x), float(y), float(z)));
  }
  for (double x = -0.8; x < 0.8; x += res) {
    for (double y = -1.6; y < -0.8; y += res) {
      for (double z = -0.6; z < -0.3; z += res) {
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
      }
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
  return tree;
}

std::string bt_bytes(octomap::OcTree& tree) {
  std::ostringstream os;
  EXPECT_TRUE(tree.writeBinary(os));
  return os.str();
}
std::string ot_bytes(const octomap::OcTree& tree) {
  std::ostringstream os;
  EXPECT_TRUE(tree.write(os));
  return os.str();
}

// A box's corners on the tree's lattice (multiples of `res`): exact integers to compare, where
// the float corners of ours and liboctomap's differ in their last bits.
using Box = std::tuple<long, long, long, long, long, long>;
Box box_of(const Vec3& lo, const Vec3& hi, double res) {
  const auto k = [&](double v) { return std::lround(v / res); };
  return {k(lo.x()), k(lo.y()), k(lo.z()), k(hi.x()), k(hi.y()), k(hi.z())};
}
Box box_of(const VoxelBlock& b, double res) {
  return box_of(b.min_m.cast<double>(), b.max_m.cast<double>(), res);
}

// liboctomap's own leaves, occupied or free, as boxes.
std::set<Box> octomap_leaves(const octomap::OcTree& tree, bool occupied) {
  std::set<Box> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it) != occupied) continue;
    const double h = it.getSize() / 2;
    const octomap::point3d c = it.getCoordinate();
    out.insert(box_of(Vec3(c.x() - h, c.y() - h, c.z() - h), Vec3(c.x() + h, c.y() + h, c.z() + h),
                      tree.getResolution()));
  }
  return out;
}

TEST(OctoMap, BinaryAndFullFilesGiveLibOctomapsOwnLeaves) {
  for (const double res : {0.05, 0.1}) {
    for (const unsigned seed : {1u, 2u}) {
      octomap::OcTree tree = sample_tree(res, seed);
      const std::string bt = bt_bytes(tree);  // writeBinary prunes the maximum-likelihood tree
      const std::set<Box> occupied = octomap_leaves(tree, true);
      ASSERT_GT(occupied.size(), 100u);
      OctoMapReadOptions free_unknown;
      free_unknown.unknown = UnknownSpace::kFree;
      for (const std::string& bytes : {bt, ot_bytes(tree)}) {
        const OctoMap map = parse_octomap(bytes, "t.bt", free_unknown);
        EXPECT_EQ(map.tree_type, "OcTree");
        EXPECT_DOUBLE_EQ(map.resolution_m, res);
        EXPECT_EQ(map.nodes, tree.size());
        EXPECT_EQ(map.occupied_leaves, occupied.size());
        EXPECT_EQ(map.free_leaves, octomap_leaves(tree, false).size());
        std::set<Box> ours;
        for (const VoxelBlock& b : map.blocks) ours.insert(box_of(b, res));
        EXPECT_EQ(ours.size(), map.blocks.size());
        EXPECT_EQ(ours, occupied);
      }
    }
  }
}

// The grid at the tree's resolution over the box of its known leaves.
GridSpec lattice_grid(const OctoMap& map) {
  GridSpec g;
  g.resolution_m = map.resolution_m;
  g.origin_m = map.known.min;
  for (int k = 0; k < 3; ++k) {
    g.size_cells[std::size_t(k)] =
        int(std::lround((map.known.max[k] - map.known.min[k]) / map.resolution_m));
  }
  return g;
}

TEST(OctoMap, UnknownSpaceIsOccupiedCellForCellInsideTheKnownBox) {
  octomap::OcTree tree = sample_tree(0.1, 3);
  const OctoMap map = parse_octomap(bt_bytes(tree), "t.bt");
  EXPECT_GT(map.unknown_blocks, 0u);
  World w;
  w.source = "t.bt";
  w.blocks = map.blocks;
  w.grid = lattice_grid(map);
  const VoxelizedWorld dense = voxelize(w);
  EXPECT_EQ(to_columns(dense), voxelize_columns(w));
  // Every cell against liboctomap's search: occupied where it is occupied or unknown.
  std::uint64_t unknown = 0, occupied = 0, free = 0;
  for (int z = 0; z < w.grid.size_cells[2]; ++z) {
    for (int y = 0; y < w.grid.size_cells[1]; ++y) {
      for (int x = 0; x < w.grid.size_cells[0]; ++x) {
        const Vec3 c = w.grid.cell_center({x, y, z});
        const octomap::OcTreeNode* n =
            tree.search(octomap::point3d(float(c.x()), float(c.y()), float(c.z())));
        const bool want = n == nullptr || tree.isNodeOccupied(n);
        (n == nullptr ? unknown : want ? occupied : free)++;
        ASSERT_EQ(dense.occupancy.occupied({x, y, z}), want) << x << " " << y << " " << z;
      }
    }
  }
  EXPECT_GT(unknown, 0u);
  EXPECT_GT(occupied, 0u);
  EXPECT_GT(free, 0u);
}

TEST(OctoMap, ACoarserGridOccupiesACellWhenAnyOfItsTreeCellsIs) {
  octomap::OcTree tree = sample_tree(0.05, 4);
  const OctoMap map = parse_octomap(bt_bytes(tree), "t.bt");
  World w;
  w.source = "t.bt";
  w.blocks = map.blocks;
  w.grid = lattice_grid(map);
  const VoxelGrid fine = voxelize(w).occupancy;
  World c = w;
  c.grid.resolution_m = 0.15;  // three tree cells a side
  for (auto& n : c.grid.size_cells) n = (n + 2) / 3;
  const VoxelGrid coarse = voxelize(c).occupancy;
  EXPECT_EQ(to_columns(voxelize(c)), voxelize_columns(c));
  for (int z = 0; z < c.grid.size_cells[2]; ++z) {
    for (int y = 0; y < c.grid.size_cells[1]; ++y) {
      for (int x = 0; x < c.grid.size_cells[0]; ++x) {
        bool any = false;
        for (int k = 0; k < 27; ++k) {
          const CellIndex f{3 * x + k % 3, 3 * y + k / 3 % 3, 3 * z + k / 9};
          any = any || (w.grid.contains(f) && fine.occupied(f));
        }
        ASSERT_EQ(coarse.occupied({x, y, z}), any) << x << " " << y << " " << z;
      }
    }
  }
}

class OctoMapFiles : public TempDirTest {};

TEST_F(OctoMapFiles, ARoundTripKeepsEveryOccupiedAndEveryFreeCell) {
  octomap::OcTree tree = sample_tree(0.05, 5);
  const auto bt = write("map.bt", bt_bytes(tree));
  LoadOptions lo;
  lo.margin_m = 0.12;  // not whole cells: the grid still lands on the tree's lattice
  const World w = load_world(bt.string(), lo);
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.05);
  const ColumnOccupancy cols = voxelize_columns(w);
  for (const char* ext : {".bt", ".ot"}) {
    const auto out = dir_ / (std::string("back") + ext);
    write_octomap(out, cols);
    std::unique_ptr<octomap::OcTree> back;
    if (std::string(ext) == ".bt") {
      back = std::make_unique<octomap::OcTree>(0.1);
      ASSERT_TRUE(back->readBinary(out.string()));
    } else {
      back.reset(dynamic_cast<octomap::OcTree*>(octomap::AbstractOcTree::read(out.string())));
      ASSERT_TRUE(back);
    }
    EXPECT_DOUBLE_EQ(back->getResolution(), 0.05);
    std::uint64_t checked = 0;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      // Every tree cell of the leaf keeps its state (occupied, or free).
      const int n = int(std::lround(it.getSize() / 0.05));
      const octomap::point3d c = it.getCoordinate();
      for (int k = 0; k < n * n * n; ++k) {
        const octomap::point3d p(c.x() + float((k % n - 0.5 * (n - 1)) * 0.05),
                                 c.y() + float((k / n % n - 0.5 * (n - 1)) * 0.05),
                                 c.z() + float((k / (n * n) - 0.5 * (n - 1)) * 0.05));
        const octomap::OcTreeNode* m = back->search(p);
        ASSERT_NE(m, nullptr);
        ASSERT_EQ(back->isNodeOccupied(m), tree.isNodeOccupied(*it));
        ++checked;
      }
    }
    EXPECT_GT(checked, 1000u);
    // And ours reads what liboctomap wrote as the same cells.
    World again = w;
    again.blocks = read_octomap(out, files::Reach::of_file(out), out.string()).blocks;
    EXPECT_EQ(voxelize_columns(again), cols);
  }
}

TEST_F(OctoMapFiles, TheFloorIsWrittenAsALayerUnderTheGrid) {
  World w = builtin_scene("step:0.05");
  ASSERT_TRUE(w.floor);
  const ColumnOccupancy cols = voxelize_columns(w);
  const auto out = dir_ / "step.bt";
  OctoMapWriteOptions wo;
  wo.floor = true;
  write_octomap(out, cols, wo);
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(out.string()));
  const double r = w.grid.resolution_m;
  for (const double x : {0.3, 2.5, 5.5}) {
    const octomap::OcTreeNode* under = back.search(float(x), 1.0f, float(-0.5 * r));
    const octomap::OcTreeNode* over = back.search(float(x), 1.0f, float(0.5 * r));
    ASSERT_TRUE(under && over);
    EXPECT_TRUE(back.isNodeOccupied(under));
    EXPECT_EQ(back.isNodeOccupied(over), cols.occupied(w.grid.cell_of({x, 1.0, 0.5 * r})));
  }
}

TEST_F(OctoMapFiles, ASceneItemPlacesTheMapAndSaysWhatUnknownSpaceIs) {
  octomap::OcTree tree = sample_tree(0.1, 6);
  write("maps/site.bt", bt_bytes(tree));
  const auto scene = write("s.yaml",
                           "map: {resolution_m: 0.1}\n"
                           "meshes:\n"
                           "  - {file: maps/site.bt, translation_m: [10, 0, 0], unknown: free}\n");
  const World w = load_world(scene.string());
  OctoMapReadOptions ro;
  ro.unknown = UnknownSpace::kFree;
  const OctoMap map = parse_octomap(bt_bytes(tree), "t", ro);
  ASSERT_EQ(w.blocks.size(), map.blocks.size());
  EXPECT_FLOAT_EQ(w.blocks[0].min_m.x(), map.blocks[0].min_m.x() + 10.0f);
  // On the tree's lattice, to a float's precision (blocks are floats).
  EXPECT_NEAR(std::remainder(w.grid.origin_m.x(), 0.1), 0.0, 1e-6);
  // Moved off the lattice, the grid follows the moved tree: each cell still one leaf.
  const auto moved = write("m.yaml",
                           "map: {resolution_m: 0.1}\n"
                           "meshes:\n"
                           "  - {file: maps/site.bt, translation_m: [0.03, -0.04, 0.01]}\n");
  const World m = load_world(moved.string());
  EXPECT_NEAR(std::remainder(m.grid.origin_m.x() - 0.03, 0.1), 0.0, 1e-6);
  EXPECT_NEAR(std::remainder(m.grid.origin_m.y() + 0.04, 0.1), 0.0, 1e-6);
  EXPECT_NEAR(std::remainder(m.grid.origin_m.z() - 0.01, 0.1), 0.0, 1e-6);
  const auto bad = write(
      "b.yaml", "map: {resolution_m: 0.1}\nmeshes:\n  - {file: maps/site.bt, unknown: maybe}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_world(bad.string()); },
                        {"b.yaml", "meshes[0].unknown", "maybe", "occupied or free"}));
  const auto rot = write(
      "r.yaml",
      "map: {resolution_m: 0.1}\nmeshes:\n  - {file: maps/site.bt, rotation_deg: [0, 0, 5]}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_world(rot.string()); }, {"r.yaml", "rotation_deg"}));
}

// The cells of `columns` as voxel-map blocks, one per run (what an OctoMap of them holds).
std::vector<VoxelBlock> blocks_of(const ColumnOccupancy& columns) {
  std::vector<VoxelBlock> out;
  const GridSpec& g = columns.spec();
  for (std::int32_t y = 0; y < columns.ny(); ++y) {
    for (std::int32_t x = 0; x < columns.nx(); ++x) {
      for (const ColumnRun& r : columns.column(x, y)) {
        const Vec3 lo = g.origin_m + g.resolution_m * Vec3(x, y, r.z_begin);
        const Vec3 hi = g.origin_m + g.resolution_m * Vec3(x + 1, y + 1, r.z_end);
        out.push_back({lo.cast<float>(), hi.cast<float>()});
      }
    }
  }
  return out;
}

// A ramp (`deg`, turned by `yaw_deg`), a one-cell kerb and rubble (one to three cells, at
// random) on a floor, at 5 cm: the ramp and the kerb voxelised from meshes, then all as
// voxel-map blocks (what an OctoMap of a scan of them holds).
struct RampMap {
  World mesh, map;
  RampSpec ramp;
};
RampMap ramp_map(double deg, double yaw_deg) {
  RampMap r;
  World& mesh = r.mesh;
  mesh.source = "ramp";
  mesh.floor = true;
  mesh.grid.resolution_m = 0.05;
  mesh.grid.size_cells = {140, 140, 40};
  r.ramp.origin_m = Vec3(1.5, 3.5, 0.0);
  r.ramp.length_m = 2.5;
  r.ramp.width_m = 2.5;
  r.ramp.height_m = r.ramp.length_m * std::tan(deg * std::numbers::pi / 180.0);
  r.ramp.yaw_deg = yaw_deg;
  mesh.add_part(make_ramp(r.ramp), "ramp");
  mesh.add_box(Vec3(6.0, 3.5, 0.025), Vec3(1.0, 5.0, 0.05), 0.0, "kerb");
  r.map.source = "ramp.bt";
  r.map.floor = true;
  r.map.grid = mesh.grid;
  r.map.blocks = blocks_of(voxelize_columns(mesh));
  std::mt19937 rng(std::uint32_t(deg + yaw_deg));
  for (int y = 125; y < 138; ++y) {
    for (int x = 100; x < 135; ++x) {
      const float h = 0.05f * float(1 + rng() % 3);
      r.map.blocks.push_back({Eigen::Vector3f(0.05f * float(x), 0.05f * float(y), 0.0f),
                              Eigen::Vector3f(0.05f * float(x + 1), 0.05f * float(y + 1), h)});
    }
  }
  return r;
}

TEST(OctoMapSlopes, ARampsStaircaseReadsAsItsSlopeAndAKerbStaysAStep) {
  // A ramp voxelised (as an OctoMap of a scan holds it) is flat cells rising a cell at a time;
  // read back, the tops beside each rise take the ramp's slope. A one-cell kerb beside it
  // (two levels, not three) and rubble (steps of two cells, no plane) keep flat tops.
  for (const double deg : {8.0, 11.0, 20.0, 30.0}) {
    for (const double yaw_deg : {0.0, 90.0, 30.0}) {
      const RampMap made = ramp_map(deg, yaw_deg);
      const World& mesh = made.mesh;
      const World& map = made.map;
      const RampSpec& ramp = made.ramp;
      const ColumnOccupancy c = voxelize_columns(map);
      ASSERT_TRUE(c == to_columns(voxelize(map))) << deg << " " << yaw_deg;
      const double yaw = yaw_deg * std::numbers::pi / 180.0;
      const auto top = [&](int x, int y) {
        return c.column(x, y).empty() ? 0 : int(c.column(x, y).back().z_end);
      };
      std::vector<double> errors;
      int rises = 0;
      for (int y = 1; y + 1 < c.ny(); ++y) {
        for (int x = 1; x + 1 < c.nx(); ++x) {
          if (c.column(x, y).empty()) continue;  // the floor: flat
          const int t = top(x, y);
          const bool rise = std::abs(top(x + 1, y) - t) == 1 || std::abs(top(x - 1, y) - t) == 1 ||
                            std::abs(top(x, y + 1) - t) == 1 || std::abs(top(x, y - 1) - t) == 1;
          if (!rise) continue;
          const Vec3 p = mesh.grid.origin_m + 0.05 * Vec3(x + 0.5, y + 0.5, 0.0) - ramp.origin_m;
          const double u = std::cos(yaw) * p.x() + std::sin(yaw) * p.y();
          const double v = -std::sin(yaw) * p.x() + std::cos(yaw) * p.y();
          const ColumnRun& r = c.column(x, y).back();
          if (p.x() + ramp.origin_m.x() > 5.0) {  // the kerb's and the rubble's
            EXPECT_EQ(r.top_slope_cdeg, 0) << deg << " " << yaw_deg << ": " << x << " " << y;
            continue;
          }
          // Well inside the ramp (a window clear of its sides, foot and brow).
          if (u < 0.5 || u > ramp.length_m - 0.5 || std::abs(v) > ramp.width_m / 2 - 0.5) continue;
          ++rises;
          EXPECT_LE(r.top_steepest_cdeg, 4500);
          errors.push_back(std::abs(r.top_slope_cdeg / 100.0 - deg));
        }
      }
      ASSERT_GT(rises, 20) << deg << " " << yaw_deg;
      std::sort(errors.begin(), errors.end());
      EXPECT_LT(errors[errors.size() / 2], 1.0) << deg << " " << yaw_deg;
      EXPECT_LT(errors[errors.size() * 9 / 10], 2.0) << deg << " " << yaw_deg;
      // From the foot (a kink the whole window fits no plane to) to near the brow (the wedge
      // ends in a cliff, whose edge cells are steep on a mesh too), four cells clear of the
      // sides: every one-cell rise has a sloped top on one side, so the planner drives it as
      // a slope.
      const auto sloped = [&](int x, int y) {
        return !c.column(x, y).empty() && c.column(x, y).back().top_slope_cdeg > 0;
      };
      int unsloped = 0, pairs = 0;
      for (int y = 1; y + 1 < c.ny(); ++y) {
        for (int x = 1; x + 1 < c.nx(); ++x) {
          const Vec3 p = mesh.grid.origin_m + 0.05 * Vec3(x + 0.5, y + 0.5, 0.0) - ramp.origin_m;
          const double u = std::cos(yaw) * p.x() + std::sin(yaw) * p.y();
          const double v = -std::sin(yaw) * p.x() + std::cos(yaw) * p.y();
          if (u < -0.2 || u > ramp.length_m - 0.15 || std::abs(v) > ramp.width_m / 2 - 0.2) {
            continue;
          }
          for (const auto& [dx, dy] : {std::pair{1, 0}, {0, 1}}) {
            if (std::abs(top(x + dx, y + dy) - top(x, y)) != 1) continue;
            ++pairs;
            unsloped += !sloped(x, y) && !sloped(x + dx, y + dy);
          }
        }
      }
      EXPECT_GT(pairs, 50) << deg << " " << yaw_deg;
      EXPECT_EQ(unsloped, 0) << deg << " " << yaw_deg;
    }
  }
}

TEST(OctoMapSlopes, ACropOfTheMapReadsTheSlopesTheWholeMapReads) {
  // A planner's window (a crop, not on the tiles) and the tiled voxeliser's windows see the
  // columns past their edge that the whole map's ramps see: the same runs and slopes.
  const RampMap r = ramp_map(20.0, 30.0);
  const ColumnOccupancy whole = voxelize_columns(r.map);
  TiledVoxelizer tiled(r.map);
  for (const auto& [x0, y0, w, h] : {std::array{37, 50, 23, 19}, std::array{0, 0, 70, 90},
                                     std::array{60, 61, 5, 7}, std::array{100, 120, 40, 20}}) {
    GridSpec crop = r.map.grid;
    crop.origin_m += 0.05 * Vec3(x0, y0, 0);
    crop.size_cells = {w, h, crop.size_cells[2]};
    const ColumnOccupancy part = voxelize_columns(r.map, crop, nullptr);
    const ColumnOccupancy window = tiled.voxelize(crop, nullptr);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto a = whole.column(x0 + x, y0 + y);
        ASSERT_TRUE(std::ranges::equal(a, part.column(x, y))) << x0 + x << " " << y0 + y;
        ASSERT_TRUE(std::ranges::equal(a, window.column(x, y))) << x0 + x << " " << y0 + y;
      }
    }
  }
}

TEST(OctoMap, HostileFilesAreRefusedWithTheirFault) {
  octomap::OcTree tree = sample_tree(0.1, 7);
  const std::string bt = bt_bytes(tree), ot = ot_bytes(tree);
  const std::size_t data = bt.find("data\n") + 5;
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(bt.substr(0, bt.size() - 7), "m.bt"); },
                        {"m.bt", "ends inside node", "truncated"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(ot.substr(0, ot.size() - 3), "m.ot"); },
                        {"m.ot", "ends inside node"}));
  // liboctomap's reader recurses on these bytes without a bound (a megabyte of them crashes it).
  const std::string deep = bt.substr(0, data) + std::string(1 << 16, '\xff');
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(deep, "deep.bt"); },
                        {"deep.bt", "below the tree's 16 levels"}));
  std::string sized = bt;
  sized.replace(sized.find("size "), 5, "size 1");
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(sized, "s.bt"); }, {"s.bt", "header says size"}));
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap("solid cube\n", "x.bt"); },
                        {"x.bt", "not an OctoMap file"}));
  std::string res = bt;
  res.replace(res.find("res "), 4, "res -");
  EXPECT_TRUE(
      FailsWith([&] { (void)parse_octomap(res, "r.bt"); }, {"r.bt", "res = -", "[0.0001, 100]"}));
  std::string typed = ot;
  typed.replace(typed.find("id OcTree"), 9, "id CountingOcTree");
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(typed, "c.ot"); },
                        {"c.ot", "tree type 'CountingOcTree'", "cannot be read"}));
  EXPECT_TRUE(FailsWith(
      [&] { (void)parse_octomap("# Octomap OcTree binary file\nid OcTree\nres 0.1\n", "h.bt"); },
      {"h.bt", "without a 'data' line"}));
  // A tree whose every leaf is unknown has nothing to fit a map to.
  const std::string empty =
      "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n" + std::string(2, '\0');
  EXPECT_TRUE(FailsWith([&] { (void)parse_octomap(empty, "e.bt"); }, {"e.bt", "no known leaf"}));
}

}  // namespace
}  // namespace groundstar::worlds
