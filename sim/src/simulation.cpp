#include "groundstar/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/sim/controller.hpp"
#include "groundstar/sim/replay.hpp"
#include "groundstar/worlds/columns.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "physics_world.hpp"
#include "vehicle_model.hpp"

namespace groundstar::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Where the vehicle first faces: along the path's first stretch of at least 0.3 m.
// Turning in place by this much (radians) counts as progress for the stuck detector.
constexpr double kStuckTurnRad = 0.1;

double initial_yaw(const std::vector<Vec3>& pts) {
  for (const Vec3& p : pts) {
    const Eigen::Vector2d d = p.head<2>() - pts.front().head<2>();
    if (d.norm() >= 0.3) return std::atan2(d.y(), d.x());
  }
  const Eigen::Vector2d d = pts.back().head<2>() - pts.front().head<2>();
  return d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
}

// A climb counts as made when every wheel's hub rose to at least this share of the planned
// height above the surface the climb starts from. Planned heights are whole cells, so the
// real step may be up to a cell lower than planned.
constexpr double kClimbedShare = 0.4;

// A drop counts as made when every wheel went down at least this share of its height.
constexpr double kDroppedShare = 0.4;

struct DropTrack {
  bool entered = false, exited = false;
  double t_enter = 0.0;
  double top_z = 0.0;           // surface height where the drop starts (from the path)
  std::vector<double> hub_low;  // per wheel: lowest hub z in the window
  DropVerdict verdict;

  // Wheels' smallest descent below the top surface (hubs rest a radius above it).
  double descent(double wheel_radius) const {
    if (hub_low.empty()) return 0.0;
    return std::max(0.0, top_z + wheel_radius - *std::max_element(hub_low.begin(), hub_low.end()));
  }
  bool made() const { return verdict.achieved_m >= kDroppedShare * verdict.planned_height_m; }
};

struct ClimbTrack {
  bool entered = false, exited = false;
  double t_enter = 0.0;
  double base_z = 0.0;          // surface height where the climb starts (from the path)
  std::vector<double> hub_top;  // per wheel: highest hub z in the window
  ClimbVerdict verdict;

  // Wheels' lowest peak rise above the base surface (hubs rest a radius above it).
  double rise(double wheel_radius) const {
    if (hub_top.empty()) return 0.0;
    return std::max(0.0, *std::min_element(hub_top.begin(), hub_top.end()) - base_z - wheel_radius);
  }
  bool made() const {
    return verdict.achieved_height_m >= kClimbedShare * verdict.planned_height_m;
  }
};

const char* kTelemetryHeader =
    "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,speed_m_s,progress_m,cross_track_m,"
    "cmd_speed_m_s,cmd_curvature_1_m,left_wheel_cmd_rad_s,right_wheel_cmd_rad_s,"
    "max_torque_nm,max_slip,climb,chassis_contact\n";

}  // namespace

std::string_view to_string(MissionOutcome o) {
  switch (o) {
    case MissionOutcome::kReached:
      return "reached";
    case MissionOutcome::kStuck:
      return "stuck";
    case MissionOutcome::kTipped:
      return "tipped";
    case MissionOutcome::kFell:
      return "fell";
    case MissionOutcome::kOffPath:
      return "off_path";
    case MissionOutcome::kTimeout:
      return "timeout";
    case MissionOutcome::kUnstable:
      return "unstable";
  }
  return "unknown";
}

std::string_view to_string(ClimbOutcome o) {
  switch (o) {
    case ClimbOutcome::kClimbed:
      return "climbed";
    case ClimbOutcome::kFailed:
      return "failed";
    case ClimbOutcome::kBypassed:
      return "bypassed";
    case ClimbOutcome::kNotReached:
      return "not_reached";
  }
  return "unknown";
}

std::string_view to_string(DropOutcome o) {
  switch (o) {
    case DropOutcome::kSurvived:
      return "survived";
    case DropOutcome::kTipped:
      return "tipped";
    case DropOutcome::kFell:
      return "fell";
    case DropOutcome::kFailed:
      return "failed";
    case DropOutcome::kBypassed:
      return "bypassed";
    case DropOutcome::kNotReached:
      return "not_reached";
  }
  return "unknown";
}

MissionPath MissionPath::from_draped(const planner::DrapedPath& path) {
  MissionPath m;
  m.points = path.points;
  for (const planner::Climb& c : path.climbs) m.climbs.push_back({c.at_m, c.height_m});
  for (const planner::Drop& d : path.drops) m.drops.push_back({d.at_m, d.height_m});
  for (const planner::Pivot& p : path.pivots) m.pivots.push_back({p.at_m, p.to_rad});
  m.face_lead_m = path.face_lead_m;
  return m;
}

