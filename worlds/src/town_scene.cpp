// town-1km: a seeded kilometre of streets and city blocks where the planning resolution
// matters. Kerbs of 0.04-0.15 m are under one 0.2 m cell, so only a fine map tells the kerb
// a vehicle climbs from the one it must go round by a dropped kerb.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/common/rng.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::worlds {
namespace {

constexpr double kKerbsM[] = {0.04, 0.06, 0.08, 0.10, 0.12, 0.15};
constexpr double kDroppedKerbDeg = 6.0;  // dropped kerbs: a gentle ramp
constexpr double kDroppedKerbWidthM = 3.0;
constexpr double kTerraceM = 1.5;  // about; a whole number of stair steps above the kerb
constexpr double kStairRiseM = 0.15, kStairDepthM = 0.3, kStairWidthM = 4.0;
constexpr double kTerraceInsetM = 12.0;
constexpr double kBuildingInsetM = 2.0;
constexpr double kWallHeightM = 0.5, kWallThicknessM = 0.3, kWallOpeningM = 12.0;
constexpr double kBollardM = 0.25, kBollardHeightM = 1.0;
constexpr double kPlanterHeightM = 0.4, kPlanterThicknessM = 0.5;
constexpr double kDeckBottomM = 4.0, kDeckThicknessM = 0.5, kDeckWidthM = 5.0;
constexpr double kDeckRampDeg = 12.0;

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Uniform in [lo, hi] from the generator.
double uniform(SplitMix64& rng, double lo, double hi) {
  return lo + (hi - lo) * double(rng.next() >> 11) * (1.0 / 9007199254740992.0);
}

void check_spec(const TownSceneSpec& s) {
  const auto fail = [](const char* field, double v, const char* rule) {
    throw InputError(std::string("town scene: ") + field + " = " + num(v) + ": must be " + rule);
  };
  if (!(s.size_m >= 200.0 && s.size_m <= 4000.0)) fail("size_m", s.size_m, "in [200, 4000]");
  if (!(s.resolution_m >= 0.01 && s.resolution_m <= 2.0)) {
    fail("resolution_m", s.resolution_m, "in [0.01, 2]");
  }
  if (!(s.height_m >= 8.0 && s.height_m <= 200.0)) fail("height_m", s.height_m, "in [8, 200]");
}

// The layout: every decision drawn from the seed, in a fixed order.
TownLandmarks layout(const TownSceneSpec& s) {
  check_spec(s);
  TownLandmarks l;
  l.block_pitch_m = kTownBlockPitchM;
  l.street_width_m = kTownStreetM;
  const int n = int(std::floor(s.size_m / l.block_pitch_m + 1e-9));
  l.blocks_per_side = n;
  SplitMix64 rng(s.seed * 0x2545F4914F6CDD1Dull + 0x7A0B);
  const double half_street = 0.5 * l.street_width_m;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      TownBlock b;
      b.min_m =
          Eigen::Vector2d(i * l.block_pitch_m + half_street, j * l.block_pitch_m + half_street);
      b.max_m = Eigen::Vector2d((i + 1) * l.block_pitch_m - half_street,
                                (j + 1) * l.block_pitch_m - half_street);
      const int roll = rng.uniform(0, 99);
      b.kind = roll < 50   ? TownBlock::kBuilding
               : roll < 85 ? TownBlock::kSquare
                           : TownBlock::kTerrace;
      b.kerb_m = kKerbsM[rng.uniform(0, 5)];
      b.height_m = uniform(rng, 8.0, std::min(30.0, s.height_m - 2.0));
      b.bollard_gap_m = rng.uniform(0, 1) == 0 ? 0.6 : 1.2;
      b.ramp_deg = uniform(rng, 10.0, 25.0);
      b.planters = rng.uniform(1, 4);
      l.blocks.push_back(b);
    }
  }
  // The bridge joins two squares across the street between them, the street passing under.
  const int bi = std::clamp(n / 2, 1, n - 1), bj = std::clamp(n / 2 - 1, 0, n - 1);
  l.blocks[std::size_t(bj * n + bi - 1)].kind = TownBlock::kSquare;
  l.blocks[std::size_t(bj * n + bi)].kind = TownBlock::kSquare;
  const double street_x = bi * l.block_pitch_m;
  const double deck_y = 0.5 * (l.blocks[std::size_t(bj * n + bi)].min_m.y() +
                               l.blocks[std::size_t(bj * n + bi)].max_m.y()) +
                        0.25 * l.block_pitch_m;  // clear of the square's middle wall
  l.bridge_deck_center_m = Vec3(street_x, deck_y, kDeckBottomM + 0.5 * kDeckThicknessM);
  l.bridge_deck_size_m = Vec3(l.street_width_m + 12.0, kDeckWidthM, kDeckThicknessM);
  l.bridge_blocks = {bj * n + bi - 1, bj * n + bi};
  return l;
}

