#pragma once
// Line and scatter charts drawn on the CPU into an Image (no OpenGL): for sweep results and
// other tables of numbers. Axes, grid and tick labels look like the elevation profile's.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/render/image.hpp"

namespace groundstar::render {

struct ChartSeries {
  std::string label;  // the legend's text; empty: the series is not in the legend
  /// (x, y) in data units, drawn in this order. A point with a NaN (or infinite) coordinate
  /// is not drawn and breaks the line: a gap.
  std::vector<Eigen::Vector2d> points;
  std::optional<Rgb> color;  // unset: chart_color(index of the series)
  bool lines = true;         // join consecutive points
  bool markers = true;       // a marker on each point
  bool dashed = false;       // dashed lines (markers stay solid)
};

struct Chart {
  std::string title, x_label, y_label;  // printable ASCII (the built-in font)
  std::vector<ChartSeries> series;
  /// Fixed axis ends (e.g. 0 and 100 for a rate in %); unset: from the data, widened to
  /// whole tick steps. A point outside a fixed range is clipped.
  std::optional<double> x_min, x_max, y_min, y_max;
  /// Non-empty: a categorical x axis, one tick per category, labelled with its text; a
  /// point's x is the category's index (0, 1, ...). x_min and x_max are then ignored.
  std::vector<std::string> x_categories;
};

/// The default colour of series `index`: ten distinct colours, then again from the first.
[[nodiscard]] Rgb chart_color(std::size_t index);

/// Where render_chart puts the data of a chart at a size.
struct ChartFrame {
  // The plot's box in pixels; the axes run along its left and bottom edges.
  int left = 0, top = 0, right = 0, bottom = 0;
  // Pixels between the box and where the axis ends map: room for the markers at the ends
  // (a categorical x axis has its half category of room instead: inset_x 0).
  double inset_x = 0.0, inset_y = 0.0;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;  // the axis ends, data units
  /// The pixel (x to the right, y down, fractional) where data point `p` is drawn.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& p) const;
};

/// The frame render_chart(chart, width, height) draws in; the same checks and errors.
[[nodiscard]] ChartFrame chart_frame(const Chart& chart, int width = 1000, int height = 600);

/// Draws the chart: the title on top, the y label above the y axis, the x label under the
/// x axis and the legend (the series with a label, in order) below it, outside the data;
/// text too long for the image is cut, ending in "...", and a legend too long for a quarter
/// of the height ends in "(+N more)".
/// Without any drawable point, the axes span 0..1 (or the fixed range) and "no data" is
/// written in the middle. A single x or y value is padded to a range around it. The same
/// chart and size give the same pixels. Throws InputError for a size outside 200x150 to
/// 8192x8192 or a fixed range whose minimum is not below its maximum.
[[nodiscard]] Image render_chart(const Chart& chart, int width = 1000, int height = 600);

}  // namespace groundstar::render
