#include "groundstar/render/chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "groundstar/common/error.hpp"
#include "ticks.hpp"

namespace groundstar::render {
namespace {

using detail::format_tick;
using detail::nice_step;

// The profile's colours, so the plots of one run look like one family.
constexpr Rgb kInk{30, 30, 30}, kGrid{225, 225, 225}, kBackground{255, 255, 255};

bool finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// One axis: its ends in data units and the spacing of its ticks.
struct Axis {
  double lo = 0.0, hi = 1.0, step = 0.5;
};

// Ends from the data range [dmin, dmax] (empty when dmin > dmax) unless fixed; a free end is
// widened to a whole tick step so the grid closes the plot, and a zero-width range is padded
// (a single value would otherwise divide by zero when mapped).
Axis make_axis(double dmin, double dmax, std::optional<double> fixed_lo,
               std::optional<double> fixed_hi, int target, const char* name) {
  if (fixed_lo && fixed_hi && !(*fixed_lo < *fixed_hi)) {
    throw InputError(std::string("chart ") + name + " range " + format_tick(*fixed_lo, 1e-3) +
                     " to " + format_tick(*fixed_hi, 1e-3) + ": the minimum must be below the " +
                     "maximum");
  }
  if (dmin > dmax) {  // no data: a unit range at the fixed end, if any
    dmin = fixed_lo ? *fixed_lo : fixed_hi ? *fixed_hi - 1.0 : 0.0;
    dmax = dmin + 1.0;
  }
  double lo = fixed_lo.value_or(dmin), hi = fixed_hi.value_or(dmax);
  if (!(lo < hi)) {
    // One value, or the data all beyond a fixed end: the free end(s) move away from it.
    const auto pad = [](double v) { return v != 0.0 ? 0.25 * std::abs(v) : 1.0; };
    if (fixed_lo) {
      hi = lo + pad(lo);
    } else if (fixed_hi) {
      lo = hi - pad(hi);
    } else {
      const double v = lo;
      lo = v - pad(v);
      hi = v + pad(v);
    }
  }
  Axis a;
  a.step = nice_step(hi - lo, target);
  a.lo = fixed_lo ? lo : std::floor(lo / a.step + 1e-9) * a.step;
  a.hi = fixed_hi ? hi : std::ceil(hi / a.step - 1e-9) * a.step;
  if (!(a.lo < a.hi)) a.hi = a.lo + a.step;
  return a;
}

// Tick values of a numeric axis: whole multiples of the step inside [lo, hi], computed from
// their index (not summed) so they are exact and the same every time.
std::vector<double> ticks_of(const Axis& a) {
  std::vector<double> t;
  const long first = long(std::ceil(a.lo / a.step - 1e-9));
  const long last = long(std::floor(a.hi / a.step + 1e-9));
  for (long k = first; k <= last && t.size() < 100; ++k) t.push_back(double(k) * a.step);
  return t;
}

// Liang-Barsky: clips the segment to the rectangle; false if nothing of it is inside.
bool clip_segment(double& x0, double& y0, double& x1, double& y1, double left, double top,
                  double right, double bottom) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - left, right - x0, y0 - top, bottom - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const double ax = x0, ay = y0;
  x0 = ax + t0 * dx;
  y0 = ay + t0 * dy;
  x1 = ax + t1 * dx;
  y1 = ay + t1 * dy;
  return true;
}

// A marker centred at (x, y), `r` pixels from centre to edge: a disc, square, diamond or
// triangle by `shape`, so series stay apart where colours are hard to tell. Anti-aliased by
// 4x4 samples a pixel.
void draw_marker(Image& img, double x, double y, double r, int shape, Rgb c) {
  const auto inside = [&](double dx, double dy) {
    switch (shape % 4) {
      case 0:
        return dx * dx + dy * dy <= r * r;
      case 1:
        return std::abs(dx) <= 0.85 * r && std::abs(dy) <= 0.85 * r;
      case 2:
        return std::abs(dx) + std::abs(dy) <= 1.2 * r;
      default:  // pointing up: apex at -r, base at +0.8r
        return dy <= 0.8 * r && std::abs(dx) <= (dy + r) * 0.6;
    }
  };
  const int x0 = int(std::floor(x - r - 1)), x1 = int(std::ceil(x + r + 1));
  const int y0 = int(std::floor(y - r - 1)), y1 = int(std::ceil(y + r + 1));
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      int hits = 0;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          hits += inside(px + (sx + 0.5) / 4.0 - x, py + (sy + 0.5) / 4.0 - y);
        }
      }
      if (hits) img.blend(px, py, c, hits / 16.0);
    }
  }
}

