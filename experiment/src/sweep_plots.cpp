// The sweep's plots: a function of the collected records, drawn with render::render_chart and
// written as PNG under DIR/plots/.

#include "sweep_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "groundstar/common/output_files.hpp"
#include "groundstar/render/chart.hpp"
#include "groundstar/render/profile.hpp"

namespace groundstar::experiment::sweep_detail {
namespace {

namespace fs = std::filesystem;
using render::Chart;
using render::ChartSeries;

constexpr int kWidth = 1000, kHeight = 600;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "0.5", "10", "0.084": short and the same on every machine (the C locale).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v == 0.0 ? 0.0 : v);
  return buf;
}

std::string percent(std::size_t part, std::size_t whole) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", whole ? 100.0 * double(part) / double(whole) : 0.0);
  return buf;
}

// What the plots need of one record.
struct Case {
  std::string scene, vehicle;
  std::string constraints;  // "hard", "soft", "soft+hard" ("hard" for records before them)
  double alpha = 0.0, step_m = 0.0;
  bool sim = true;  // the case asked for a mission (a plan-only sweep: false)
  bool success = false;
  std::optional<double> length_m;        // the draped path's length, when planning found a path
  bool mission = false;                  // a mission ran
  bool reached = false;                  // ... and reached the goal
  std::optional<double> reached_time_s;  // the mission time, when it reached the goal
  double climbs_climbed = 0.0, climbs_failed = 0.0;
  bool drop_failed = false;           // a planned drop tipped, fell or ended the mission
  std::optional<bool> over_physical;  // a planned climb above the physical step (calibrate)
  const Json* path = nullptr;         // plan.path, when present and not null
};

// Nothing for a case that did not get as far as its settings (it failed to load): it has no
// alpha, vehicle or step limit to be plotted against.
std::optional<Case> read_case(const Json& r) {
  const Json& settings = member(r, "settings");
  const std::optional<double> alpha = opt_number(member(settings, "alpha"));
  const std::optional<double> step = opt_number(member(settings, "max_step_m"));
  const Json& vehicle = member(settings, "vehicle");
  if (!alpha || !step || !vehicle.is_string()) return std::nullopt;
  Case c;
  c.alpha = *alpha;
  c.step_m = *step;
  c.vehicle = vehicle.get<std::string>();
  const Json& constraints = member(settings, "constraints");
  c.constraints = constraints.is_string() ? constraints.get<std::string>() : "hard";
  const Json& inputs = member(r, "inputs");
  c.scene = member(inputs, "scene").is_string() ? member(inputs, "scene").get<std::string>() : "?";
  c.sim = member(inputs, "sim").is_boolean() ? member(inputs, "sim").get<bool>() : true;
  const bool ok = member(r, "status") == "ok";
  const Json& plan = member(r, "plan");
  if (ok) c.length_m = opt_number(member(plan, "path_length_m"));
  const Json& path = member(plan, "path");
  if (ok && path.is_array()) c.path = &path;
  const Json& m = member(r, "mission");
  c.mission = m.is_object();
  c.reached = member(m, "outcome") == "reached";
  c.success = succeeded(r);
  if (c.reached) c.reached_time_s = opt_number(member(m, "sim_time_s"));
  c.climbs_climbed = opt_number(member(m, "climbs_climbed")).value_or(0.0);
  c.climbs_failed = opt_number(member(m, "climbs_failed")).value_or(0.0);
  for (const char* bad : {"drops_tipped", "drops_fell", "drops_failed"}) {
    c.drop_failed = c.drop_failed || opt_number(member(m, bad)).value_or(0.0) > 0;
  }
  if (ok) {
    if (const auto over = opt_number(member(r, "climbs_over_physical"))) {
      c.over_physical = *over > 0;
    }
  }
  return c;
}

// The draped path's (arc length, height) points; nothing if any point is not [x, y, z].
std::optional<std::vector<Eigen::Vector2d>> profile_points(const Json& path) {
  std::vector<Vec3> points;
  for (const Json& p : path) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number()) {
      return std::nullopt;
    }
    points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  if (points.empty()) return std::nullopt;
  return render::profile_from_path(points, {}, nullptr).path;
}

void write_chart(const fs::path& file, const Chart& chart, std::vector<fs::path>& written) {
  write_file_atomic(file, render::encode_png(render::render_chart(chart, kWidth, kHeight)));
  written.push_back(file);
}

