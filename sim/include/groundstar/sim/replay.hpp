#pragma once
// Replay logs: the poses of every body at a fixed rate, for rendering a run after the fact.
//
// Format `groundstar.replay` version 1, JSON lines (one JSON object per line):
//   line 1, header: {"format":"groundstar.replay","version":1,"rate_hz":30,"scene":"...",
//     "vehicle":"...","bodies":[{"name":"chassis","shape":"box","half_extents_m":[x,y,z]},
//     {"name":"wheel_0","shape":"cylinder","radius_m":r,"width_m":w}, ...],
//     "path":[[x,y,z],...], "climbs":[{"at_m":s,"height_m":h}, ...]}
//   then one frame per line: {"t":s,"speed":m/s,"climb":i,"poses":[[x,y,z,qw,qx,qy,qz],...]}
//     (poses in the header's body order; cylinders' axles are their local y axis; climb is
//     the index of the climb in progress or -1)
//   last line: {"end":{"outcome":"reached","reason":"..."}}
// World frame, metres, z up.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/sim/mission.hpp"
#include "groundstar/sim/simulation.hpp"

namespace groundstar::sim {

inline constexpr int kReplayVersion = 1;

struct ReplayBody {
  enum class Shape { kBox, kCylinder };
  std::string name;
  Shape shape = Shape::kBox;
  Vec3 half_extents_m = Vec3::Zero();  // box
  double radius_m = 0.0;               // cylinder, axle along local y
  double width_m = 0.0;
};

struct ReplayHeader {
  double rate_hz = 30.0;
  std::string scene;
  std::optional<std::uint64_t> seed;  // of a generated scene (paper-s2 seed 2), when known
  std::string vehicle;
  std::vector<ReplayBody> bodies;
  std::vector<Vec3> path;
  std::vector<PlannedClimb> climbs;
};

struct ReplayFrame {
  double time_s = 0.0;
  double speed_m_s = 0.0;
  int climb = -1;
  std::vector<Pose> poses;
};

struct ReplayEnd {
  std::string outcome;
  std::string reason;
};

/// Streams a replay; nothing is buffered beyond the current line.
class ReplayWriter {
 public:
  ReplayWriter(std::ostream& out, const ReplayHeader& header);
  void write(const ReplayFrame& frame);
  void finish(const ReplayEnd& end);

 private:
  std::ostream* out_;
};

/// Reads a replay line by line. Every malformed line, wrong format or version throws
/// InputError naming `source` and the line.
class ReplayReader {
 public:
  ReplayReader(std::istream& in, std::string source);
  const ReplayHeader& header() const { return header_; }
  /// The next frame, or false at the end (then end() holds the trailer, if there was one).
  bool next(ReplayFrame& frame);
  const std::optional<ReplayEnd>& end() const { return end_; }

 private:
  std::istream* in_;
  std::string source_;
  int line_ = 0;
  ReplayHeader header_;
  std::optional<ReplayEnd> end_;
  std::optional<double> last_time_s_;  // the previous frame's time, for the order check
  Aabb reach_;  // where a body may be: the planned path's box grown by kPoseReachM
};

}  // namespace groundstar::sim
