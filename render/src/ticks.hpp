#pragma once
// Axis and grid spacing for figures and plots.

#include <algorithm>
#include <cmath>

namespace groundstar::render::detail {

/// A spacing of 1, 2 or 5 times a power of ten giving about `target` intervals over `span`.
inline double nice_step(double span, int target) {
  const double raw = std::max(span / target, 1e-9);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

}  // namespace groundstar::render::detail