void box(World& w, const Vec3& lo, const Vec3& hi, const std::string& what) {
  w.add_box(0.5 * (lo + hi), hi - lo, 0.0, w.source + " " + what);
}

// A ramp of `height_m` rising at `deg` toward `to` (the edge it meets, its midpoint) along
// the unit axis direction `dir` (+-x or +-y), standing on z = base_m.
void ramp_to(World& w, const Vec3& to, const Eigen::Vector2d& dir, double height_m, double deg,
             double width_m, const std::string& what) {
  RampSpec r;
  r.length_m = height_m / std::tan(deg * std::numbers::pi / 180.0);
  r.width_m = width_m;
  r.height_m = height_m;
  r.origin_m = to - r.length_m * Vec3(dir.x(), dir.y(), 0.0);
  r.yaw_deg = std::atan2(dir.y(), dir.x()) * 180.0 / std::numbers::pi;
  w.add_part(make_ramp(r), w.source + " " + what);
}

// Dropped kerbs in the middle of each side of a raised block: from the street up onto it.
void dropped_kerbs(World& w, const TownBlock& b, const std::string& name) {
  const Eigen::Vector2d c = 0.5 * (b.min_m + b.max_m);
  ramp_to(w, Vec3(b.min_m.x(), c.y(), 0.0), {1, 0}, b.kerb_m, kDroppedKerbDeg, kDroppedKerbWidthM,
          name + " dropped kerb west");
  ramp_to(w, Vec3(b.max_m.x(), c.y(), 0.0), {-1, 0}, b.kerb_m, kDroppedKerbDeg, kDroppedKerbWidthM,
          name + " dropped kerb east");
  ramp_to(w, Vec3(c.x(), b.min_m.y(), 0.0), {0, 1}, b.kerb_m, kDroppedKerbDeg, kDroppedKerbWidthM,
          name + " dropped kerb south");
  ramp_to(w, Vec3(c.x(), b.max_m.y(), 0.0), {0, -1}, b.kerb_m, kDroppedKerbDeg, kDroppedKerbWidthM,
          name + " dropped kerb north");
}

void add_square(World& w, const TownBlock& b, SplitMix64& rng, const std::string& name) {
  const Eigen::Vector2d c = 0.5 * (b.min_m + b.max_m);
  const double k = b.kerb_m;
  // A low wall across the middle (east-west), open in its middle, where bollards stand.
  const double y0 = c.y() - 0.5 * kWallThicknessM, y1 = c.y() + 0.5 * kWallThicknessM;
  box(w, Vec3(b.min_m.x() + 1.0, y0, k), Vec3(c.x() - 0.5 * kWallOpeningM, y1, k + kWallHeightM),
      name + " wall west");
  box(w, Vec3(c.x() + 0.5 * kWallOpeningM, y0, k), Vec3(b.max_m.x() - 1.0, y1, k + kWallHeightM),
      name + " wall east");
  const double step = kBollardM + b.bollard_gap_m;
  const int count = int(std::floor((kWallOpeningM - b.bollard_gap_m) / step));
  const double x_first = c.x() - 0.5 * (count * step - b.bollard_gap_m) + 0.5 * kBollardM;
  for (int i = 0; i < count; ++i) {
    const double x = x_first + i * step;
    box(w, Vec3(x - 0.5 * kBollardM, c.y() - 0.5 * kBollardM, k),
        Vec3(x + 0.5 * kBollardM, c.y() + 0.5 * kBollardM, k + kBollardHeightM),
        name + " bollard " + std::to_string(i + 1));
  }
  // Planters: low walls lying about the square, clear of the middle wall and the edges.
  for (int i = 0; i < b.planters; ++i) {
    const double len = uniform(rng, 6.0, 20.0);
    const bool along_x = rng.uniform(0, 1) == 0;
    const double half_x = along_x ? 0.5 * len : 0.5 * kPlanterThicknessM;
    const double half_y = along_x ? 0.5 * kPlanterThicknessM : 0.5 * len;
    const double px = uniform(rng, b.min_m.x() + 6.0 + half_x, b.max_m.x() - 6.0 - half_x);
    const bool south = rng.uniform(0, 1) == 0;
    const double py = south ? uniform(rng, b.min_m.y() + 6.0 + half_y, c.y() - 4.0 - half_y)
                            : uniform(rng, c.y() + 4.0 + half_y, b.max_m.y() - 6.0 - half_y);
    box(w, Vec3(px - half_x, py - half_y, k), Vec3(px + half_x, py + half_y, k + kPlanterHeightM),
        name + " planter " + std::to_string(i + 1));
  }
}

