// render_chart: series drawn where their points map, fixed ranges, NaN gaps, categorical
// axes, legends, bad sizes and determinism.

#include "groundstar/render/chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "groundstar/common/error.hpp"
#include "support/test_util.hpp"

namespace groundstar::render {
namespace {

using ::groundstar::testing::FailsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Rgb kRed{220, 20, 20}, kBlue{20, 40, 220}, kGreen{20, 180, 40};

// Pixels of colour `c` (within a small tolerance: lines are anti-aliased) in a box.
int count_near(const Image& img, Rgb c, int x0, int y0, int x1, int y1, int tol = 40) {
  int n = 0;
  for (int y = std::max(y0, 0); y <= std::min(y1, img.height() - 1); ++y) {
    for (int x = std::max(x0, 0); x <= std::min(x1, img.width() - 1); ++x) {
      const Rgb p = img.at(x, y);
      n += std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol;
    }
  }
  return n;
}

int count_all(const Image& img, Rgb c) {
  return count_near(img, c, 0, 0, img.width() - 1, img.height() - 1);
}

// The pixel data point `p` maps to.
Rgb at(const Image& img, const ChartFrame& f, Eigen::Vector2d p) {
  const Eigen::Vector2d q = f.to_pixel(p);
  return img.at(int(std::floor(q.x())), int(std::floor(q.y())));
}

// Whether a pixel near where `p` maps has colour `c`.
bool near(const Image& img, const ChartFrame& f, Eigen::Vector2d p, Rgb c, int r = 2) {
  const Eigen::Vector2d q = f.to_pixel(p);
  return count_near(img, c, int(q.x()) - r, int(q.y()) - r, int(q.x()) + r, int(q.y()) + r) > 0;
}

Chart two_series() {
  Chart c;
  c.title = "test chart";
  c.x_label = "x [m]";
  c.y_label = "y [%]";
  c.y_min = 0.0;
  c.y_max = 100.0;
  c.x_min = 0.0;
  c.x_max = 10.0;
  c.series.push_back({"red", {{0, 0}, {10, 100}}, kRed, true, true, false});
  c.series.push_back({"blue", {{0, 100}, {10, 0}}, kBlue, true, false, true});
  return c;
}

TEST(Chart, SeriesAreDrawnInTheirColourWhereTheirPointsMap) {
  Chart c = two_series();
  c.series.clear();
  // Markers only, no legend: red at (2, 25) and (5, 60), blue at (8, 75).
  c.series.push_back({"", {{2, 25}, {5, 60}}, kRed, false, true, false});
  c.series.push_back({"", {{8, 75}}, kBlue, false, true, false});
  const Image img = render_chart(c, 600, 400);
  const ChartFrame f = chart_frame(c, 600, 400);
  // The fixed ranges are kept and the frame lies inside the image.
  EXPECT_EQ(f.x_lo, 0.0);
  EXPECT_EQ(f.x_hi, 10.0);
  EXPECT_EQ(f.y_lo, 0.0);
  EXPECT_EQ(f.y_hi, 100.0);
  EXPECT_GT(f.left, 0);
  EXPECT_LT(f.right, 600);
  EXPECT_GT(f.top, 0);
  EXPECT_LT(f.bottom, 400);
  EXPECT_EQ(at(img, f, {2, 25}), kRed);
  EXPECT_EQ(at(img, f, {5, 60}), kRed);
  EXPECT_EQ(at(img, f, {8, 75}), kBlue);
  // Between them (no lines) the plot is background or grid, not a series' colour.
  EXPECT_FALSE(near(img, f, {3.5, 42.5}, kRed, 3));
  // The axes: dark along the left and bottom edges of the frame.
  const Rgb axis = img.at(f.left, (f.top + f.bottom) / 2);
  EXPECT_LT(axis.r, 100);
  const Rgb base = img.at((f.left + f.right) / 2, f.bottom);
  EXPECT_LT(base.r, 100);
  // Unlabelled series stay out of the legend: nothing red below the plot.
  EXPECT_EQ(count_near(img, kRed, 0, f.bottom + 2, 600, 400), 0);
}

TEST(Chart, LinesJoinThePointsAndTheLegendNamesTheSeries) {
  const Chart c = two_series();
  const Image img = render_chart(c, 600, 400);
  const ChartFrame f = chart_frame(c, 600, 400);
  // Red solid from (0, 0) to (10, 100), blue dashed from (0, 100) to (10, 0).
  EXPECT_EQ(at(img, f, {0, 0}), kRed);  // a marker
  EXPECT_TRUE(near(img, f, {2.5, 25}, kRed));
  EXPECT_TRUE(near(img, f, {7.5, 75}, kRed));
  // The dashed line: blue somewhere along each stretch of it, with gaps between the dashes.
  int blue = 0, white = 0;
  for (double x = 0.5; x < 9.5; x += 0.05) {
    const Rgb p = at(img, f, {x, 100 - 10 * x});
    blue += p == kBlue;
    white += p == Rgb{255, 255, 255};
  }
  EXPECT_GT(blue, 20);
  EXPECT_GT(white, 20);
  // The legend: both colours below the plot.
  EXPECT_GT(count_near(img, kRed, 0, f.bottom + 2, 600, 400), 10);
  EXPECT_GT(count_near(img, kBlue, 0, f.bottom + 2, 600, 400), 10);
}

TEST(Chart, AFixedYRangeIsKeptAndPointsOutsideItAreClipped) {
  Chart c = two_series();
  c.series = {{"", {{0, 50}, {10, 50}}, kRed, true, false, false},
              {"", {{0, 150}, {10, 150}}, kBlue, true, true, false},
              {"", {{0, 20}, {10, 20}}, kGreen, true, false, false}};
  const Image img = render_chart(c, 600, 400);
  const ChartFrame f = chart_frame(c, 600, 400);
  EXPECT_EQ(f.y_lo, 0.0);
  EXPECT_EQ(f.y_hi, 100.0);
  EXPECT_TRUE(near(img, f, {5, 50}, kRed));
  EXPECT_TRUE(near(img, f, {5, 20}, kGreen));
  // 150 % is above the fixed 0..100: not drawn anywhere.
  EXPECT_EQ(count_all(img, kBlue), 0);
  // Without the fixed range the axis follows the data: 150 is inside it.
  Chart free = c;
  free.y_min.reset();
  free.y_max.reset();
  const ChartFrame g = chart_frame(free, 600, 400);
  EXPECT_LE(g.y_lo, 20.0);
  EXPECT_GE(g.y_hi, 150.0);
  EXPECT_TRUE(near(render_chart(free, 600, 400), g, {5, 150}, kBlue));
}

TEST(Chart, NaNPointsLeaveAGap) {
  Chart c = two_series();
  c.series = {{"", {{0, 50}, {4, 50}, {5, kNaN}, {6, 50}, {10, 50}}, kRed, true, false, false}};
  const Image img = render_chart(c, 600, 400);
  const ChartFrame f = chart_frame(c, 600, 400);
  EXPECT_TRUE(near(img, f, {2, 50}, kRed));
  EXPECT_TRUE(near(img, f, {8, 50}, kRed));
  EXPECT_FALSE(near(img, f, {4.5, 50}, kRed));
  EXPECT_FALSE(near(img, f, {5, 50}, kRed));
  EXPECT_FALSE(near(img, f, {5.5, 50}, kRed));
  // A NaN x is a gap too.
  c.series[0].points[2] = {kNaN, 50};
  const Image img2 = render_chart(c, 600, 400);
  EXPECT_FALSE(near(img2, f, {5, 50}, kRed));
  EXPECT_TRUE(near(img2, f, {8, 50}, kRed));
}

TEST(Chart, CategoricalAxisPutsEachCategoryOnItsOwnTick) {
  Chart c;
  c.x_categories = {"0", "0.5", "1", "2", "5", "10"};
  c.y_min = 0.0;
  c.y_max = 1.0;
  c.series = {{"", {{0, 0.5}, {1, kNaN}, {5, 0.5}}, kRed, false, true, false}};
  const Image img = render_chart(c, 700, 300);
  const ChartFrame f = chart_frame(c, 700, 300);
  // Half a category of room at each end: six equal slots across the frame.
  EXPECT_EQ(f.inset_x, 0.0);
  EXPECT_DOUBLE_EQ(f.x_lo, -0.5);
  EXPECT_DOUBLE_EQ(f.x_hi, 5.5);
  const double slot = (f.right - f.left) / 6.0;
  EXPECT_NEAR(f.to_pixel({0, 0.5}).x(), f.left + 0.5 * slot, 1e-9);
  EXPECT_NEAR(f.to_pixel({5, 0.5}).x(), f.right - 0.5 * slot, 1e-9);
  EXPECT_EQ(at(img, f, {0, 0.5}), kRed);
  EXPECT_EQ(at(img, f, {5, 0.5}), kRed);
  // Every category's label under its tick: dark pixels below the axis at each.
  for (int i = 0; i < 6; ++i) {
    const int x = int(f.to_pixel({double(i), 0}).x());
    int ink = 0;
    for (int y = f.bottom + 2; y < f.bottom + 14; ++y) {
      for (int dx = -8; dx <= 8; ++dx) ink += img.at(x + dx, y).r < 100;
    }
    EXPECT_GT(ink, 3) << "category " << i;
  }
}

TEST(Chart, EmptySeriesSinglePointsAndNoDataAreDrawn) {
  Chart c;
  c.title = "nothing";
  const ChartFrame none = chart_frame(c, 300, 200);
  EXPECT_EQ(none.x_lo, 0.0);
  EXPECT_EQ(none.x_hi, 1.0);
  EXPECT_NO_THROW(render_chart(c, 300, 200));
  c.series = {{"empty", {}, kRed, true, true, false}};
  EXPECT_NO_THROW(render_chart(c, 300, 200));
  // One point: a padded range around it, the marker inside the frame.
  c.series = {{"", {{3, 7}}, kBlue, true, true, false}};
  const ChartFrame one = chart_frame(c, 300, 200);
  EXPECT_LT(one.x_lo, 3.0);
  EXPECT_GT(one.x_hi, 3.0);
  EXPECT_LT(one.y_lo, 7.0);
  EXPECT_GT(one.y_hi, 7.0);
  EXPECT_EQ(at(render_chart(c, 300, 200), one, {3, 7}), kBlue);
  // Zero is padded too.
  c.series = {{"", {{0, 0}}, kBlue, true, true, false}};
  EXPECT_EQ(at(render_chart(c, 300, 200), chart_frame(c, 300, 200), {0, 0}), kBlue);
  c.series = {{"", {{kNaN, kNaN}}, kBlue, true, true, false}};
  EXPECT_EQ(count_all(render_chart(c, 300, 200), kBlue), 0);
  // All data below a fixed minimum: the free maximum moves above it, the points are clipped.
  c.series = {{"", {{1, -5}, {2, -6}}, kBlue, true, true, false}};
  c.y_min = 0.0;
  const ChartFrame below = chart_frame(c, 300, 200);
  EXPECT_EQ(below.y_lo, 0.0);
  EXPECT_GE(below.y_hi, 1.0);
  EXPECT_EQ(count_all(render_chart(c, 300, 200), kBlue), 0);
}

TEST(Chart, ManySeriesGetDistinctColoursAndTheLegendStaysInTheImage) {
  Chart c;
  for (int i = 0; i < 40; ++i) {
    ChartSeries s;  // palette colour
    s.label = "series number " + std::to_string(i);
    s.points = {{0, double(i)}, {1, double(i)}};
    c.series.push_back(s);
  }
  const Image img = render_chart(c, 400, 300);
  EXPECT_EQ(img.width(), 400);
  // The legend is capped (the rest summarised) so the plot keeps most of the height.
  const ChartFrame f = chart_frame(c, 400, 300);
  EXPECT_GT(f.bottom - f.top, 300 / 2);
  // Each series in its palette colour, where its line runs.
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_TRUE(near(img, f, {0.5, double(i)}, chart_color(i), 1)) << i;
  }
  for (std::size_t i = 0; i < 10; ++i) {
    for (std::size_t j = i + 1; j < 10; ++j) EXPECT_FALSE(chart_color(i) == chart_color(j));
  }
  EXPECT_EQ(chart_color(10), chart_color(0));
}

TEST(Chart, BadSizesAndRangesAreClearErrors) {
  const Chart c = two_series();
  EXPECT_TRUE(FailsWith([&] { (void)render_chart(c, 10, 10); }, {"10x10"}));
  EXPECT_TRUE(FailsWith([&] { (void)render_chart(c, 9000, 600); }, {"9000x600"}));
  EXPECT_TRUE(FailsWith([&] { (void)render_chart(c, 600, -1); }, {"600x-1"}));
  Chart bad = c;
  bad.y_min = 5.0;
  bad.y_max = 5.0;
  EXPECT_TRUE(FailsWith([&] { (void)render_chart(bad, 600, 400); }, {"y range"}));
}

TEST(Chart, ASpanARoundingErrorAboveARoundOneGetsItsAxis) {
  // 0.1 + 0.2 is 0.30000000000000004: its axis is 0.3's (ticks every 0.05 m), not a
  // coarser one.
  Chart round, noisy;
  ChartSeries h;
  h.label = "h";
  h.points = {{0.0, 0.0}, {1.0, 0.3}};
  round.series.push_back(h);
  h.points[1].y() = 0.1 + 0.2;
  noisy.series.push_back(h);
  ASSERT_NE(0.1 + 0.2, 0.3);
  const ChartFrame a = chart_frame(round), b = chart_frame(noisy);  // the sweep plots' size
  EXPECT_DOUBLE_EQ(a.y_hi, b.y_hi);
  EXPECT_DOUBLE_EQ(a.y_lo, b.y_lo);
  EXPECT_EQ(hash_pixels(render_chart(round)), hash_pixels(render_chart(noisy)));
}

TEST(Chart, TheSameChartGivesTheSamePixels) {
  const Chart c = two_series();
  const Image a = render_chart(c, 640, 480), b = render_chart(c, 640, 480);
  EXPECT_EQ(hash_pixels(a), hash_pixels(b));
  EXPECT_EQ(encode_png(a), encode_png(b));
  Chart other = c;
  other.series[0].points[1].y() = 90;
  EXPECT_NE(hash_pixels(render_chart(other, 640, 480)), hash_pixels(a));
}

}  // namespace
}  // namespace groundstar::render
