#include "groundstar/sim/replay.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

namespace groundstar::sim {

namespace {

using nlohmann::json;

constexpr double kMaxReplayCoordinateM = 1e7;  // as mesh vertices
constexpr double kPoseReachM = 1000.0;         // around the planned path

// One record of a replay: a JSON object on one line. The parser's "line 1" is the file's
// current line, which `where` (the error prefix) names. `hint` follows "not valid JSON".
json parse_record(const std::string& text, const std::string& where, const char* hint) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    std::string why = files::json_parse_error(e.what());
    const std::string from = "at line 1, column";
    if (const auto at = why.find(from); at != std::string::npos) {
      why.replace(at, from.size(), "at column");
    }
    throw InputError(where + "not valid JSON" + hint + ": " + why);
  }
  if (!j.is_object()) throw InputError(where + "not a JSON object");
  return j;
}

// Micrometre and 1e-7 quaternion resolution: finer than any pixel, half the bytes.
double round_to(double v, double scale) { return std::round(v * scale) / scale; }

json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

ReplayWriter::ReplayWriter(std::ostream& out, const ReplayHeader& header) : out_(&out) {
  json h;
  h["format"] = "groundstar.replay";
  h["version"] = kReplayVersion;
  h["rate_hz"] = header.rate_hz;
  h["scene"] = header.scene;
  if (header.seed) h["seed"] = *header.seed;
  h["vehicle"] = header.vehicle;
  json bodies = json::array();
  for (const ReplayBody& b : header.bodies) {
    json j;
    j["name"] = b.name;
    if (b.shape == ReplayBody::Shape::kBox) {
      j["shape"] = "box";
      j["half_extents_m"] = vec_json(b.half_extents_m);
    } else {
      j["shape"] = "cylinder";
      j["radius_m"] = b.radius_m;
      j["width_m"] = b.width_m;
    }
    bodies.push_back(std::move(j));
  }
  h["bodies"] = std::move(bodies);
  json path = json::array();
  for (const Vec3& p : header.path) path.push_back(vec_json(p));
  h["path"] = std::move(path);
  json climbs = json::array();
  for (const PlannedClimb& c : header.climbs) {
    climbs.push_back({{"at_m", c.at_m}, {"height_m", c.height_m}});
  }
  h["climbs"] = std::move(climbs);
  *out_ << h.dump() << '\n';
}

void ReplayWriter::write(const ReplayFrame& frame) {
  json poses = json::array();
  for (const Pose& p : frame.poses) {
    const Vec3& x = p.position_m;
    const Eigen::Quaterniond& q = p.orientation;
    poses.push_back({round_to(x.x(), 1e6), round_to(x.y(), 1e6), round_to(x.z(), 1e6),
                     round_to(q.w(), 1e7), round_to(q.x(), 1e7), round_to(q.y(), 1e7),
                     round_to(q.z(), 1e7)});
  }
  json f;
  f["t"] = round_to(frame.time_s, 1e6);
  f["speed"] = round_to(frame.speed_m_s, 1e4);
  f["climb"] = frame.climb;
  f["poses"] = std::move(poses);
  *out_ << f.dump() << '\n';
}

void ReplayWriter::finish(const ReplayEnd& end) {
  json e;
  e["end"] = {{"outcome", end.outcome}, {"reason", end.reason}};
  *out_ << e.dump() << '\n';
  out_->flush();
}