// The box lines and markers are clipped to, in pixels.
struct Box {
  double left, top, right, bottom;
};

// Segment a-b of a series' line, clipped to `box`. Dashed, the on/off pattern continues from
// `phase` (pixels into it) so a line of many short segments still shows dashes; returns the
// phase at b.
double draw_series_segment(Image& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Box& box, Rgb c, bool dashed, int scale, double phase) {
  const double thickness = 2.0 * scale, dash = 5.0 * scale, period = 2 * dash;
  const auto piece = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    double x0 = p.x(), y0 = p.y(), x1 = q.x(), y1 = q.y();
    if (clip_segment(x0, y0, x1, y1, box.left, box.top, box.right, box.bottom)) {
      draw_line(img, x0, y0, x1, y1, c, thickness);
    }
  };
  const double len = (b - a).norm();
  if (!dashed) {
    piece(a, b);
    return phase;
  }
  if (len <= 0.0) return phase;
  for (double s = 0.0; s < len;) {
    const double at = std::fmod(phase + s, period);
    const bool on = at < dash;
    const double step = std::max(std::min(len - s, (on ? dash : period) - at), 1e-6);
    if (on) piece(a + (b - a) * (s / len), a + (b - a) * (std::min(s + step, len) / len));
    s += step;
  }
  return std::fmod(phase + len, period);
}

// A coordinate for an axis-parallel line `thickness` pixels wide that covers whole pixels,
// so axes and grid are crisp rather than two half-tone rows.
double crisp(double v, int thickness) {
  return thickness % 2 ? std::floor(v) + 0.5 : std::round(v);
}

// `text` cut to `max_width` pixels, "..." marking the cut, so a long title or label stays
// inside the image rather than running off its edge.
std::string fit_text(const std::string& text, int max_width, int scale) {
  if (text_width(text, scale) <= max_width) return text;
  const int cell = text_width("x", scale);
  const std::size_t keep = std::size_t(std::max(0, max_width / cell - 3));
  return text.substr(0, std::min(keep, text.size())) + "...";
}

// A legend entry placed in the rows under the x label.
struct LegendItem {
  std::size_t series = 0;  // index into chart.series; npos: the "+N more" note
  std::string text;
  int x = 0, row = 0;
};

constexpr std::size_t kNote = std::numeric_limits<std::size_t>::max();

// Lays the labelled series out in rows from x = `left`, wrapping at `right`; at most
// `max_rows` rows, the rest summarised as "(+N more)" at the end of the last row.
std::vector<LegendItem> layout_legend(const Chart& chart, int left, int right, int max_rows,
                                      int scale) {
  const int swatch = 22 * scale, gap = 4 * scale, spacing = 18 * scale;
  const auto width_of = [&](const LegendItem& it) {
    return (it.series == kNote ? 0 : swatch + gap) + text_width(it.text, scale);
  };
  std::vector<LegendItem> items;
  int x = left, row = 0;
  std::size_t labelled = 0, placed = 0;
  for (const ChartSeries& s : chart.series) labelled += !s.label.empty();
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    if (chart.series[i].label.empty()) continue;
    LegendItem it{i, fit_text(chart.series[i].label, right - left - swatch - gap, scale), 0, 0};
    const int w = width_of(it);
    if (x > left && x + w > right) {
      if (row + 1 >= max_rows) break;
      ++row;
      x = left;
    }
    it.x = x;
    it.row = row;
    items.push_back(it);
    ++placed;
    x += w + spacing;
  }
  if (placed < labelled) {
    // Make room on the last row for the note, dropping entries from its end.
    LegendItem note{kNote, "", 0, row};
    for (;;) {
      note.text = "(+" + std::to_string(labelled - items.size()) + " more)";
      const int end = items.empty() || items.back().row != row
                          ? left
                          : items.back().x + width_of(items.back()) + spacing;
      if (end + width_of(note) <= right || items.empty() || items.back().row != row) {
        note.x = end;
        break;
      }
      items.pop_back();
    }
    items.push_back(note);
  }
  return items;
}

// Everything render_chart places before drawing: one function, so chart_frame and the
// drawing agree by construction.
struct Layout {
  int scale = 1;
  bool categorical = false;
  bool any = false;  // a drawable point exists
  Axis xa, ya;
  std::vector<double> y_ticks;
  std::vector<LegendItem> legend;
  int title_y = 0, y_label_y = 0, legend_top = 0, row_h = 0;
  ChartFrame frame;
};

