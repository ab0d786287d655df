#include "groundstar/worlds/builtin_scenes.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/common/rng.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::worlds {
namespace {

using Rng = SplitMix64;

// Boxes in whole cells: [x0, x1) x [y0, y1) x [0, h).
struct CellBox {
  int x0, y0, x1, y1, h;
};

constexpr int kPaperCells = 128;
constexpr double kPaperResolution = 0.5;
// The paper robot climbs up to 3 cells (1.5 m); "low" boxes are within that, "tall" ones
// are at least 8 cells so the height penalty and the step limit both rule them out.
constexpr int kLowMin = 1, kLowMax = 3, kTallMin = 8, kTallMax = 40;
constexpr std::array<int, 2> kStartCell{4, 60};
constexpr std::array<int, 2> kGoalCell{123, 67};

bool near_xy(const CellBox& b, const std::array<int, 2>& p, int margin) {
  return p[0] >= b.x0 - margin && p[0] < b.x1 + margin && p[1] >= b.y0 - margin &&
         p[1] < b.y1 + margin;
}

CellBox random_box(Rng& rng, int x_lo, int x_hi, int height) {
  const int w = rng.uniform(4, 14), d = rng.uniform(4, 14);
  const int x0 = rng.uniform(x_lo, std::max(x_lo, x_hi - w));
  const int y0 = rng.uniform(0, kPaperCells - d);
  return {x0, y0, x0 + w, y0 + d, height};
}

World paper_world(const std::string& name, const std::vector<CellBox>& boxes) {
  World w;
  w.name = name;
  w.source = "builtin:" + name;
  w.grid.origin_m = Vec3::Zero();
  w.grid.resolution_m = kPaperResolution;
  w.grid.size_cells = {kPaperCells, kPaperCells, kPaperCells};
  w.floor = true;
  w.vehicle = "paper-robot";
  const double r = kPaperResolution;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const CellBox& b = boxes[i];
    BoxSpec spec;
    spec.size_m = Vec3(b.x1 - b.x0, b.y1 - b.y0, b.h) * r;
    spec.center_m = Vec3(b.x0 + b.x1, b.y0 + b.y1, b.h) * (0.5 * r);
    w.add_part(make_box(spec), w.source + " box " + std::to_string(i));
    w.boxes.push_back({spec.center_m, spec.size_m / 2, 0.0});
  }
  w.start_m = Vec3((kStartCell[0] + 0.5) * r, (kStartCell[1] + 0.5) * r, 0.0);
  w.goal_m = Vec3((kGoalCell[0] + 0.5) * r, (kGoalCell[1] + 0.5) * r, 0.0);
  return w;
}

// Scenario 1: 47 tall boxes scattered over the map, none climbable, kept 6 cells clear of
// start and goal. The best route weaves between them on the floor and never climbs.
World paper_s1(std::uint64_t seed) {
  Rng rng(seed * 1000003u + 1u);
  std::vector<CellBox> boxes;
  while (boxes.size() < 47) {
    CellBox b = random_box(rng, 0, kPaperCells, rng.uniform(kTallMin, kTallMax));
    if (near_xy(b, kStartCell, 6) || near_xy(b, kGoalCell, 6)) continue;
    boxes.push_back(b);
  }
  return paper_world("paper-s1", boxes);
}

// Scenario 2: 78 boxes. A barrier six cells thick crosses the whole map at x in [60, 66):
// tall boxes with three gaps, each gap plugged by a low box, so every route to the goal
// climbs over one low box. The other boxes are scattered on both sides (tall and low),
// outside the band x in [54, 72) so the plugs stay reachable, and clear of start and goal.
World paper_s2(std::uint64_t seed) {
  Rng rng(seed * 1000003u + 2u);
  std::vector<CellBox> boxes;
  constexpr int kBarrierX0 = 60, kBarrierX1 = 66;
  // Gap centres spread over the width; each gap 6..10 cells wide.
  const int gaps[3] = {rng.uniform(12, 30), rng.uniform(52, 76), rng.uniform(98, 116)};
  int y = 0;
  for (int g : gaps) {
    const int width = rng.uniform(6, 10);
    const int gy0 = g - width / 2, gy1 = gy0 + width;
    // Tall boxes from y up to the gap, 8..20 cells long each.
    while (y < gy0) {
      const int len = std::min(gy0 - y, rng.uniform(8, 20));
      boxes.push_back({kBarrierX0, y, kBarrierX1, y + len, rng.uniform(16, kTallMax)});
      y += len;
    }
    boxes.push_back({kBarrierX0, gy0, kBarrierX1, gy1, rng.uniform(2, kLowMax)});
    y = gy1;
  }
  while (y < kPaperCells) {
    const int len = std::min(kPaperCells - y, rng.uniform(8, 20));
    boxes.push_back({kBarrierX0, y, kBarrierX1, y + len, rng.uniform(16, kTallMax)});
    y += len;
  }
  while (boxes.size() < 78) {
    const bool low = rng.uniform(0, 9) < 4;
    const int h = low ? rng.uniform(kLowMin, kLowMax) : rng.uniform(kTallMin, kTallMax);
    const bool west = rng.uniform(0, 1) == 0;
    CellBox b = west ? random_box(rng, 0, 54, h) : random_box(rng, 72, kPaperCells, h);
    if (near_xy(b, kStartCell, 6) || near_xy(b, kGoalCell, 6)) continue;
    boxes.push_back(b);
  }
  return paper_world("paper-s2", boxes);
}

}  // namespace

std::vector<std::string> builtin_scene_names() { return {"paper-s1", "paper-s2"}; }

bool is_builtin_scene(std::string_view name) {
  const auto names = builtin_scene_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

World builtin_scene(std::string_view name, const BuiltinOptions& options) {
  if (name == "paper-s1") return paper_s1(options.seed);
  if (name == "paper-s2") return paper_s2(options.seed);
  std::string known;
  for (const auto& n : builtin_scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown built-in scene '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace groundstar::worlds
