#pragma once
// Axis and grid spacing for figures and plots.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace groundstar::render::detail {

/// A spacing of 1, 2 or 5 times a power of ten giving about `target` intervals over `span`.
/// A span a rounding error above a round one (0.30000000000000004 m) spaces as the round one.
inline double nice_step(double span, int target) {
  const double raw = std::max(span / target, 1e-9) * (1.0 - 1e-9);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

/// A tick label for `v` on an axis of spacing `step`: as many decimals as the step needs
/// (at most 3), and "0" rather than "-0" for a value within rounding of zero.
inline std::string format_tick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : std::min(3, int(std::ceil(-std::log10(step))));
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0.0"
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace groundstar::render::detail