Layout layout_chart(const Chart& chart, int width, int height) {
  if (width < 200 || height < 150 || width > 8192 || height > 8192) {
    throw InputError("chart size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": must be from 200x150 to 8192x8192");
  }
  Layout L;
  // Text and lines grow with the image, as the profile's do.
  L.scale = std::max(1, height / 300);
  const int scale = L.scale;
  L.categorical = !chart.x_categories.empty();

  double x_dmin = std::numeric_limits<double>::infinity(), x_dmax = -x_dmin;
  double y_dmin = x_dmin, y_dmax = x_dmax;
  for (const ChartSeries& s : chart.series) {
    for (const Eigen::Vector2d& p : s.points) {
      if (!finite(p)) continue;
      L.any = true;
      x_dmin = std::min(x_dmin, p.x());
      x_dmax = std::max(x_dmax, p.x());
      y_dmin = std::min(y_dmin, p.y());
      y_dmax = std::max(y_dmax, p.y());
    }
  }

  // Vertical layout: title, y label, plot, tick labels, x label, legend rows.
  L.title_y = 5 * scale;
  L.y_label_y = 17 * scale;
  ChartFrame& f = L.frame;
  f.top = (chart.y_label.empty() ? 20 : 29) * scale;
  f.right = width - 16 * scale;
  const int y_target = std::clamp((height - f.top) / (45 * scale), 2, 8);
  L.ya = make_axis(y_dmin, y_dmax, chart.y_min, chart.y_max, y_target, "y");
  L.y_ticks = ticks_of(L.ya);
  int label_w = 0;
  for (const double v : L.y_ticks) {
    label_w = std::max(label_w, text_width(format_tick(v, L.ya.step), scale));
  }
  f.left = std::max(label_w + 8 * scale, 30 * scale);

  L.row_h = 12 * scale;
  const int max_rows = std::max(1, int(0.25 * height) / L.row_h);
  L.legend = layout_legend(chart, f.left, f.right, max_rows, scale);
  const int rows = L.legend.empty() ? 0 : L.legend.back().row + 1;
  L.legend_top = height - 4 * scale - rows * L.row_h;
  f.bottom = (rows ? L.legend_top - 4 * scale : height - 4 * scale) -
             (chart.x_label.empty() ? 14 : 24) * scale;

  // Data sit inside the box by a margin so markers at the ends are whole and off the axes.
  f.inset_x = L.categorical ? 0.0 : 8.0 * scale;
  f.inset_y = 8.0 * scale;
  if (L.categorical) {
    L.xa = {-0.5, double(chart.x_categories.size()) - 0.5, 1.0};
  } else {
    const int x_target = std::clamp((f.right - f.left) / (70 * scale), 2, 10);
    L.xa = make_axis(x_dmin, x_dmax, chart.x_min, chart.x_max, x_target, "x");
  }
  f.x_lo = L.xa.lo;
  f.x_hi = L.xa.hi;
  f.y_lo = L.ya.lo;
  f.y_hi = L.ya.hi;
  return L;
}

}  // namespace

Rgb chart_color(std::size_t index) {
  // Tableau 10: distinct hues, readable on white.
  static constexpr std::array<Rgb, 10> kPalette{{{31, 119, 180},
                                                 {214, 39, 40},
                                                 {44, 160, 44},
                                                 {255, 127, 14},
                                                 {148, 103, 189},
                                                 {140, 86, 75},
                                                 {227, 119, 194},
                                                 {127, 127, 127},
                                                 {188, 189, 34},
                                                 {23, 190, 207}}};
  return kPalette[index % kPalette.size()];
}

Eigen::Vector2d ChartFrame::to_pixel(const Eigen::Vector2d& p) const {
  return {left + inset_x + (right - left - 2 * inset_x) * (p.x() - x_lo) / (x_hi - x_lo),
          bottom - inset_y - (bottom - top - 2 * inset_y) * (p.y() - y_lo) / (y_hi - y_lo)};
}

ChartFrame chart_frame(const Chart& chart, int width, int height) {
  return layout_chart(chart, width, height).frame;
}