// A series of the alpha plots: one vehicle with one constraint mode at one step limit.
struct SeriesKey {
  std::string vehicle, constraints;
  double step_m = 0.0;
  bool operator<(const SeriesKey& o) const {
    return std::tie(vehicle, constraints, step_m) < std::tie(o.vehicle, o.constraints, o.step_m);
  }
};

struct AlphaCell {
  std::size_t cases = 0, successes = 0, paths = 0;
  double length_sum = 0.0;
  std::size_t missions = 0, reached = 0, failing = 0;  // failing: a failed climb or drop
  std::size_t judged = 0, over = 0;                    // routes with a climb over physical
};

void write_alpha_plots(const fs::path& plots, const std::vector<Case>& cases, bool any_sim,
                       std::size_t left_out, std::vector<fs::path>& written) {
  std::set<double> alpha_set;
  std::map<std::string, std::set<double>> steps_of;
  std::set<std::string> modes;
  std::map<SeriesKey, std::map<double, AlphaCell>> cells;
  bool any_physical = false;
  for (const Case& c : cases) {
    alpha_set.insert(c.alpha);
    steps_of[c.vehicle].insert(c.step_m);
    modes.insert(c.constraints);
    AlphaCell& cell = cells[{c.vehicle, c.constraints, c.step_m}][c.alpha];
    ++cell.cases;
    cell.successes += c.success;
    if (c.length_m) {
      ++cell.paths;
      cell.length_sum += *c.length_m;
    }
    if (c.mission) {
      ++cell.missions;
      cell.reached += c.reached;
      cell.failing += c.climbs_failed > 0 || c.drop_failed;
    }
    if (c.over_physical) {
      any_physical = true;
      ++cell.judged;
      cell.over += *c.over_physical;
    }
  }
  const std::vector<double> alphas(alpha_set.begin(), alpha_set.end());
  std::vector<std::string> categories;
  for (const double a : alphas) categories.push_back(num(a));

  Chart success, length, reached, failing, over;
  for (Chart* c : {&success, &length, &reached, &failing, &over}) {
    c->x_categories = categories;
    c->x_label = "alpha (weight of the height above the surface)";
  }
  for (Chart* c : {&success, &reached, &failing, &over}) {
    c->y_min = 0.0;
    c->y_max = 100.0;
  }
  std::string n =
      std::to_string(cases.size()) + (cases.size() == 1 ? " case" : " cases") + ", all scenes";
  if (left_out) n += "; " + std::to_string(left_out) + " not loaded";
  if (any_sim) {
    success.title = "success rate against alpha (" + n + ")";
    success.y_label = "success [%]: planned and the goal reached in simulation";
  } else {
    success.title = "path found against alpha (plan only; " + n + ")";
    success.y_label = "path found [%] (plan only: success = a path)";
  }
  length.title = "mean path length against alpha (" + n + ")";
  length.y_label = "mean draped path length [m], over the cases with a path";
  reached.title = "missions reached against alpha (" + n + ")";
  reached.y_label = "missions that reached the goal [%], of those run";
  failing.title = "missions with a failed climb or drop against alpha (" + n + ")";
  failing.y_label = "missions where a planned climb failed or a drop tipped [%]";
  over.title = "routes over the physical step limit against alpha (" + n + ")";
  over.y_label = "routes with a climb above the calibrated physical step [%]";
  // Series side by side within a category, so equal values (common: 100 %) stay visible.
  const double n_series = double(cells.size());
  const double dodge = n_series > 1 ? std::min(0.08, 0.5 / n_series) : 0.0;
  double k = 0.0;
  const auto percent_of = [](std::size_t part, std::size_t whole) {
    return whole ? 100.0 * double(part) / double(whole) : kNaN;
  };
  for (const auto& [key, by_alpha] : cells) {
    const double offset = (k++ - (n_series - 1) / 2) * dodge;
    ChartSeries s, l, re, fa, ov;
    s.label = key.vehicle;
    if (modes.size() > 1) s.label += ", " + key.constraints;
    if (steps_of[key.vehicle].size() > 1) s.label += ", step " + num(key.step_m) + " m";
    // Soft+hard dashed beside soft: the same vehicle's two modes read as a pair.
    s.dashed = key.constraints == "soft+hard";
    l = re = fa = ov = s;
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      const auto it = by_alpha.find(alphas[i]);
      const double x = double(i) + offset;
      if (it == by_alpha.end()) {  // this series never ran this alpha: a gap
        for (ChartSeries* c : {&s, &l, &re, &fa, &ov}) c->points.emplace_back(x, kNaN);
        continue;
      }
      const AlphaCell& cell = it->second;
      s.points.emplace_back(x, percent_of(cell.successes, cell.cases));
      l.points.emplace_back(x, cell.paths ? cell.length_sum / double(cell.paths) : kNaN);
      re.points.emplace_back(x, percent_of(cell.reached, cell.missions));
      fa.points.emplace_back(x, percent_of(cell.failing, cell.missions));
      ov.points.emplace_back(x, percent_of(cell.over, cell.judged));
    }
    success.series.push_back(std::move(s));
    length.series.push_back(std::move(l));
    reached.series.push_back(std::move(re));
    failing.series.push_back(std::move(fa));
    over.series.push_back(std::move(ov));
  }
  write_chart(plots / "success-vs-alpha.png", success, written);
  write_chart(plots / "length-vs-alpha.png", length, written);
  if (any_sim) {
    write_chart(plots / "reached-vs-alpha.png", reached, written);
    write_chart(plots / "failed-climbs-vs-alpha.png", failing, written);
  }
  if (any_physical) write_chart(plots / "over-physical-vs-alpha.png", over, written);
}