void add_terrace(World& w, const TownBlock& b, const std::string& name) {
  const Eigen::Vector2d lo = b.min_m.array() + kTerraceInsetM,
                        hi = b.max_m.array() - kTerraceInsetM;
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const int steps = std::max(1, int(std::lround((kTerraceM - b.kerb_m) / kStairRiseM)));
  const double top = b.kerb_m + steps * kStairRiseM;
  box(w, Vec3(lo.x(), lo.y(), b.kerb_m), Vec3(hi.x(), hi.y(), top), name + " terrace");
  // Stairs up its west side, a ramp up its south side.
  StairsSpec st;
  st.steps = steps;
  st.step_height_m = kStairRiseM;
  st.step_depth_m = kStairDepthM;
  st.width_m = kStairWidthM;
  st.origin_m = Vec3(lo.x() - steps * kStairDepthM, c.y(), b.kerb_m);
  w.add_part(make_stairs(st), w.source + " " + name + " stairs");
  ramp_to(w, Vec3(c.x(), lo.y(), b.kerb_m), {0, 1}, top - b.kerb_m, b.ramp_deg, 3.0,
          name + " ramp");
}

}  // namespace

TownLandmarks town_landmarks(const TownSceneSpec& spec) { return layout(spec); }

World make_town_scene(const TownSceneSpec& spec) {
  const TownLandmarks l = layout(spec);
  World w;
  w.name = spec.size_m == 1000.0 ? "town-1km" : "town-" + num(spec.size_m) + "m";
  w.source = "builtin:" + w.name;
  w.grid.origin_m = Vec3::Zero();
  w.grid.resolution_m = spec.resolution_m;
  const auto cells = [&](double m) {
    return std::int32_t(std::ceil(m / spec.resolution_m - 1e-9));
  };
  w.grid.size_cells = {cells(spec.size_m), cells(spec.size_m), cells(spec.height_m)};
  w.floor = true;  // the streets
  w.vehicle = "ugv-small";
  // As on terrain-1km: a kilometre of optimal search expands a wide band; w = 1.1 bounds the
  // cost at 1.1 x the optimum.
  w.planner_yaml = "heuristic_weight: 1.1\n";
  SplitMix64 rng(spec.seed * 0x9E3779B97F4A7C15ull + 0x5EED);
  for (std::size_t i = 0; i < l.blocks.size(); ++i) {
    const TownBlock& b = l.blocks[i];
    const std::string name = "block " + std::to_string(i);
    if (b.kind == TownBlock::kBuilding) {
      box(w, Vec3(b.min_m.x() + kBuildingInsetM, b.min_m.y() + kBuildingInsetM, 0.0),
          Vec3(b.max_m.x() - kBuildingInsetM, b.max_m.y() - kBuildingInsetM, b.height_m),
          name + " building");
      continue;
    }
    // Squares and terraces stand on a kerbed slab, with dropped kerbs to drive onto it.
    box(w, Vec3(b.min_m.x(), b.min_m.y(), 0.0), Vec3(b.max_m.x(), b.max_m.y(), b.kerb_m),
        name + " kerb");
    dropped_kerbs(w, b, name);
    if (b.kind == TownBlock::kSquare) {
      add_square(w, b, rng, name);
    } else {
      add_terrace(w, b, name);
    }
  }
  // The bridge: a deck over the street between its two squares, a ramp up to it in each.
  const Vec3& dc = l.bridge_deck_center_m;
  const Vec3& ds = l.bridge_deck_size_m;
  box(w, dc - 0.5 * ds, dc + 0.5 * ds, "bridge deck");
  const double deck_top = dc.z() + 0.5 * ds.z();
  for (const int side : {0, 1}) {
    const TownBlock& b = l.blocks[std::size_t(l.bridge_blocks[std::size_t(side)])];
    const double end_x = side == 0 ? dc.x() - 0.5 * ds.x() : dc.x() + 0.5 * ds.x();
    ramp_to(w, Vec3(end_x, dc.y(), b.kerb_m), {side == 0 ? 1.0 : -1.0, 0.0}, deck_top - b.kerb_m,
            kDeckRampDeg, kDeckWidthM, side == 0 ? "bridge ramp west" : "bridge ramp east");
  }
  const double inset = 0.25 * kTownStreetM;
  w.start_m = Vec3(inset, inset, 0.0);
  w.goal_m = Vec3(spec.size_m - inset, spec.size_m - inset, 0.0);
  return w;
}

}  // namespace groundstar::worlds