ReplayReader::ReplayReader(std::istream& in, std::string source)
    : in_(&in), source_(std::move(source)) {
  std::string text;
  auto fail = [&](const std::string& what) -> InputError {
    return InputError(source_ + ": line " + std::to_string(line_) + ": " + what);
  };
  if (!std::getline(*in_, text)) {
    line_ = 1;
    throw fail("empty file (expected a groundstar.replay header)");
  }
  line_ = 1;
  json h = parse_record(text, source_ + ": line 1: ", "");
  if (!h.contains("format") || h["format"] != "groundstar.replay") {
    throw fail("field 'format' is not \"groundstar.replay\" (not a replay file)");
  }
  if (!h.contains("version") || !h["version"].is_number_integer() ||
      h["version"].get<int>() != kReplayVersion) {
    throw fail("field 'version' = " + (h.contains("version") ? h["version"].dump() : "missing") +
               ": this build reads version " + std::to_string(kReplayVersion));
  }
  try {
    header_.rate_hz = h.at("rate_hz").get<double>();
    header_.scene = h.value("scene", "");
    if (h.contains("seed")) header_.seed = h.at("seed").get<std::uint64_t>();
    header_.vehicle = h.value("vehicle", "");
    for (const json& b : h.at("bodies")) {
      ReplayBody body;
      body.name = b.at("name").get<std::string>();
      const std::string shape = b.at("shape").get<std::string>();
      if (shape == "box") {
        const auto e = b.at("half_extents_m").get<std::vector<double>>();
        if (e.size() != 3) throw fail("body '" + body.name + "': half_extents_m needs 3 numbers");
        body.half_extents_m = Vec3(e[0], e[1], e[2]);
      } else if (shape == "cylinder") {
        body.shape = ReplayBody::Shape::kCylinder;
        body.radius_m = b.at("radius_m").get<double>();
        body.width_m = b.at("width_m").get<double>();
      } else {
        throw fail("body '" + body.name + "': unknown shape '" + shape + "'");
      }
      header_.bodies.push_back(std::move(body));
    }
    for (const json& p : h.value("path", json::array())) {
      const auto v = p.get<std::vector<double>>();
      if (v.size() != 3) throw fail("path point needs 3 numbers");
      header_.path.emplace_back(v[0], v[1], v[2]);
    }
    for (const json& c : h.value("climbs", json::array())) {
      header_.climbs.push_back({c.at("at_m").get<double>(), c.at("height_m").get<double>()});
    }
  } catch (const json::exception& e) {
    throw fail(std::string("bad header: ") + e.what());
  }
  if (!(header_.rate_hz > 0) || !std::isfinite(header_.rate_hz)) {
    throw fail("field 'rate_hz' must be a positive number");
  }
  if (header_.bodies.empty()) throw fail("field 'bodies' is empty");
  // Sizes and points feed the renderer's geometry and camera: non-finite or non-positive
  // values would draw nothing (or NaN matrices) without saying why.
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  for (const ReplayBody& b : header_.bodies) {
    const bool ok = b.shape == ReplayBody::Shape::kBox
                        ? positive(b.half_extents_m.x()) && positive(b.half_extents_m.y()) &&
                              positive(b.half_extents_m.z())
                        : positive(b.radius_m) && positive(b.width_m);
    if (!ok) throw fail("body '" + b.name + "': sizes must be finite and > 0");
  }
  for (const Vec3& p : header_.path) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxReplayCoordinateM) {
      throw fail("field 'path': a point is not finite or beyond 1e7 m");
    }
    reach_.extend(p);
  }
  // A mission ends long before its vehicle is this far from its route (off_path_m, a fall),
  // so a pose beyond is a corrupt file, not a drive; without a path, the bound of meshes.
  if (reach_.empty()) {
    reach_ = Aabb{Vec3::Constant(-kMaxReplayCoordinateM), Vec3::Constant(kMaxReplayCoordinateM)};
  } else {
    reach_.min -= Vec3::Constant(kPoseReachM);
    reach_.max += Vec3::Constant(kPoseReachM);
  }
  for (const PlannedClimb& c : header_.climbs) {
    if (!std::isfinite(c.at_m) || !std::isfinite(c.height_m)) {
      throw fail("field 'climbs': non-finite at_m or height_m");
    }
  }
}

bool ReplayReader::next(ReplayFrame& frame) {
  std::string text;
  while (std::getline(*in_, text)) {
    ++line_;
    if (text.empty()) continue;
    auto fail = [&](const std::string& what) {
      return InputError(source_ + ": line " + std::to_string(line_) + ": " + what);
    };
    const json j = parse_record(text, source_ + ": line " + std::to_string(line_) + ": ",
                                " (truncated file?)");
    if (j.contains("end")) {
      ReplayEnd e;
      e.outcome = j["end"].value("outcome", "");
      e.reason = j["end"].value("reason", "");
      end_ = e;
      return false;
    }
    try {
      frame.time_s = j.at("t").get<double>();
      // Frames come every 1 / rate_hz s. Time must not run backwards or jump: a renderer
      // resampling to another fps would otherwise draw (t_last - t_first) * fps frames, and a
      // hand-edited t of 1e12 made `render replay --fps 10` run for ever.
      if (!std::isfinite(frame.time_s)) throw fail("field 't' is not a finite number");
      if (last_time_s_) {
        const double gap = frame.time_s - *last_time_s_;
        const double max_gap = std::max(1.0, 10.0 / header_.rate_hz);
        if (gap < 0.0 || gap > max_gap) {
          std::ostringstream os;
          os << "field 't' = " << frame.time_s << " after " << *last_time_s_
             << ": frames must be in time order, at most " << max_gap << " s apart";
          throw fail(os.str());
        }
      }
      last_time_s_ = frame.time_s;
      frame.speed_m_s = j.value("speed", 0.0);
      frame.climb = j.value("climb", -1);
      const json& poses = j.at("poses");
      if (poses.size() != header_.bodies.size()) {
        throw fail("frame has " + std::to_string(poses.size()) + " poses for " +
                   std::to_string(header_.bodies.size()) + " bodies");
      }
      frame.poses.resize(poses.size());
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const auto v = poses[i].get<std::vector<double>>();
        if (v.size() != 7) throw fail("a pose needs 7 numbers (x y z qw qx qy qz)");
        for (double x : v) {
          if (!std::isfinite(x)) throw fail("non-finite pose");
        }
        frame.poses[i].position_m = Vec3(v[0], v[1], v[2]);
        if (!reach_.contains(frame.poses[i].position_m)) {
          throw fail("pose " + std::to_string(i) + " at " +
                     format_point(frame.poses[i].position_m) + " is over " +
                     std::to_string(int(kPoseReachM)) +
                     " m from the planned path: not a drive (corrupt file?)");
        }
        const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        if (!(q.norm() > 1e-9)) throw fail("a pose's quaternion has zero length");
        frame.poses[i].orientation = q.normalized();
      }
    } catch (const json::exception& e) {
      throw fail(std::string("bad frame: ") + e.what());
    }
    return true;
  }
  return false;
}

}  // namespace groundstar::sim