struct StepCell {
  double climbed = 0.0, attempted = 0.0;
  std::size_t missions = 0, reached = 0;
};

void write_step_plot(const fs::path& plots, const std::vector<Case>& cases,
                     std::vector<fs::path>& written) {
  std::map<std::string, std::map<double, StepCell>> cells;
  std::size_t missions = 0;
  for (const Case& c : cases) {
    if (!c.mission) continue;  // physical success needs a mission
    ++missions;
    StepCell& cell = cells[c.vehicle][c.step_m];
    cell.climbed += c.climbs_climbed;
    cell.attempted += c.climbs_climbed + c.climbs_failed;
    ++cell.missions;
    cell.reached += c.reached;
  }
  if (cells.empty()) return;
  Chart chart;
  chart.title =
      "physical success against the planned step limit (" + std::to_string(missions) + " missions)";
  chart.x_label = "planned step limit max_step_m [m]";
  chart.y_label = "physical success [%]: climbs climbed / attempted, missions reached / run";
  chart.y_min = 0.0;
  chart.y_max = 100.0;
  for (const auto& [vehicle, by_step] : cells) {
    // Own colours (the palette's, in order) as well as dashes: the two often coincide.
    ChartSeries climbs, reached;
    climbs.label = vehicle + ": climbs climbed";
    reached.label = vehicle + ": missions reached";
    reached.dashed = true;
    for (const auto& [step, cell] : by_step) {
      climbs.points.emplace_back(step,
                                 cell.attempted > 0 ? 100.0 * cell.climbed / cell.attempted : kNaN);
      reached.points.emplace_back(step, 100.0 * double(cell.reached) / double(cell.missions));
    }
    chart.series.push_back(std::move(climbs));
    chart.series.push_back(std::move(reached));
  }
  write_chart(plots / "step-vs-success.png", chart, written);
}

// One alpha of one scene: its score and the first of its cases with a draped path.
struct SceneAlpha {
  std::size_t cases = 0, successes = 0, reached = 0;
  double time_sum = 0.0;
  const Case* representative = nullptr;
};

