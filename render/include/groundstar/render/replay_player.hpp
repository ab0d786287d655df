#pragma once
// Plays a replay at a chosen frame rate: frames at the replay's own rate pass through
// unchanged; other rates interpolate poses between the two nearest frames (positions
// linearly, orientations by slerp). Holds two frames at a time.

#include "groundstar/sim/replay.hpp"

namespace groundstar::render {

class ReplayPlayer {
 public:
  /// `fps` <= 0: the replay's rate.
  ReplayPlayer(sim::ReplayReader& reader, double fps);
  double fps() const { return fps_; }
  /// The next output frame; false after the last.
  bool next(sim::ReplayFrame& out);

 private:
  sim::ReplayReader* reader_;
  double fps_;
  bool passthrough_;
  bool started_ = false, done_ = false;
  sim::ReplayFrame a_, b_;  // a_.time <= t <= b_.time
  bool have_b_ = false;
  double t0_ = 0.0;
  long k_ = 0;
};

}  // namespace groundstar::render
