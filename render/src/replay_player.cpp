#include "groundstar/render/replay_player.hpp"

#include <cmath>

namespace groundstar::render {

ReplayPlayer::ReplayPlayer(sim::ReplayReader& reader, double fps)
    : reader_(&reader),
      fps_(fps > 0 ? fps : reader.header().rate_hz),
      passthrough_(fps <= 0 || std::abs(fps - reader.header().rate_hz) < 1e-9) {}

bool ReplayPlayer::next(sim::ReplayFrame& out) {
  if (done_) return false;
  if (passthrough_) {
    if (!reader_->next(out)) done_ = true;
    return !done_;
  }
  if (!started_) {
    started_ = true;
    if (!reader_->next(a_)) {
      done_ = true;
      return false;
    }
    t0_ = a_.time_s;
    have_b_ = reader_->next(b_);
  }
  const double t = t0_ + double(k_) / fps_;
  // Advance until a_ <= t <= b_.
  while (have_b_ && b_.time_s < t) {
    a_ = std::move(b_);
    have_b_ = reader_->next(b_);
  }
  if (!have_b_) {
    // Past the last frame: emit it once at its own time when t reaches it, then stop.
    if (t > a_.time_s + 1e-9) {
      done_ = true;
      return false;
    }
    out = a_;
    out.time_s = t;
    ++k_;
    return true;
  }
  const double span = b_.time_s - a_.time_s;
  const double f = span > 0 ? (t - a_.time_s) / span : 0.0;
  out.time_s = t;
  out.speed_m_s = a_.speed_m_s + (b_.speed_m_s - a_.speed_m_s) * f;
  out.climb = f < 0.5 ? a_.climb : b_.climb;
  out.poses.resize(a_.poses.size());
  for (std::size_t i = 0; i < a_.poses.size(); ++i) {
    if (i >= b_.poses.size()) {
      out.poses[i] = a_.poses[i];
      continue;
    }
    out.poses[i].position_m =
        a_.poses[i].position_m + (b_.poses[i].position_m - a_.poses[i].position_m) * f;
    out.poses[i].orientation = a_.poses[i].orientation.slerp(f, b_.poses[i].orientation);
  }
  ++k_;
  return true;
}

}  // namespace groundstar::render