Image render_chart(const Chart& chart, int width, int height) {
  const Layout L = layout_chart(chart, width, height);
  const ChartFrame& f = L.frame;
  const int scale = L.scale, left = f.left, right = f.right, top = f.top, bottom = f.bottom;
  const bool categorical = L.categorical;
  const Axis &xa = L.xa, &ya = L.ya;
  Image img(width, height, kBackground);
  const auto X = [&](double v) { return f.to_pixel({v, ya.lo}).x(); };
  const auto Y = [&](double v) { return f.to_pixel({xa.lo, v}).y(); };

  const int text_room = width - 8 * scale;
  draw_text(img, 4 * scale, L.title_y, fit_text(chart.title, text_room, scale), kInk, scale);
  draw_text(img, 4 * scale, L.y_label_y, fit_text(chart.y_label, text_room, scale), kInk, scale);

  // Grid and tick labels.
  for (const double v : L.y_ticks) {
    const double y = Y(v);
    draw_line(img, left, crisp(y, 1), right, crisp(y, 1), kGrid);
    const std::string t = format_tick(v, ya.step);
    draw_text(img, left - text_width(t, scale) - 4 * scale, int(y) - 3 * scale, t, kInk, scale);
  }
  if (categorical) {
    // Every k-th label when they would touch; the grid keeps a line per category.
    const double spacing = (right - left) / double(chart.x_categories.size());
    int widest = 0;
    for (const std::string& c : chart.x_categories) widest = std::max(widest, text_width(c, scale));
    std::size_t every = 1;
    while (double(every) * spacing < widest + 6 * scale && every < chart.x_categories.size()) {
      ++every;
    }
    for (std::size_t i = 0; i < chart.x_categories.size(); ++i) {
      const double x = X(double(i));
      draw_line(img, crisp(x, 1), top, crisp(x, 1), bottom, kGrid);
      if (i % every) continue;
      const std::string& t = chart.x_categories[i];
      draw_text(img, int(x) - text_width(t, scale) / 2, bottom + 4 * scale, t, kInk, scale);
    }
  } else {
    for (const double v : ticks_of(xa)) {
      const double x = X(v);
      draw_line(img, crisp(x, 1), top, crisp(x, 1), bottom, kGrid);
      const std::string t = format_tick(v, xa.step);
      draw_text(img, int(x) - text_width(t, scale) / 2, bottom + 4 * scale, t, kInk, scale);
    }
  }
  if (!chart.x_label.empty()) {
    const std::string t = fit_text(chart.x_label, right - left, scale);
    draw_text(img, (left + right - text_width(t, scale)) / 2, bottom + 14 * scale, t, kInk, scale);
  }
  const double ax = crisp(left, scale), ay = crisp(bottom, scale);
  draw_line(img, ax, top, ax, ay, kInk, scale);
  draw_line(img, ax, ay, right, ay, kInk, scale);

  // The series, in order: a later one draws over an earlier one.
  const Box box{double(left), double(top), double(right), double(bottom)};
  const double marker_r = 3.5 * scale;
  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const ChartSeries& s = chart.series[si];
    const Rgb c = s.color.value_or(chart_color(si));
    if (s.lines) {
      double phase = 0.0;
      for (std::size_t i = 1; i < s.points.size(); ++i) {
        if (!finite(s.points[i - 1]) || !finite(s.points[i])) {  // a gap
          phase = 0.0;
          continue;
        }
        phase = draw_series_segment(img, f.to_pixel(s.points[i - 1]), f.to_pixel(s.points[i]), box,
                                    c, s.dashed, scale, phase);
      }
    }
    if (s.markers) {
      for (const Eigen::Vector2d& p : s.points) {
        if (!finite(p)) continue;
        const double x = X(p.x()), y = Y(p.y());
        if (x < left || x > right || y < top || y > bottom) continue;
        draw_marker(img, x, y, marker_r, int(si % 4), c);
      }
    }
  }
  if (!L.any) {
    const char* t = "no data";
    draw_text(img, (left + right - text_width(t, scale)) / 2, (top + bottom) / 2 - 4 * scale, t,
              kInk, scale);
  }

  // The legend: a line sample with the series' marker, then its label.
  const Box full{0.0, 0.0, double(width), double(height)};
  for (const LegendItem& it : L.legend) {
    const int y = L.legend_top + it.row * L.row_h;
    if (it.series == kNote) {
      draw_text(img, it.x, y, it.text, kInk, scale);
      continue;
    }
    const ChartSeries& s = chart.series[it.series];
    const Rgb c = s.color.value_or(chart_color(it.series));
    const double cy = y + 3.5 * scale, x0 = it.x, x1 = it.x + 22 * scale;
    if (s.lines) draw_series_segment(img, {x0, cy}, {x1, cy}, full, c, s.dashed, scale, 0.0);
    if (s.markers) draw_marker(img, (x0 + x1) / 2, cy, marker_r, int(it.series % 4), c);
    draw_text(img, it.x + 26 * scale, y, it.text, kInk, scale);
  }
  return img;
}

}  // namespace groundstar::render
