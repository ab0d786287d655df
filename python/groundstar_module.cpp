// The `groundstar` Python module: load worlds and vehicles, plan, simulate, read the map,
// with NumPy arrays. A thin layer over the libraries: every number comes from the same C++
// the CLI runs, and the GIL is released while a map is built, a plan searched or a mission
// driven.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/experiment/mission.hpp"
#include "groundstar/experiment/sweep.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/render/camera.hpp"
#include "groundstar/render/image.hpp"
#include "groundstar/render/renderer.hpp"
#include "groundstar/render/replay_render.hpp"
#include "groundstar/render/scene.hpp"
#include "groundstar/render/video.hpp"
#include "groundstar/sim/calibration.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace groundstar::python {
namespace {

using Points = py::array_t<double>;

Points points_array(const std::vector<Vec3>& points) {
  Points a({py::ssize_t(points.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < py::ssize_t(points.size()); ++i) {
    for (py::ssize_t k = 0; k < 3; ++k) m(i, k) = points[std::size_t(i)][k];
  }
  return a;
}

py::tuple xyz(const Vec3& p) { return py::make_tuple(p.x(), p.y(), p.z()); }

Vec3 to_vec3(const py::object& o, const char* what) {
  const auto v = o.cast<std::vector<double>>();
  if (v.size() != 3) {
    throw InputError(std::string(what) + ": expected 3 coordinates (x, y, z in metres), got " +
                     std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

// A loaded world, shared by the maps and plans made of it.
struct PyWorld {
  std::shared_ptr<const worlds::World> world;
  std::uint64_t seed = 1;  // of a generated scene: its plans' and replays' seed
};

struct PyVehicle {
  vehicles::VehicleSpec spec;
};

// A planning map of a world (built once; plans on it share it).
struct PyMap {
  std::shared_ptr<const worlds::World> world;
  std::shared_ptr<const planner::PlanningMap> map;
};

struct PyPlan {
  experiment::Mission mission;  // its world, vehicle, settings and endpoints
  planner::PlanResult result;
  double call_ms = 0.0;  // the C++ plan (and body check) as called, wall time
};

// A JSON value (the libraries' one serializer per result) as Python objects.
template <class Json>
py::object to_python(const Json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.template get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  return py::none();
}

// The plan's JSON (as `groundstar plan --json` writes it).
nlohmann::json plan_json(const PyPlan& p) { return experiment::plan_to_json(p.mission, p.result); }

// The keyword options of plan() as a mission spec (strings parsed, named as the keywords).
experiment::MissionSpec plan_spec(
    const std::string& planner_kind, const std::optional<std::string>& constraints,
    const std::optional<double>& alpha, const std::optional<std::string>& heuristic,
    const std::optional<double>& heuristic_weight, const std::optional<std::string>& penalty,
    const std::optional<std::string>& neighbors, const std::optional<bool>& heading, int threads) {
  experiment::MissionSpec spec;
  if (!planner_kind.empty()) spec.planner = planner::parse_planner_kind(planner_kind, "planner");
  if (constraints) spec.constraints = planner::parse_constraints(*constraints, "constraints");
  spec.alpha = alpha;
  if (heuristic) spec.heuristic = planner::parse_heuristic(*heuristic, "heuristic");
  spec.heuristic_weight = heuristic_weight;
  if (penalty) spec.penalty = planner::parse_penalty(*penalty, "penalty");
  if (neighbors) spec.neighbors = planner::parse_neighbors(*neighbors, "neighbors");
  spec.heading = heading;
  spec.threads = threads;
  return spec;
}

PyPlan plan_on(const PyWorld& w, const PyVehicle& v, const std::optional<PyMap>& given,
               const std::optional<py::object>& start, const std::optional<py::object>& goal,
               experiment::MissionSpec spec) {
  spec.seed = w.seed;
  if (start && !start->is_none()) spec.start_m = to_vec3(*start, "start");
  if (goal && !goal->is_none()) spec.goal_m = to_vec3(*goal, "goal");
  if (given && given->world != w.world) {
    throw InputError("plan: the map was built from another world than " + w.world->source);
  }
  PyPlan out{experiment::make_mission(w.world, v.spec, spec), {}, 0.0};
  const experiment::Mission& mission = out.mission;
  py::gil_scoped_release release;
  // The map is the caller's (shared) or built here before the clock starts, as the CLI's
  // plan builds it before planning; a hierarchical plan builds its own windows.
  std::shared_ptr<const planner::PlanningMap> map;
  if (mission.params.planner != planner::PlannerKind::kHierarchical) {
    if (given) {
      map = given->map;
    } else {
      planner::MapOptions mo = experiment::map_options(mission, nullptr);
      mo.octree = mission.params.planner == planner::PlannerKind::kOctree;
      map = std::make_shared<const planner::PlanningMap>(
          planner::PlanningMap::build(*mission.world, mo));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  // As the CLI: the vehicle prepared once (the plan and the body check share its wall
  // cells) and released before the clock stops; an unsound route planned again.
  out.result = experiment::plan_mission(mission, {.map = map.get()});
  out.call_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// The telemetry CSV (a header, then numbers only) as one NumPy array per column.
py::dict telemetry_columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::size_t a = 0; a <= header.size();) {
    const std::size_t b = std::min(header.find(',', a), header.size());
    names.push_back(header.substr(a, b - a));
    a = b + 1;
  }
  std::vector<std::vector<double>> cols(names.size());
  std::string line;
  while (std::getline(in, line)) {
    const char* c = line.c_str();
    for (std::size_t k = 0; k < cols.size(); ++k) {
      char* end = nullptr;
      cols[k].push_back(std::strtod(c, &end));
      c = *end == ',' ? end + 1 : end;
    }
  }
  py::dict out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    py::array_t<double> a(py::ssize_t(cols[k].size()));
    std::copy(cols[k].begin(), cols[k].end(), a.mutable_data());
    out[py::str(names[k])] = a;
  }
  return out;
}

py::dict bisection_dict(const sim::BisectionResult& b) {
  return py::dict("passed"_a = b.passed, "failed"_a = b.failed, "capped"_a = b.capped,
                  "floor_failed"_a = b.floor_failed, "runs"_a = b.runs);
}

}  // namespace
}  // namespace groundstar::python

PYBIND11_MODULE(groundstar, m) {
  using namespace groundstar;
  using namespace groundstar::python;
  m.doc() =
      "groundstar: 3D path planning for ground vehicles (the paper's Octree-A* and a grid A*,\n"
      "with hard vehicle limits or the paper's soft height penalty), checked by a Bullet\n"
      "physics vehicle. Units are SI (metres, seconds, degrees where a name says _deg).\n"
      "Bad input raises groundstar.InputError (a ValueError) naming the file, field and value.";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  py::class_<PyWorld>(m, "World", "A world: meshes, boxes, a grid, a start and a goal.")
      .def_static(
          "load",
          [](const std::string& scene, std::optional<double> resolution, std::uint64_t seed) {
            worlds::LoadOptions lo;
            lo.resolution_m = resolution;
            lo.seed = seed;
            py::gil_scoped_release release;
            return PyWorld{std::make_shared<const worlds::World>(worlds::load_world(scene, lo)),
                           seed};
          },
          "scene"_a, "resolution"_a = py::none(), "seed"_a = 1,
          "Loads a built-in scene name ('yard', 'paper-s2', 'step:0.1', ...), a scene file\n"
          "(.yaml) or a mesh file. resolution: the cell size in metres (default: the scene's).\n"
          "seed: for generated built-in scenes. Raises InputError for a bad file or field.")
      .def_property_readonly("name", [](const PyWorld& w) { return w.world->name; })
      .def_property_readonly("source", [](const PyWorld& w) { return w.world->source; })
      .def_property_readonly("resolution",
                             [](const PyWorld& w) { return w.world->grid.resolution_m; })
      .def_property_readonly("size_cells",
                             [](const PyWorld& w) { return w.world->grid.size_cells; })
      .def_property_readonly("start",
                             [](const PyWorld& w) -> py::object {
                               return w.world->start_m ? py::object(xyz(*w.world->start_m))
                                                       : py::none();
                             })
      .def_property_readonly("goal",
                             [](const PyWorld& w) -> py::object {
                               return w.world->goal_m ? py::object(xyz(*w.world->goal_m))
                                                      : py::none();
                             })
      .def_property_readonly(
          "bounds",
          [](const PyWorld& w) {
            const Aabb b = w.world->grid.bounds();
            return py::make_tuple(xyz(b.min), xyz(b.max));
          },
          "((xmin, ymin, zmin), (xmax, ymax, zmax)) in metres.")
      .def(
          "voxelize",
          [](const PyWorld& w, bool octree, int threads) {
            planner::MapOptions mo;
            mo.octree = octree;
            mo.voxelize.threads = threads;
            py::gil_scoped_release release;
            return PyMap{w.world, std::make_shared<const planner::PlanningMap>(
                                      planner::PlanningMap::build(*w.world, mo))};
          },
          "octree"_a = true, "threads"_a = 0,
          "The planning map of this world (column runs, surfaces, optionally the octree), to\n"
          "plan on many times. threads: 0 = all cores (the map is the same for any count).")
      .def("__repr__",
           [](const PyWorld& w) { return "<groundstar.World " + w.world->source + ">"; });

  py::class_<PyMap>(m, "Map", "A world voxelised for planning (World.voxelize).")
      .def_property_readonly("resolution",
                             [](const PyMap& p) { return p.map->grid().resolution_m; })
      .def_property_readonly("size_cells", [](const PyMap& p) { return p.map->grid().size_cells; })
      .def_property_readonly("origin", [](const PyMap& p) { return xyz(p.map->grid().origin_m); })
      .def_property_readonly(
          "leaves",
          [](const PyMap& p) -> py::object {
            return p.map->has_octree() ? py::object(py::int_(p.map->octree().leaf_count()))
                                       : py::none();
          },
          "Octree leaves, or None for a map built without its octree.")
      .def(
          "surface_height",
          [](const PyMap& p, py::array_t<double, py::array::c_style | py::array::forcecast> x,
             py::array_t<double, py::array::c_style | py::array::forcecast> y) {
            if (x.size() != y.size()) {
              throw InputError("surface_height: x and y differ in size (" +
                               std::to_string(x.size()) + " and " + std::to_string(y.size()) + ")");
            }
            const auto& g = p.map->grid();
            const auto& s = p.map->surfaces();
            py::array_t<double> out(x.request().shape);
            // C-contiguous (a column of a path is a strided view: copied in by the cast).
            double* o = out.mutable_data();
            const double* xd = x.data();
            const double* yd = y.data();
            for (py::ssize_t i = 0; i < x.size(); ++i) {
              const double cx = std::floor((xd[i] - g.origin_m.x()) / g.resolution_m);
              const double cy = std::floor((yd[i] - g.origin_m.y()) / g.resolution_m);
              double h = std::numeric_limits<double>::quiet_NaN();
              if (cx >= 0 && cy >= 0 && cx < g.size_cells[0] && cy < g.size_cells[1]) {
                s.for_each_surface(std::int32_t(cx), std::int32_t(cy), [&](const auto& surf) {
                  h = g.origin_m.z() + surf.z * g.resolution_m;  // the highest, last
                });
              }
              o[i] = h;
            }
            return out;
          },
          "x"_a, "y"_a,
          "The height (m) of the highest surface in the column under each (x, y), in metres;\n"
          "NaN outside the map or where nothing stands. x and y: arrays of the same shape.")
      .def(
          "occupancy",
          [](const PyMap& p, py::object lo_m, py::object hi_m) {
            const auto& g = p.map->grid();
            const Vec3 lo = to_vec3(lo_m, "occupancy: lo"), hi = to_vec3(hi_m, "occupancy: hi");
            std::array<std::int32_t, 3> a{}, b{};
            for (int k = 0; k < 3; ++k) {
              a[k] =
                  std::max(0, std::int32_t(std::floor((lo[k] - g.origin_m[k]) / g.resolution_m)));
              b[k] = std::min(g.size_cells[k],
                              std::int32_t(std::ceil((hi[k] - g.origin_m[k]) / g.resolution_m)));
              if (b[k] < a[k]) b[k] = a[k];
            }
            const double cells = double(b[0] - a[0]) * double(b[1] - a[1]) * double(b[2] - a[2]);
            if (cells > 64e6) {
              throw InputError("occupancy: the box has " + std::to_string(std::uint64_t(cells)) +
                               " cells; at most 64 M are returned at once");
            }
            py::array_t<bool> out({b[0] - a[0], b[1] - a[1], b[2] - a[2]});
            auto o = out.mutable_unchecked<3>();
            const auto& s = p.map->surfaces();
            for (std::int32_t x = a[0]; x < b[0]; ++x) {
              for (std::int32_t y = a[1]; y < b[1]; ++y) {
                for (std::int32_t z = a[2]; z < b[2]; ++z) {
                  o(x - a[0], y - a[1], z - a[2]) = s.occupied(x, y, z);
                }
              }
            }
            return py::make_tuple(out, xyz(g.origin_m + Vec3(a[0], a[1], a[2]) * g.resolution_m));
          },
          "lo"_a, "hi"_a,
          "The occupied cells of the box [lo, hi] (metres, clipped to the map) as a bool array\n"
          "indexed [x, y, z], and the world position of its cell (0, 0, 0)'s corner.");

  py::class_<PyVehicle>(m, "Vehicle", "A vehicle: its body, wheels, motors and planner limits.")
      .def_static(
          "load",
          [](const std::string& name) { return PyVehicle{vehicles::resolve_vehicle(name)}; },
          "name"_a,
          "A built-in vehicle ('ugv-small', 'ugv-large', 'paper-robot') or a vehicle file.")
      .def_property_readonly("name", [](const PyVehicle& v) { return v.spec.name; })
      .def_property_readonly("max_step_m",
                             [](const PyVehicle& v) { return v.spec.limits.max_step_m; })
      .def_property_readonly("max_slope_deg",
                             [](const PyVehicle& v) { return v.spec.limits.max_slope_deg; })
      .def_property_readonly("clearance_m",
                             [](const PyVehicle& v) { return v.spec.limits.clearance_m; })
      .def_property_readonly("footprint_radius_m",
                             [](const PyVehicle& v) { return v.spec.limits.footprint_radius_m; })
      .def_property_readonly("mass_kg", [](const PyVehicle& v) { return v.spec.total_mass_kg(); })
      .def("__repr__",
           [](const PyVehicle& v) { return "<groundstar.Vehicle " + v.spec.name + ">"; });

  py::class_<PyPlan>(m, "Plan", "A planned route (groundstar.plan).")
      .def_property_readonly(
          "status",
          [](const PyPlan& p) { return std::string(planner::to_string(p.result.status)); })
      .def_property_readonly(
          "ok", [](const PyPlan& p) { return p.result.status == planner::PlanStatus::kOk; })
      .def_property_readonly("reason", [](const PyPlan& p) { return p.result.reason; })
      .def_property_readonly(
          "path", [](const PyPlan& p) { return points_array(p.result.path.points); },
          "The draped path: (N, 3) array of points on the surface, metres.")
      .def_property_readonly(
          "raw_path", [](const PyPlan& p) { return points_array(p.result.raw_path); },
          "The search's nodes: (N, 3) array, metres.")
      .def_property_readonly("length_m", [](const PyPlan& p) { return p.result.path.length_m; })
      .def_property_readonly("raw_length_m", [](const PyPlan& p) { return p.result.raw_length_m; })
      .def_property_readonly("cost", [](const PyPlan& p) { return p.result.cost; })
      .def_property_readonly("start", [](const PyPlan& p) { return xyz(p.result.start.used_m); })
      .def_property_readonly("goal", [](const PyPlan& p) { return xyz(p.result.goal.used_m); })
      .def_property_readonly(
          "segments", [](const PyPlan& p) { return to_python(plan_json(p)["segments"]); },
          "Path segments: dicts of kind (ground, obstacle, climb, descent,\n"
          "drop), from, to and height_change_m.")
      .def_property_readonly(
          "climbs", [](const PyPlan& p) { return to_python(plan_json(p)["climbs"]); },
          "Planned climbs: dicts of at_m (along the path), from, to, height_m, exceeds_limit\n"
          "(and approach_deg, lead_in_m where the heading stage ran).")
      .def_property_readonly(
          "drops", [](const PyPlan& p) { return to_python(plan_json(p)["drops"]); },
          "Planned drops: dicts of at_m, from, to, height_m.")
      .def(
          "to_json", [](const PyPlan& p) { return to_python(plan_json(p)); },
          "The plan as `groundstar plan --json` writes it (format groundstar.plan), as a dict.")
      .def_property_readonly(
          "stats",
          [](const PyPlan& p) {
            py::dict d = to_python(experiment::stats_to_json(p.result.stats));
            d["call_ms"] = p.call_ms;
            return d;
          },
          "The plan's statistics (times in ms, counts, bytes) as the CLI's JSON `stats`, and\n"
          "call_ms: the wall time of the C++ plan call itself.")
      .def("__repr__", [](const PyPlan& p) {
        std::ostringstream os;
        os << "<groundstar.Plan " << planner::to_string(p.result.status) << ", "
           << p.result.path.length_m << " m, " << p.result.path.climbs.size() << " climbs>";
        return os.str();
      });

  m.def(
      "plan",
      [](const PyWorld& world, const PyVehicle& vehicle, std::optional<py::object> start,
         std::optional<py::object> goal, const std::string& planner_kind,
         std::optional<std::string> constraints, std::optional<double> alpha,
         std::optional<std::string> heuristic, std::optional<double> heuristic_weight,
         std::optional<std::string> penalty, std::optional<std::string> neighbors,
         std::optional<bool> heading, std::optional<PyMap> map, int threads) {
        return plan_on(world, vehicle, map, start, goal,
                       plan_spec(planner_kind, constraints, alpha, heuristic, heuristic_weight,
                                 penalty, neighbors, heading, threads));
      },
      "world"_a, "vehicle"_a, "start"_a = py::none(), "goal"_a = py::none(), py::kw_only(),
      "planner"_a = "", "constraints"_a = py::none(), "alpha"_a = py::none(),
      "heuristic"_a = py::none(), "heuristic_weight"_a = py::none(), "penalty"_a = py::none(),
      "neighbors"_a = py::none(), "heading"_a = py::none(), "map"_a = py::none(), "threads"_a = 0,
      "Plans from start to goal (x, y, z in metres; default: the scene's) for `vehicle`.\n"
      "planner: 'octree' (default), 'grid' or 'hierarchical'; constraints: 'hard' (the\n"
      "vehicle's limits, default), 'soft' (the paper's: only alpha * r(n)) or 'soft+hard';\n"
      "alpha: the height penalty weight (m per m); heuristic: euclidean|octile|manhattan|zero;\n"
      "heuristic_weight >= 1; penalty: priority|accumulated; neighbors: complete|paper;\n"
      "heading: the heading-aware stage on or off. Unset options take the scene's `planner:`\n"
      "section, then the defaults. map: a World.voxelize() map of the same world, to share it.\n"
      "An unreachable goal is a Plan whose status is 'no_path'; bad input raises InputError.");

  m.def(
      "simulate",
      [](const PyWorld& world, const PyVehicle& vehicle, const PyPlan& plan, bool telemetry,
         std::optional<std::string> replay) {
        if (plan.mission.world != world.world) {
          throw InputError("simulate: the plan was made on another world than " +
                           world.world->source);
        }
        if (plan.result.status != planner::PlanStatus::kOk) {
          throw InputError("simulate: the plan's status is " +
                           std::string(planner::to_string(plan.result.status)) +
                           "; only an ok plan can be driven");
        }
        experiment::Mission mission = plan.mission;
        mission.vehicle = vehicle.spec;  // the plan's route, driven by this vehicle
        std::ostringstream csv;
        std::unique_ptr<AtomicOutputFile> replay_file;
        experiment::DriveOptions drive;
        if (telemetry) drive.outputs.telemetry_csv = &csv;
        if (replay) {
          OutputPlan outputs;
          outputs.add_output(*replay, "replay");
          replay_file = std::make_unique<AtomicOutputFile>(*replay);
          drive.outputs.replay = &replay_file->stream();
        }
        sim::MissionReport r;
        {
          py::gil_scoped_release release;
          r = experiment::drive(mission, sim::MissionPath::from_draped(plan.result.path), drive);
        }
        if (replay_file) replay_file->commit();
        py::dict d = to_python(experiment::report_to_json(r));
        if (telemetry) d["telemetry"] = telemetry_columns(csv.str());
        return d;
      },
      "world"_a, "vehicle"_a, "plan"_a, py::kw_only(), "telemetry"_a = false,
      "replay"_a = py::none(),
      "Drives an ok plan with the Bullet vehicle (the scene's `sim:` settings) and returns the\n"
      "report as a dict: outcome (reached, stuck, tipped, fell, off_path, timeout, unstable),\n"
      "reason, sim_time_s, distances, and a verdict per planned climb and drop. telemetry:\n"
      "also a dict of NumPy arrays, one per column, one row per control tick (t_s, x_m, y_m,\n"
      "z_m, roll_deg, pitch_deg, yaw_deg, speed_m_s, progress_m, ...). replay: a path to write\n"
      "the groundstar.replay file to (for `groundstar render replay`). The same inputs give\n"
      "the same report.");

  m.def(
      "render_figure",
      [](const PyWorld& world, std::optional<PyPlan> plan, const std::string& camera,
         std::pair<int, int> size, bool mesh, bool path, bool grid, bool octree,
         std::optional<std::string> output) {
        const auto mode = render::parse_camera_mode(camera);
        if (!mode || *mode == render::CameraMode::kChase || *mode == render::CameraMode::kOrbit) {
          throw InputError("render_figure: camera = '" + camera + "': expected iso, top or side");
        }
        const auto [w, h] = size;
        render::check_image_size(w, h, "render_figure: size");
        if (plan && plan->mission.world != world.world) {
          throw InputError("render_figure: the plan was made on another world than " +
                           world.world->source);
        }
        render::Image img;
        {
          py::gil_scoped_release release;
          render::SceneDesc scene = render::scene_from_world(*world.world);
          if (plan && plan->result.status == planner::PlanStatus::kOk) {
            scene.path = plan->result.path.segments;
            scene.start = plan->result.start.used_m;
            scene.goal = plan->result.goal.used_m;
          }
          if (!path) scene.start = scene.goal = std::nullopt;
          if (octree) {
            const auto map = planner::PlanningMap::build(*world.world);
            scene.leaves = render::free_leaf_boxes(map.octree(), world.world->grid);
            for (const auto& l : scene.leaves) {
              scene.max_leaf_level = std::max(scene.max_leaf_level, l.level);
            }
          }
          render::RenderOptions options;
          options.width = w;
          options.height = h;
          options.layers.mesh = mesh;
          options.layers.path = path;
          options.layers.grid = grid;
          options.layers.octree = octree;
          render::Renderer renderer(scene, options);
          renderer.render(render::fit_camera(*mode, scene.bounds(), double(w) / double(h)), {},
                          img);
        }
        if (output) {
          OutputPlan outputs;
          outputs.add_output(*output, "render_figure: output");
          write_file_atomic(*output, render::encode_png(img));
        }
        py::array_t<std::uint8_t> out(
            {py::ssize_t(img.height()), py::ssize_t(img.width()), py::ssize_t{3}});
        std::copy(img.bytes().begin(), img.bytes().end(), out.mutable_data());
        return out;
      },
      "world"_a, "plan"_a = py::none(), py::kw_only(), "camera"_a = "iso",
      "size"_a = std::pair<int, int>{1600, 1200}, "mesh"_a = true, "path"_a = true, "grid"_a = true,
      "octree"_a = false, "output"_a = py::none(),
      "Renders the world (and the plan's path, coloured by segment kind) headless with\n"
      "OpenGL (OSMesa) and returns the image as an (H, W, 3) uint8 array, row 0 at the top.\n"
      "camera: iso, top or side; size: (width, height), both even; mesh/path/grid/octree:\n"
      "the layers (octree draws the free leaves); output: also write it as a PNG file.");

  m.def(
      "render_replay",
      [](const std::string& replay, const PyWorld& world, std::optional<std::string> output,
         const std::string& camera, std::pair<int, int> size, std::optional<double> fps,
         std::uint64_t max_frames) -> py::object {
        const auto mode = render::parse_camera_mode(camera);
        if (!mode || *mode == render::CameraMode::kSide) {
          throw InputError("render_replay: camera = '" + camera +
                           "': expected chase, orbit, iso or top");
        }
        const auto [w, h] = size;
        render::check_image_size(w, h, "render_replay: size");
        if (fps && !(*fps > 0 && *fps <= 240)) {
          throw InputError("render_replay: fps = " + std::to_string(*fps) +
                           ": must be in (0, 240]");
        }
        std::optional<render::VideoFormat> format;
        if (output) {
          format = render::video_format_for(*output);
          if (!format) {
            throw InputError("render_replay: output = '" + *output +
                             "': expected FILE.mp4 or FILE.webm");
          }
        }
        py::gil_scoped_release release;
        const render::ReplayFile scan = render::scan_replay_file(replay, fps);
        if (!(scan.expected_frames <= double(max_frames))) {
          throw InputError(replay + ": " + std::to_string(std::uint64_t(scan.expected_frames)) +
                           " frames exceed max_frames " + std::to_string(max_frames) +
                           "; lower fps or raise max_frames");
        }
        render::ReplayRenderOptions ropt;
        ropt.width = w;
        ropt.height = h;
        ropt.camera = *mode;
        const render::SceneDesc scene = render::scene_from_world(*world.world);
        if (output) {
          render::VideoOptions vopt;
          vopt.width = w;
          vopt.height = h;
          vopt.fps = scan.fps;
          vopt.format = *format;
          render::VideoEncoder video(*output, vopt);
          const std::size_t n = render::render_replay_file(
              replay, scan, scene, ropt, [&](const render::Image& img) { video.write(img); });
          video.finish();
          py::gil_scoped_acquire gil;
          return py::int_(n);
        }
        const double bytes = scan.expected_frames * double(w) * double(h) * 3.0;
        if (bytes > double(std::uint64_t{1} << 30)) {
          throw InputError("render_replay: " + std::to_string(std::uint64_t(scan.expected_frames)) +
                           " frames of " + std::to_string(w) + "x" + std::to_string(h) +
                           " exceed 1 GiB as an array; give output=FILE.mp4 or lower fps/size");
        }
        std::vector<std::uint8_t> frames;
        frames.reserve(std::size_t(bytes));
        const std::size_t n =
            render::render_replay_file(replay, scan, scene, ropt, [&](const render::Image& img) {
              frames.insert(frames.end(), img.bytes().begin(), img.bytes().end());
            });
        py::gil_scoped_acquire gil;
        py::array_t<std::uint8_t> out(
            {py::ssize_t(n), py::ssize_t(h), py::ssize_t(w), py::ssize_t{3}});
        std::copy(frames.begin(), frames.end(), out.mutable_data());
        return out;
      },
      "replay"_a, "world"_a, "output"_a = py::none(), py::kw_only(), "camera"_a = "chase",
      "size"_a = std::pair<int, int>{640, 360}, "fps"_a = py::none(), "max_frames"_a = 20000,
      "Renders a replay file (simulate(..., replay=FILE)) over `world`, headless: with\n"
      "output=FILE.mp4 or FILE.webm a video through ffmpeg (returns the frame count), else the\n"
      "frames as an (N, H, W, 3) uint8 array (at most 1 GiB). camera: chase, orbit, iso or\n"
      "top; size: (width, height), both even; fps: the output rate (default the replay's).");

  m.def(
      "calibrate",
      [](const PyVehicle& vehicle, std::optional<std::vector<double>> speeds, bool ramps) {
        sim::CalibrationOptions o;
        if (speeds) o.speeds_m_s = *speeds;
        o.ramps = ramps;
        sim::CalibrationResult r;
        {
          py::gil_scoped_release release;
          r = sim::calibrate(vehicle.spec, o);
        }
        py::list per_speed;
        for (const auto& s : r.speeds) {
          per_speed.append(py::dict("speed_m_s"_a = s.speed_m_s,
                                    "step_m"_a = bisection_dict(s.step),
                                    "slope_deg"_a = bisection_dict(s.slope)));
        }
        return py::dict(
            "vehicle"_a = r.vehicle, "max_step_m"_a = r.max_step_m,
            "max_slope_deg"_a = r.max_slope_deg, "speeds"_a = per_speed,
            "suggested"_a = py::dict("max_step_m"_a = r.suggested.max_step_m,
                                     "max_slope_deg"_a = r.suggested.max_slope_deg,
                                     "body_margin_m"_a = r.suggested.body_margin_m),
            "tracking"_a = py::dict("rms_m"_a = r.tracking.rms_m, "p95_m"_a = r.tracking.p95_m,
                                    "max_m"_a = r.tracking.max_m));
      },
      "vehicle"_a, py::kw_only(), "speeds"_a = py::none(), "ramps"_a = true,
      "What the vehicle physically climbs: bisects the tallest step (m) and, with ramps, the\n"
      "steepest ramp (deg) it drives at each approach speed (m/s; default 10, 20 and 40 % of\n"
      "its top speed), and suggests planner limits (95 % of the smallest, rounded down) and\n"
      "body_margin_m from a tracking course. As `groundstar calibrate`.");

  m.def(
      "validate",
      [](const PyVehicle& vehicle, std::optional<double> max_step_m, int cases) {
        sim::ValidationOptions o;
        if (max_step_m) {
          vehicles::PlannerLimits l = vehicle.spec.limits;
          l.max_step_m = *max_step_m;
          o.limits = l;
        }
        o.cases = cases;
        sim::ValidationResult r;
        {
          py::gil_scoped_release release;
          r = sim::validate(vehicle.spec, o);
        }
        py::list rows;
        for (const auto& c : r.cases) {
          rows.append(py::dict("height_m"_a = c.height_m, "planner_climbs"_a = c.planner_climbs,
                               "physics_climbed"_a = c.physics_climbed,
                               "outcome"_a = std::string(sim::to_string(c.outcome)),
                               "agrees"_a = c.agrees(), "unsafe"_a = c.unsafe()));
        }
        return py::dict("vehicle"_a = r.vehicle, "max_step_m"_a = r.limits.max_step_m,
                        "resolution_m"_a = r.resolution_m, "speed_m_s"_a = r.speed_m_s,
                        "agreement"_a = r.agreement, "unsafe"_a = r.unsafe,
                        "conservative"_a = r.conservative, "passes"_a = r.passes(),
                        "cases"_a = rows);
      },
      "vehicle"_a, py::kw_only(), "max_step_m"_a = py::none(), "cases"_a = 36,
      "Checks a step limit (m; default the vehicle's own) against physics: `cases` step\n"
      "heights from 0.25 to 2 times it, each planned and driven; passes when >= 95 % agree and\n"
      "the planner climbs nothing physics cannot. As `groundstar validate`.");

  m.def(
      "sweep",
      [](const py::object& spec, const std::string& out_dir, int jobs,
         std::optional<std::string> shard, std::vector<std::string> allow_dirs, bool quiet,
         bool make_parents) {
        experiment::SweepSpec sweep;
        if (py::isinstance<py::str>(spec)) {
          sweep = experiment::load_sweep_file(spec.cast<std::string>(), allow_dirs);
        } else if (py::isinstance<py::dict>(spec)) {
          // JSON is YAML: the dict is read by the sweep file's own parser, its paths relative
          // to the working directory.
          const std::string text =
              py::module_::import("json").attr("dumps")(spec).cast<std::string>();
          sweep = experiment::load_sweep_text(text, "sweep", allow_dirs);
        } else {
          throw InputError("sweep: spec is a " +
                           std::string(py::str(spec.get_type().attr("__name__"))) +
                           "; expected a dict (a sweep file's fields) or a sweep file's path");
        }
        experiment::SweepOptions options;
        options.out = out_dir;
        options.jobs = jobs;
        if (shard) options.shard = experiment::parse_shard(*shard);
        options.quiet = quiet;
        options.make_parents = make_parents;
        options.log = quiet ? nullptr : stdout;
        experiment::SweepRun run;
        {
          py::gil_scoped_release release;
          run = experiment::run_sweep(sweep, options);
          if (options.log) std::fflush(options.log);
        }
        py::list results;
        for (const auto& row : run.results) results.append(to_python(row));
        return results;
      },
      "spec"_a, "out_dir"_a, py::kw_only(), "jobs"_a = 0, "shard"_a = py::none(),
      "allow_dirs"_a = std::vector<std::string>{}, "quiet"_a = true, "make_parents"_a = false,
      "Runs a sweep (as `groundstar sweep SPEC -o OUT_DIR`): spec is a dict of a sweep file's\n"
      "fields (sweep, scenes, vehicles, seeds, planner, sim, calibrate; paths relative to the\n"
      "working directory), a sweep file's path or a built-in sweep's name. Cases already done\n"
      "in out_dir are kept (resume). Returns the results: one dict per case with a result in\n"
      "out_dir, in case order, as results.jsonl holds them (index, id, label, inputs, status,\n"
      "settings, plan: the plan JSON, mission: the report, ...). jobs: cores (0: all); shard:\n"
      "'K/N'; quiet=False prints the run's summary on stdout. Bad input raises InputError.");
}