void write_profile_plots(const fs::path& plots, const std::vector<Case>& cases,
                         std::vector<fs::path>& written) {
  std::map<std::string, std::map<double, SceneAlpha>> scenes;
  for (const Case& c : cases) {
    SceneAlpha& a = scenes[c.scene][c.alpha];
    ++a.cases;
    a.successes += c.success;
    if (c.reached_time_s) {
      ++a.reached;
      a.time_sum += *c.reached_time_s;
    }
    if (!a.representative && c.path) a.representative = &c;
  }
  std::set<std::string> names;
  for (const auto& [scene, by_alpha] : scenes) {
    std::vector<AlphaScore> scores;
    std::vector<const SceneAlpha*> info;
    for (const auto& [alpha, a] : by_alpha) {
      scores.push_back(
          {alpha, a.cases, a.successes,
           a.reached ? std::optional<double>(a.time_sum / double(a.reached)) : std::nullopt});
      info.push_back(&a);
    }
    const auto picked = best_and_worst_alpha(scores);
    if (!picked) continue;
    std::vector<std::pair<std::size_t, const char*>> shown = {{picked->first, "best"}};
    if (picked->second != picked->first) shown.emplace_back(picked->second, "worst");

    std::set<std::string> vehicles;
    for (const auto& [i, role] : shown) {
      if (info[i]->representative) vehicles.insert(info[i]->representative->vehicle);
    }
    Chart chart;
    chart.x_label = "distance along path [m]";
    chart.y_label = "height [m]";
    std::string vehicle_text;
    for (const std::string& v : vehicles) vehicle_text += (vehicle_text.empty() ? "" : ", ") + v;
    chart.title = scene + ": elevation profile" +
                  (shown.size() > 1 ? ", best and worst alpha" : ", the one alpha") +
                  (vehicle_text.empty() ? "" : " (" + vehicle_text + ")");
    for (const auto& [i, role] : shown) {
      ChartSeries s;
      // Best in green and worst in red, as one reads them; the worst dashed over the best,
      // so where the two paths coincide both show.
      const bool best = std::string(role) == "best";
      s.color = render::chart_color(best ? 2 : 1);
      s.dashed = !best;
      s.markers = false;
      s.label = (shown.size() > 1 ? std::string(role) + ": " : std::string()) +
                "alpha=" + num(scores[i].alpha) + " (success " +
                percent(scores[i].successes, scores[i].cases) + ")";
      const Case* rep = info[i]->representative;
      std::optional<std::vector<Eigen::Vector2d>> points;
      if (rep) points = profile_points(*rep->path);
      if (points) {
        s.points = std::move(*points);
        s.markers = s.points.size() == 1;  // a lone point has no line to show it
        if (vehicles.size() > 1) s.label += ", " + rep->vehicle;
      } else {
        s.label += ": no path";
      }
      chart.series.push_back(std::move(s));
    }
    // Two scenes may differ only in characters a file name cannot hold.
    std::string name = "profile-" + sanitize_file_name(scene);
    for (int k = 2; names.count(name); ++k) {
      name = "profile-" + sanitize_file_name(scene) + "-" + std::to_string(k);
    }
    names.insert(name);
    write_chart(plots / (name + ".png"), chart, written);
  }
}

// Rate a/b against c/d without division: exact for counts.
int compare_rates(std::size_t a, std::size_t b, std::size_t c, std::size_t d) {
  const double l = double(a) * double(std::max<std::size_t>(d, 1));
  const double r = double(c) * double(std::max<std::size_t>(b, 1));
  return l < r ? -1 : l > r ? 1 : 0;
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> best_and_worst_alpha(
    const std::vector<AlphaScore>& scores) {
  if (scores.empty()) return std::nullopt;
  // No reached mission counts as the slowest: it says nothing in favour of that alpha.
  const auto time = [](const AlphaScore& s) {
    return s.mean_time_s.value_or(std::numeric_limits<double>::infinity());
  };
  const auto better = [&](const AlphaScore& a, const AlphaScore& b) {
    const int r = compare_rates(a.successes, a.cases, b.successes, b.cases);
    if (r != 0) return r > 0;
    if (time(a) != time(b)) return time(a) < time(b);
    return a.alpha < b.alpha;
  };
  const auto worse = [&](const AlphaScore& a, const AlphaScore& b) {
    const int r = compare_rates(a.successes, a.cases, b.successes, b.cases);
    if (r != 0) return r < 0;
    if (time(a) != time(b)) return time(a) > time(b);
    return a.alpha > b.alpha;
  };
  std::size_t best = 0, worst = 0;
  for (std::size_t i = 1; i < scores.size(); ++i) {
    if (better(scores[i], scores[best])) best = i;
    if (worse(scores[i], scores[worst])) worst = i;
  }
  return std::make_pair(best, worst);
}

std::string sanitize_file_name(const std::string& name) {
  std::string out = name;
  for (char& ch : out) {
    const bool keep = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                      (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
    if (!keep) ch = '_';
  }
  return out.empty() ? "_" : out;
}

std::vector<fs::path> write_sweep_plots(const fs::path& dir,
                                        const std::vector<CollectedCase>& cases) {
  std::vector<Case> usable;
  for (const CollectedCase& c : cases) {
    if (auto r = read_case(c.record)) usable.push_back(std::move(*r));
  }
  std::vector<fs::path> written;
  if (usable.empty()) return written;
  bool any_sim = false;
  for (const Case& c : usable) any_sim = any_sim || c.sim;
  const fs::path plots = dir / "plots";
  std::error_code ec;
  fs::create_directories(plots, ec);  // the sweep's own folder
  write_alpha_plots(plots, usable, any_sim, cases.size() - usable.size(), written);
  write_step_plot(plots, usable, written);
  write_profile_plots(plots, usable, written);
  std::sort(written.begin(), written.end());
  return written;
}

}  // namespace groundstar::experiment::sweep_detail
