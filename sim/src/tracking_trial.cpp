// The tracking trial behind measure_tracking_error: how far the controller lets the outline
// stray from the poses a heading-aware plan gives it.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "groundstar/planner/heading.hpp"
#include "groundstar/sim/calibration.hpp"
#include "groundstar/sim/simulation.hpp"

namespace groundstar::sim {
namespace {

constexpr double kNearPivotM = 0.1;

}  // namespace

planner::DrapedPath tracking_course() {
  // Headings along the course (degrees) and the length of each leg (metres): straight runs
  // joined by turns in place of 90, 135 and 45 degrees both ways, and a run of bends under
  // the pivot threshold (0.1 rad each), which the controller drives as a curve.
  struct Leg {
    double heading_deg, length_m;
  };
  const std::array<Leg, 12> legs = {{{0, 5.0},
                                     {90, 3.0},
                                     {0, 3.0},
                                     {5.7, 0.6},
                                     {11.5, 0.6},
                                     {5.7, 0.6},
                                     {0, 0.6},
                                     {-5.7, 0.6},
                                     {135, 3.0},
                                     {90, 2.0},
                                     {180, 3.0},
                                     {135, 2.0}}};
  planner::DrapedPath p;
  p.points.push_back(Vec3::Zero());
  for (const Leg& l : legs) {
    const double th = l.heading_deg * std::numbers::pi / 180.0;
    p.points.push_back(p.points.back() + l.length_m * Vec3(std::cos(th), std::sin(th), 0.0));
  }
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    p.length_m += (p.points[i] - p.points[i - 1]).norm();
  }
  p.headings_rad = planner::path_headings(p);
  p.pivots = planner::find_pivots(p, planner::HeadingParams{}.pivot_min_rad);
  return p;
}

TrackingError measure_tracking_error(const vehicles::VehicleSpec& vehicle,
                                     const SimParams& params) {
  const planner::DrapedPath course = tracking_course();
  worlds::World floor;
  floor.name = "tracking trial";
  floor.source = "builtin:tracking-trial";
  floor.floor = true;
  Simulation sim(floor, vehicle, MissionPath::from_draped(course), params);
  // The outline's corners in the body frame, and the course as arc lengths.
  const double hl = 0.5 * vehicle.outline_length_m(), hw = 0.5 * vehicle.outline_width_m();
  const std::array<Eigen::Vector2d, 4> corners = {Eigen::Vector2d(hl, hw), Eigen::Vector2d(hl, -hw),
                                                  Eigen::Vector2d(-hl, hw),
                                                  Eigen::Vector2d(-hl, -hw)};
  std::vector<double> s(course.points.size(), 0.0);
  for (std::size_t i = 1; i < s.size(); ++i) {
    s[i] = s[i - 1] + (course.points[i] - course.points[i - 1]).norm();
  }
  const auto rotate = [](double th, const Eigen::Vector2d& c) {
    return Eigen::Vector2d(std::cos(th) * c.x() - std::sin(th) * c.y(),
                           std::sin(th) * c.x() + std::cos(th) * c.y());
  };
  std::vector<double> off;
  while (sim.tick()) {
    const SimState& st = sim.state();
    // Not driving (stopping for a turn in place, or turning): the plan's heading there is
    // every one between the two legs, which the turn's own sweep covers.
    if (st.time_s < params.settle_time_s || st.cmd_speed_m_s == 0.0) continue;
    const auto it = std::upper_bound(s.begin(), s.end(), st.progress_m);
    const std::size_t k = std::min<std::size_t>(
        it == s.begin() ? 0 : std::size_t(it - s.begin()) - 1, course.points.size() - 2);
    const double t = std::clamp((st.progress_m - s[k]) / (s[k + 1] - s[k]), 0.0, 1.0);
    const Eigen::Vector2d planned =
        (course.points[k] + t * (course.points[k + 1] - course.points[k])).head<2>();
    // The planned headings there: the leg's, and at a turn in place every one it turns
    // through (the vehicle arrives a tick before it starts turning).
    std::vector<double> headings{course.headings_rad[k]};
    for (const planner::Pivot& pv : course.pivots) {
      if (std::abs(pv.at_m - st.progress_m) > kNearPivotM) continue;
      const double turn = std::remainder(pv.to_rad - pv.from_rad, 2.0 * std::numbers::pi);
      for (int i = 0; i <= 8; ++i) headings.push_back(pv.from_rad + turn * i / 8.0);
    }
    const Eigen::Vector2d at = st.chassis.position_m.head<2>();
    double best = std::numeric_limits<double>::infinity();
    for (const double th : headings) {
      double worst = 0.0;
      for (const Eigen::Vector2d& c : corners) {
        worst = std::max(worst, (at + rotate(st.yaw_rad, c) - planned - rotate(th, c)).norm());
      }
      best = std::min(best, worst);
    }
    off.push_back(best);
  }
  TrackingError e;
  const MissionReport report = sim.report();
  e.outcome = report.outcome;
  e.sim_time_s = report.sim_time_s;
  e.course_m = course.length_m;
  e.samples = off.size();
  if (off.empty()) return e;
  double sq = 0.0;
  for (const double d : off) sq += d * d;
  e.rms_m = std::sqrt(sq / double(off.size()));
  std::vector<double> sorted = off;
  std::sort(sorted.begin(), sorted.end());
  e.p95_m = sorted[std::min(sorted.size() - 1, std::size_t(0.95 * double(sorted.size())))];
  e.max_m = sorted.back();
  return e;
}

}  // namespace groundstar::sim