namespace {

// The cells (ix, iy) of a lattice of `cell_m` rectangles from `origin` (nx x ny of them) that a
// segment of the path (x-y) may come within `radius_m` of, with the segment's index: sorted
// by cell, then segment. A superset (each segment's box per row of cells), but work and memory
// follow the path's length, never its bounding box (a kilometre's diagonal is not its square).
struct LatticeHit {
  std::int32_t iy, ix;
  std::uint32_t segment;
  auto operator<=>(const LatticeHit&) const = default;
};

std::vector<LatticeHit> lattice_cells_near(const std::vector<Vec3>& path,
                                           const Eigen::Vector2d& origin,
                                           const Eigen::Vector2d& cell_m, std::int32_t nx,
                                           std::int32_t ny, double radius_m) {
  std::vector<LatticeHit> out;
  const auto index = [&](double v, int k, std::int32_t n) {
    return std::int32_t(std::clamp(std::floor((v - origin[k]) / cell_m[k]), -1.0, double(n)));
  };
  for (std::size_t i = 0; i < std::max<std::size_t>(path.size(), 2) - 1; ++i) {
    const Eigen::Vector2d a = path[i].head<2>();
    const Eigen::Vector2d b = path[std::min(i + 1, path.size() - 1)].head<2>();
    const std::int32_t iy0 = std::max(0, index(std::min(a.y(), b.y()) - radius_m, 1, ny));
    const std::int32_t iy1 = std::min(ny - 1, index(std::max(a.y(), b.y()) + radius_m, 1, ny));
    for (std::int32_t iy = iy0; iy <= iy1; ++iy) {
      // The part of the segment within radius_m of this row, in y: its x extent.
      const double y0 = origin.y() + cell_m.y() * iy - radius_m;
      const double y1 = y0 + cell_m.y() + 2 * radius_m;
      double t0 = 0.0, t1 = 1.0;
      if (b.y() != a.y()) {
        const double u = (y0 - a.y()) / (b.y() - a.y()), v = (y1 - a.y()) / (b.y() - a.y());
        t0 = std::max(0.0, std::min(u, v));
        t1 = std::min(1.0, std::max(u, v));
        if (t0 > t1) continue;
      }
      const double xa = a.x() + t0 * (b.x() - a.x()), xb = a.x() + t1 * (b.x() - a.x());
      const std::int32_t ix0 = std::max(0, index(std::min(xa, xb) - radius_m, 0, nx));
      const std::int32_t ix1 = std::min(nx - 1, index(std::max(xa, xb) + radius_m, 0, nx));
      for (std::int32_t ix = ix0; ix <= ix1; ++ix) out.push_back({iy, ix, std::uint32_t(i)});
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The surface of the cells a world's clouds and voxel maps mark within `radius_m` of the path
// (columns whose centre lies that close): what the vehicle can reach before it is off the
// path. Built tile by tile along the route (each tile voxelised with a column around it, so
// its sides meet its neighbours'), welded into one mesh: memory grows with the route, never
// with the map's extent. Empty for a world whose geometry is all triangles.
worlds::TriangleMesh cell_surface_near(const worlds::World& world, const std::vector<Vec3>& path,
                                       double radius_m) {
  if (!world.has_cell_geometry() || path.empty()) return {};
  const worlds::GridSpec& g = world.grid;
  const double res = g.resolution_m;
  constexpr std::int32_t kTile = worlds::TiledVoxelizer::kTileColumns;
  const std::int32_t nx = g.size_cells[0], ny = g.size_cells[1];
  // A tile takes the segments that reach its column of halo too (half a cell past its edge,
  // a centre at most another half cell on): the halo's open columns are those of the tile
  // next door, so the side faces between them agree.
  const std::vector<LatticeHit> hits =
      lattice_cells_near(path, g.origin_m.head<2>(), Eigen::Vector2d(kTile * res, kTile * res),
                         (nx + kTile - 1) / kTile, (ny + kTile - 1) / kTile, radius_m + 1.5 * res);
  worlds::VoxelizeOptions vo;
  vo.meshes = false;  // the world's triangles are in the physics already
  vo.threads = 1;     // a run's work stays on its own thread (sweeps run many)
  worlds::TiledVoxelizer voxels(world, vo, std::size_t{32} << 20);
  worlds::CellSurface surface(g);
  for (std::size_t h = 0; h < hits.size();) {
    std::size_t end = h + 1;
    while (end < hits.size() && hits[end].iy == hits[h].iy && hits[end].ix == hits[h].ix) ++end;
    // The tile's columns, and one more each way where the grid has them.
    const std::int32_t x0 = hits[h].ix * kTile, y0 = hits[h].iy * kTile;
    const std::int32_t x1 = std::min(nx, x0 + kTile), y1 = std::min(ny, y0 + kTile);
    const std::int32_t cx0 = std::max(0, x0 - 1), cy0 = std::max(0, y0 - 1);
    const std::int32_t cx1 = std::min(nx, x1 + 1), cy1 = std::min(ny, y1 + 1);
    worlds::GridSpec crop = g;
    crop.origin_m.x() += res * cx0;
    crop.origin_m.y() += res * cy0;
    crop.size_cells[0] = cx1 - cx0;
    crop.size_cells[1] = cy1 - cy0;
    worlds::ColumnMask mask(crop.size_cells[0], crop.size_cells[1]);
    for (std::size_t k = h; k < end; ++k) {  // each segment's capsule (a single point's disc)
      const std::size_t i = hits[k].segment;
      worlds::open_capsules(mask, crop,
                            {path.data() + i, std::min<std::size_t>(2, path.size() - i)}, radius_m);
    }
    bool any = false;  // an open column of the tile's own
    for (std::int32_t y = y0; y < y1 && !any; ++y) {
      for (std::int32_t x = x0; x < x1 && !any; ++x) any = mask.is_open(x - cx0, y - cy0);
    }
    if (any) {
      surface.add(voxels.voxelize(crop, &mask), mask.open,
                  {x0 - cx0, y0 - cy0, x1 - cx0, y1 - cy0});
    }
    h = end;
  }
  return surface.mesh();
}

// The world's height fields under the route, in patches of kPatch x kPatch quads (a patch's
// edge samples shared with the next, so the ground is continuous): those whose box comes
// within `radius_m` of the route's box per segment. Samples without data lie a metre below the
// patch's lowest (a pit the planner never routes into: it has no ground there). Memory
// grows with the route, never with the raster.
std::vector<detail::FieldPatch> field_patches_near(const worlds::World& world,
                                                   const std::vector<Vec3>& path, double radius_m) {
  constexpr std::int32_t kPatch = 128;
  std::vector<detail::FieldPatch> out;
  if (path.empty()) return out;
  for (const worlds::HeightField& f : world.fields) {
    const std::int32_t px = (f.nx - 2) / kPatch + 1, py = (f.ny - 2) / kPatch + 1;
    const std::vector<LatticeHit> hits =
        lattice_cells_near(path, Eigen::Vector2d(f.x0_m, f.y0_m),
                           Eigen::Vector2d(kPatch * f.dx_m, kPatch * f.dy_m), px, py, radius_m);
    for (std::size_t h = 0; h < hits.size(); ++h) {
      if (h > 0 && hits[h].iy == hits[h - 1].iy && hits[h].ix == hits[h - 1].ix) continue;
      const std::int32_t tx = hits[h].ix, ty = hits[h].iy;
      detail::FieldPatch p;
      const std::int32_t i0 = tx * kPatch, j0 = ty * kPatch;
      p.nx = std::min(kPatch, f.nx - 1 - i0) + 1;
      p.ny = std::min(kPatch, f.ny - 1 - j0) + 1;
      p.x0_m = f.x0_m + f.dx_m * i0;
      p.y0_m = f.y0_m + f.dy_m * j0;
      p.dx_m = f.dx_m;
      p.dy_m = f.dy_m;
      p.z_m.resize(std::size_t(p.nx) * std::size_t(p.ny));
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (std::int32_t j = 0; j < p.ny; ++j) {
        for (std::int32_t i = 0; i < p.nx; ++i) {
          const double z = f.z(i0 + i, j0 + j);
          p.z_m[std::size_t(j) * std::size_t(p.nx) + std::size_t(i)] = z;
          if (std::isfinite(z)) {
            lo = std::min(lo, z);
            hi = std::max(hi, z);
          }
        }
      }
      if (!(lo <= hi)) continue;  // no data in the patch: no ground
      for (double& z : p.z_m) {
        if (!std::isfinite(z)) z = lo - 1.0;
      }
      p.min_z_m = *std::min_element(p.z_m.begin(), p.z_m.end());
      p.max_z_m = hi;
      out.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace

struct Simulation::Impl {
  // Inputs (immutable for the life of the simulation).
  worlds::World world;  // its triangles, boxes and floor (what physics is built from)
  /// The surface of the clouds' and voxel maps' cells along the path (empty without them).
  worlds::TriangleMesh cell_surface;
  /// The height fields' samples along the path (empty without fields).
  std::vector<detail::FieldPatch> field_patches;
  vehicles::VehicleSpec vehicle;
  MissionPath path;
  SimParams params;
  SimOutputs outputs;
  // Derived settings.
  double cruise = 0.0, timeout_s = 0.0, goal_tol = 0.0, off_path = 0.0;
  double climb_reach = 0.0;  // a climb's window: at_m +- this
  Aabb bounds;

  // Mutable state, rebuilt by reset().
  std::unique_ptr<detail::PhysicsWorld> physics;
  std::unique_ptr<detail::VehicleModel> model;
  std::unique_ptr<PathTracker> tracker;
  std::unique_ptr<PurePursuit> pursuit;
  std::unique_ptr<ReplayWriter> replay;
  SimState state;
  MissionReport report;
  std::vector<ClimbTrack> climbs;
  std::vector<DropTrack> drops;
  double best_progress = 0.0, best_progress_time = 0.0;
  double yaw_at_progress = 0.0;  // the yaw when the stuck timer last restarted
  double cross_track_sq_sum = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t report_samples = 0;
  Vec3 last_position = Vec3::Zero();
  bool was_in_contact = false;
  std::uint64_t replay_every_ticks = 2;
  double wall_s = 0.0;

  void build();
  void tick();
  void measure();
  void finish(MissionOutcome outcome, std::string reason);
  void update_climbs();
  void update_drops();
  void write_telemetry();
  void write_frame();
  bool chassis_touches_world() const;
};

void Simulation::Impl::build() {
  detail::PhysicsWorldOptions wo;
  wo.box_primitives = params.box_primitives;
  wo.friction = params.world_friction;
  wo.solver_iterations = params.solver_iterations;
  wo.gravity_m_s2 = params.gravity_m_s2;
  wo.extra_mesh = &cell_surface;
  wo.fields = &field_patches;
  physics = std::make_unique<detail::PhysicsWorld>(world, wo);
  model = detail::make_skid_steer(*physics, vehicle, path.points.front(), initial_yaw(path.points));
  tracker = std::make_unique<PathTracker>(path.points);

  climb_reach = climb_window_m(vehicle);
  PurePursuit::Config pc = params.controller;
  pc.cruise_speed_m_s = cruise;
  pc.climb_speed_m_s = std::min(pc.climb_speed_m_s, cruise);
  pc.climb_slowdown_m += climb_reach;
  pc.climb_pass_m = climb_reach + path.face_lead_m;
  pc.lookahead_max_m = std::max(pc.lookahead_max_m, pc.lookahead_min_m);
  // Slow down for a drop as for a climb: a vehicle comes to an edge at walking pace.
  std::vector<PlannedClimb> slow_at = path.climbs;
  for (const PlannedDrop& d : path.drops) slow_at.push_back({d.at_m, d.height_m});
  pursuit = std::make_unique<PurePursuit>(pc, std::move(slow_at), path.pivots);

  state = SimState{};
  report = MissionReport{};
  report.path_length_m = tracker->length_m();
  report.effective_track_m = vehicle.steering_track_m();
  climbs.assign(path.climbs.size(), ClimbTrack{});
  for (std::size_t i = 0; i < climbs.size(); ++i) {
    climbs[i].verdict.at_m = path.climbs[i].at_m;
    climbs[i].verdict.planned_height_m = path.climbs[i].height_m;
    // The lowest path point within half a metre before the climb: paths whose climb is not
    // a vertical segment (hand-made ones) still get the surface it starts from.
    double base = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 10; ++k) {
      base = std::min(base, tracker->point_at(path.climbs[i].at_m - 0.05 * k).z());
    }
    climbs[i].base_z = base;
  }
  drops.assign(path.drops.size(), DropTrack{});
  for (std::size_t i = 0; i < drops.size(); ++i) {
    drops[i].verdict.at_m = path.drops[i].at_m;
    drops[i].verdict.planned_height_m = path.drops[i].height_m;
    // The highest path point within half a metre before the edge.
    double top = -std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 10; ++k) {
      top = std::max(top, tracker->point_at(path.drops[i].at_m - 0.05 * k).z());
    }
    drops[i].top_z = top;
  }
  // Progress is expected from the end of settling on.
  best_progress = cross_track_sq_sum = 0.0;
  best_progress_time = params.settle_time_s;
  yaw_at_progress = state.yaw_rad;
  ticks = report_samples = 0;
  was_in_contact = false;
  wall_s = 0.0;
  measure();
  last_position = state.chassis.position_m;

  const double control_hz = 1.0 / (params.time_step_s * params.control_every_steps);
  replay_every_ticks = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::lround(control_hz / params.replay_rate_hz)));
  if (outputs.replay != nullptr) {
    ReplayHeader h;
    h.rate_hz = control_hz / double(replay_every_ticks);
    h.scene = world.source;
    h.seed = outputs.scene_seed;
    h.vehicle = vehicle.name;
    h.bodies = model->describe_bodies();
    h.path = path.points;
    h.climbs = path.climbs;
    replay = std::make_unique<ReplayWriter>(*outputs.replay, h);
    write_frame();
  }
  if (outputs.telemetry_csv != nullptr) *outputs.telemetry_csv << kTelemetryHeader;
}

// Reads the chassis pose into state and the progress along the path.
void Simulation::Impl::measure() {
  const btRigidBody& c = model->chassis();
  const btTransform& t = c.getWorldTransform();
  const btQuaternion q = t.getRotation();
  state.chassis.position_m = detail::from_bt(t.getOrigin());
  state.chassis.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  const btMatrix3x3& m = t.getBasis();
  state.roll_rad = std::atan2(m[2][1], m[2][2]);
  state.pitch_rad = std::asin(std::clamp(-m[2][0], -1.0, 1.0));
  state.yaw_rad = std::atan2(m[1][0], m[0][0]);
  state.speed_m_s = c.getLinearVelocity().dot(m.getColumn(0));
  // Progress is measured where the vehicle meets the ground: under the chassis centre.
  const double chassis_z = vehicle.body.ground_clearance_m + vehicle.body.height_m / 2;
  const Vec3 ground = state.chassis.position_m - Vec3(0, 0, chassis_z);
  const PathTracker::Projection pr = tracker->project(ground);
  state.progress_m = pr.s_m;
  state.cross_track_m = (pr.point.head<2>() - state.chassis.position_m.head<2>()).norm();  // planar
}

bool Simulation::Impl::chassis_touches_world() const {
  const btCollisionDispatcher& d =
      *static_cast<const btCollisionDispatcher*>(physics->dynamics().getDispatcher());
  const btCollisionObject* chassis = &model->chassis();
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    const btCollisionObject* a = m->getBody0();
    const btCollisionObject* b = m->getBody1();
    if (a != chassis && b != chassis) continue;
    if (!physics->is_static(a == chassis ? b : a)) continue;
    for (int k = 0; k < m->getNumContacts(); ++k) {
      if (m->getContactPoint(k).getDistance() < 0.002) return true;
    }
  }
  return false;
}

void Simulation::Impl::finish(MissionOutcome outcome, std::string reason) {
  state.finished = true;
  report.outcome = outcome;
  report.reason = std::move(reason);
  for (ClimbTrack& c : climbs) {
    if (!c.entered || c.exited) continue;
    // Still on it when the mission ended: at the goal (just past the climb) it counts as
    // made if the front wheels got up; otherwise the climb is where the mission failed.
    const double r = vehicle.wheels.radius_m;
    const bool front_up = std::any_of(c.hub_top.begin(), c.hub_top.end(), [&](double z) {
      return z - c.base_z - r >= kClimbedShare * c.verdict.planned_height_m;
    });
    c.verdict.outcome = outcome == MissionOutcome::kReached
                            ? (front_up ? ClimbOutcome::kClimbed : ClimbOutcome::kBypassed)
                            : ClimbOutcome::kFailed;
    c.verdict.time_s = state.time_s - c.t_enter;
  }
  report.climbs.clear();
  for (const ClimbTrack& c : climbs) report.climbs.push_back(c.verdict);
  for (DropTrack& d : drops) {
    if (!d.entered || d.exited) continue;
    // Still on it when the mission ended: it is where the mission ended, unless that was
    // the goal.
    switch (outcome) {
      case MissionOutcome::kReached:
        d.verdict.outcome = d.made() ? DropOutcome::kSurvived : DropOutcome::kBypassed;
        break;
      case MissionOutcome::kTipped:
        d.verdict.outcome = DropOutcome::kTipped;
        break;
      case MissionOutcome::kFell:
        d.verdict.outcome = DropOutcome::kFell;
        break;
      default:
        d.verdict.outcome = DropOutcome::kFailed;
    }
    d.verdict.time_s = state.time_s - d.t_enter;
  }
  report.drops.clear();
  for (const DropTrack& d : drops) report.drops.push_back(d.verdict);
  if (replay) {
    // The last poses, unless this tick's frame already has them or they are not finite.
    if (outcome != MissionOutcome::kUnstable && ticks % replay_every_ticks != 0) write_frame();
    replay->finish({std::string(to_string(outcome)), report.reason});
  }
}

void Simulation::Impl::update_climbs() {
  state.active_climb = -1;
  if (std::all_of(climbs.begin(), climbs.end(), [](const ClimbTrack& c) { return c.exited; })) {
    return;
  }
  const std::vector<Pose> poses = model->body_poses();
  for (std::size_t i = 0; i < climbs.size(); ++i) {
    ClimbTrack& c = climbs[i];
    if (c.exited) continue;
    const double at = c.verdict.at_m;
    if (!c.entered) {
      if (state.progress_m < at - climb_reach) continue;
      c.entered = true;
      c.t_enter = state.time_s;
      c.hub_top.assign(poses.size() - 1, -std::numeric_limits<double>::infinity());
    }
    for (std::size_t w = 0; w < c.hub_top.size(); ++w) {
      c.hub_top[w] = std::max(c.hub_top[w], poses[w + 1].position_m.z());
    }
    ClimbVerdict& v = c.verdict;
    v.peak_torque_nm = std::max(v.peak_torque_nm, state.max_motor_torque_nm);
    v.max_slip = std::max(v.max_slip, state.max_wheel_slip);
    v.achieved_height_m = c.rise(vehicle.wheels.radius_m);
    if (state.progress_m >= at + path.face_lead_m + climb_reach) {
      // Past it: every wheel went up and over, or the vehicle went round.
      c.exited = true;
      v.time_s = state.time_s - c.t_enter;
      v.outcome = c.made() ? ClimbOutcome::kClimbed : ClimbOutcome::kBypassed;
    } else if (state.active_climb < 0) {
      state.active_climb = static_cast<int>(i);
    }
  }
}

void Simulation::Impl::update_drops() {
  if (std::all_of(drops.begin(), drops.end(), [](const DropTrack& d) { return d.exited; })) {
    return;
  }
  const std::vector<Pose> poses = model->body_poses();
  const double fall_speed = -model->chassis().getLinearVelocity().z();
  for (DropTrack& d : drops) {
    if (d.exited) continue;
    const double at = d.verdict.at_m;
    if (!d.entered) {
      if (state.progress_m < at - climb_reach) continue;
      d.entered = true;
      d.t_enter = state.time_s;
      d.hub_low.assign(poses.size() - 1, std::numeric_limits<double>::infinity());
    }
    for (std::size_t w = 0; w < d.hub_low.size(); ++w) {
      d.hub_low[w] = std::min(d.hub_low[w], poses[w + 1].position_m.z());
    }
    DropVerdict& v = d.verdict;
    v.max_tilt_deg = std::max({v.max_tilt_deg, std::abs(state.roll_rad) * kRadToDeg,
                               std::abs(state.pitch_rad) * kRadToDeg});
    v.peak_fall_speed_m_s = std::max(v.peak_fall_speed_m_s, fall_speed);
    v.achieved_m = d.descent(vehicle.wheels.radius_m);
    // Nose down over the edge, the chassis centre (where progress is measured) runs ahead
    // of the rear wheels: the window ends a wheelbase later than a climb's.
    if (state.progress_m >= at + path.face_lead_m + climb_reach + vehicle.wheelbase_m()) {
      d.exited = true;
      v.time_s = state.time_s - d.t_enter;
      v.outcome = d.made() ? DropOutcome::kSurvived : DropOutcome::kBypassed;
    }
  }
}

void Simulation::Impl::write_telemetry() {
  char line[512];
  const Vec3& p = state.chassis.position_m;
  std::snprintf(line, sizeof line,
                "%.4f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,"
                "%d,%d\n",
                state.time_s, p.x(), p.y(), p.z(), state.roll_rad * kRadToDeg,
                state.pitch_rad * kRadToDeg, state.yaw_rad * kRadToDeg, state.speed_m_s,
                state.progress_m, state.cross_track_m, state.cmd_speed_m_s, state.cmd_curvature_1_m,
                state.left_wheel_cmd_rad_s, state.right_wheel_cmd_rad_s, state.max_motor_torque_nm,
                state.max_wheel_slip, state.active_climb, state.chassis_contact ? 1 : 0);
  *outputs.telemetry_csv << line;
}

void Simulation::Impl::write_frame() {
  ReplayFrame f;
  f.time_s = state.time_s;
  f.speed_m_s = state.speed_m_s;
  f.climb = state.active_climb;
  f.poses = model->body_poses();
  replay->write(f);
}

void Simulation::Impl::tick() {
  const double dt_control = params.time_step_s * params.control_every_steps;
  const bool settling = state.time_s < params.settle_time_s;
  const double guard = params.tilt_guard_deg / kRadToDeg;
  const bool tilted = std::abs(state.roll_rad) > guard || std::abs(state.pitch_rad) > guard;
  if (settling || tilted) {
    if (tilted) pursuit->reset();  // start again from standstill once level
    model->brake();
    state.cmd_speed_m_s = state.cmd_curvature_1_m = 0.0;
    state.left_wheel_cmd_rad_s = state.right_wheel_cmd_rad_s = 0.0;
  } else {
    PlanarState ps;
    ps.position_m = state.chassis.position_m.head<2>();
    ps.yaw_rad = state.yaw_rad;
    ps.speed_m_s = state.speed_m_s;
    const DriveCommand cmd = pursuit->update(ps, state.progress_m, *tracker, dt_control);
    tracker->keep_beyond(pursuit->pivoted_at_m());
    model->command(cmd);
    const WheelSpeeds ws = skid_steer_wheel_speeds(
        cmd, vehicle.steering_track_m(), vehicle.wheels.radius_m, vehicle.motors.max_speed_rad_s);
    state.cmd_speed_m_s = cmd.speed_m_s;
    state.cmd_curvature_1_m = cmd.turn_in_place ? 0.0 : cmd.curvature_1_m;
    state.left_wheel_cmd_rad_s = ws.left_rad_s;
    state.right_wheel_cmd_rad_s = ws.right_rad_s;
  }
  for (int i = 0; i < params.control_every_steps; ++i) {
    // maxSubSteps = 0: exactly one step of time_step_s, no interpolation.
    physics->dynamics().stepSimulation(params.time_step_s, 0, params.time_step_s);
    model->after_step();
    ++state.step;
  }
  ++ticks;
  state.time_s = double(state.step) * params.time_step_s;
  report.sim_time_s = state.time_s;
  report.steps = state.step;

  if (model->unstable(params.max_body_speed_m_s)) {
    finish(MissionOutcome::kUnstable, "the physics state became non-finite or exploded");
    return;
  }
  const detail::ActuatorSample a = model->take_sample();
  state.max_motor_torque_nm = a.max_torque_nm;
  state.max_wheel_slip = a.max_slip;
  if (a.at_torque_cap && !settling) report.time_at_torque_cap_s += dt_control;
  measure();
  const Vec3& p = state.chassis.position_m;
  report.distance_m += (p - last_position).norm();
  last_position = p;
  report.final_position_m = p;
  state.chassis_contact = chassis_touches_world();
  if (state.chassis_contact && !was_in_contact && !settling) ++report.chassis_strikes;
  was_in_contact = state.chassis_contact;
  update_climbs();
  update_drops();

  if (!settling) {
    report.max_roll_deg = std::max(report.max_roll_deg, std::abs(state.roll_rad) * kRadToDeg);
    report.max_pitch_deg = std::max(report.max_pitch_deg, std::abs(state.pitch_rad) * kRadToDeg);
    cross_track_sq_sum += state.cross_track_m * state.cross_track_m;
    report.cross_track_max_m = std::max(report.cross_track_max_m, state.cross_track_m);
    ++report_samples;
    report.cross_track_rms_m = std::sqrt(cross_track_sq_sum / double(report_samples));
  }
  // A turn in place the plan asks for makes no progress along the path; turning, the
  // vehicle is not stuck (a turn that stalls still is).
  const double turned =
      std::abs(std::remainder(state.yaw_rad - yaw_at_progress, 2.0 * std::numbers::pi));
  if (state.progress_m > best_progress + params.stuck_progress_m ||
      (pursuit->pivoting() && turned > kStuckTurnRad)) {
    best_progress = std::max(best_progress, state.progress_m);
    best_progress_time = state.time_s;
    yaw_at_progress = state.yaw_rad;
  }
  report.progress_m = std::max(report.progress_m, state.progress_m);
  if (outputs.telemetry_csv != nullptr) write_telemetry();
  if (replay && ticks % replay_every_ticks == 0) write_frame();

  // One line saying why the run ended (built only then).
  const auto why = [](const auto&... parts) {
    std::ostringstream os;
    os.precision(3);
    (os << ... << parts);
    return os.str();
  };
  const Vec3& goal = path.points.back();
  const double tip = params.tip_angle_deg;
  if (p.z() < bounds.min.z() - 0.5 || p.x() < bounds.min.x() - 0.5 ||
      p.y() < bounds.min.y() - 0.5 || p.x() > bounds.max.x() + 0.5 ||
      p.y() > bounds.max.y() + 0.5) {
    finish(MissionOutcome::kFell, why("left the map at (", p.x(), ", ", p.y(), ", ", p.z(), ")"));
  } else if (std::abs(state.roll_rad) * kRadToDeg > tip ||
             std::abs(state.pitch_rad) * kRadToDeg > tip) {
    finish(MissionOutcome::kTipped,
           why("roll ", state.roll_rad * kRadToDeg, " deg, pitch ", state.pitch_rad * kRadToDeg,
               " deg beyond ", tip, " deg at ", state.progress_m, " m"));
  } else if ((p.head<2>() - goal.head<2>()).norm() <= goal_tol &&
             state.progress_m >= report.path_length_m - 2 * goal_tol) {
    finish(MissionOutcome::kReached, why("within ", goal_tol, " m of the goal"));
  } else if (!settling && state.cross_track_m > off_path) {
    finish(MissionOutcome::kOffPath, why("cross-track error ", state.cross_track_m, " m beyond ",
                                         off_path, " m at ", state.progress_m, " m"));
  } else if (state.time_s - best_progress_time > params.stuck_time_s) {
    finish(MissionOutcome::kStuck, why("no progress for ", params.stuck_time_s, " s at ",
                                       state.progress_m, " m of ", report.path_length_m, " m"));
  } else if (state.time_s >= timeout_s) {
    finish(MissionOutcome::kTimeout,
           why("time limit ", timeout_s, " s reached at ", state.progress_m, " m"));
  }
}

void require_simulable(const vehicles::VehicleSpec& vehicle) {
  if (vehicle.drive == vehicles::DriveType::kLegged) {
    throw InputError("vehicle '" + vehicle.name + "' (" + vehicle.source +
                     ") is legged: the simulator drives wheeled (skid_steer, tracked) vehicles");
  }
}

Simulation::Simulation(const worlds::World& world, const vehicles::VehicleSpec& vehicle,
                       MissionPath path, const SimParams& params, const SimOutputs& outputs)
    : impl_(std::make_unique<Impl>()) {
  require_simulable(vehicle);
  if (path.points.size() < 2) {
    throw InputError("the path to simulate has " + std::to_string(path.points.size()) +
                     " point(s): it needs at least two");
  }
  for (const Vec3& p : path.points) {
    if (!p.allFinite()) throw InputError("the path to simulate has a non-finite point");
  }
  Impl& m = *impl_;
  // What physics rebuilds from at each reset: the triangles, the exact boxes, the floor. The
  // clouds, voxel maps and rasters enter only as their surface along the path (below), so
  // their points, blocks and samples are not copied (a run would hold the map twice).
  m.world.name = world.name;
  m.world.source = world.source;
  m.world.mesh = world.mesh;
  m.world.parts = world.parts;
  m.world.boxes = world.boxes;
  m.world.grid = world.grid;
  m.world.floor = world.floor;
  m.vehicle = with_effective_track(vehicle, params);
  m.path = std::move(path);
  m.params = params;
  m.outputs = outputs;
  m.bounds = world.grid.bounds();
  m.cruise = std::min(params.controller.cruise_speed_m_s, 0.8 * vehicle.max_speed_m_s());
  m.goal_tol = goal_tolerance_m(vehicle, params);
  m.off_path = std::max(params.off_path_m, vehicle.track_m());
  // Cells of clouds and voxel maps become triangles, and rasters height-field patches, once,
  // along the path: as far as the vehicle may stray before it is off the path, plus its own
  // reach and a metre.
  const double reach_m = m.off_path + climb_window_m(vehicle) + 1.0;
  m.cell_surface = cell_surface_near(world, m.path.points, reach_m);
  m.field_patches = field_patches_near(world, m.path.points, reach_m);
  m.build();
  // Derived: 30 s, three times the drive at cruise speed, and for each planned turn in place
  // the stop and a half turn at the turn rate, three times over.
  const double pivot_s =
      3.0 * (2.0 + std::numbers::pi / std::max(params.controller.turn_rate_rad_s, 0.05));
  m.timeout_s =
      std::min(kMaxSimTimeS, params.timeout_s > 0
                                 ? params.timeout_s
                                 : 30.0 + 3.0 * m.tracker->length_m() / std::max(m.cruise, 0.05) +
                                       pivot_s * double(m.path.pivots.size()));
}

Simulation::~Simulation() = default;

bool Simulation::tick() {
  if (impl_->state.finished) return false;
  const auto t0 = std::chrono::steady_clock::now();
  impl_->tick();
  impl_->wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  impl_->report.wall_time_s = impl_->wall_s;
  return !impl_->state.finished;
}

MissionReport Simulation::run() {
  while (tick()) {
  }
  return report();
}

void Simulation::reset() {
  impl_->model.reset();
  impl_->physics.reset();
  impl_->replay.reset();
  impl_->outputs = {};  // the streams hold the first run; a second would corrupt them
  impl_->build();
}

const SimState& Simulation::state() const { return impl_->state; }
MissionReport Simulation::report() const { return impl_->report; }
std::vector<Pose> Simulation::body_poses() const { return impl_->model->body_poses(); }
std::vector<WheelState> Simulation::wheel_states() const { return impl_->model->wheel_states(); }

double climb_window_m(const vehicles::VehicleSpec& vehicle) {
  return std::hypot(vehicle.wheelbase_m() / 2, vehicle.track_m() / 2) + vehicle.wheels.radius_m +
         0.05;
}

vehicles::VehicleSpec with_effective_track(const vehicles::VehicleSpec& vehicle,
                                           const SimParams& params) {
  vehicles::VehicleSpec v = vehicle;
  if (v.wheels.effective_track_m <= 0)
    v.wheels.effective_track_m = measure_effective_track_m(v, params);
  return v;
}

double goal_tolerance_m(const vehicles::VehicleSpec& vehicle, const SimParams& params) {
  return std::max(params.goal_tolerance_m, vehicle.body.length_m / 2);
}

MissionReport run_mission(const worlds::World& world, const vehicles::VehicleSpec& vehicle,
                          const MissionPath& path, const SimParams& params,
                          const SimOutputs& outputs) {
  Simulation sim(world, vehicle, path, params, outputs);
  return sim.run();
}

}  // namespace groundstar::sim
