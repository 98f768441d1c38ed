// The SVG plotting kit of `harmoni log report` (host/cli/svg_plot.hpp): decimation keeps every
// pixel column's extremes, lines break at gaps and at missing samples, gaps share bands.
#include "host/cli/svg_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace harmoni::cli::svg {
namespace {

// A 10 px wide, 100 px high plot of t in [0, 1), y in [-20, 20].
Axes small_axes() {
  Axes ax;
  ax.x0 = 0, ax.x1 = 1, ax.y0 = -20, ax.y1 = 20;
  ax.left = 0, ax.top = 0, ax.width = 10, ax.height = 100;
  return ax;
}

std::size_t count_of(const std::string& s, char c) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), c));
}

TEST(SvgPlot, DecimationKeepsEachPixelColumnsSmallestAndLargestSample) {
  const Axes ax = small_axes();
  const TimeAxis ta;  // no gaps
  // 100 samples in each of the 10 columns: small noise, one spike up and one down per column,
  // of a size that differs from column to column.
  std::vector<double> t, y;
  for (int i = 0; i < 1000; ++i) {
    const int col = i / 100, k = i % 100;
    t.push_back((i + 0.5) / 1000.0);
    y.push_back(k == 37 ? 5.0 + col : k == 71 ? -3.0 - col : 0.01 * std::sin(i));
  }
  const std::vector<Piece> pieces = time_pieces(t, y, nullptr, ax, ta);
  ASSERT_EQ(pieces.size(), 1u);
  const Piece& p = pieces[0];
  EXPECT_LE(p.size(), 20u) << "at most two points a column";
  for (int col = 0; col < 10; ++col) {
    bool has_max = false, has_min = false;
    for (const Pt& q : p) {
      if (q.x != col) continue;
      has_max |= q.y == ax.py(5.0 + col);
      has_min |= q.y == ax.py(-3.0 - col);
    }
    EXPECT_TRUE(has_max) << "column " << col << " lost its largest sample";
    EXPECT_TRUE(has_min) << "column " << col << " lost its smallest sample";
  }
  // In time order within a column: the spike up (k = 37) before the one down (k = 71).
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (p[i].x == p[i + 1].x) {
      EXPECT_LT(p[i].y, p[i + 1].y) << "column " << p[i].x;
    }
  }
}

TEST(SvgPlot, ATimeLineBreaksAtAGapAndAtAMissingSample) {
  const Axes ax = small_axes();
  TimeAxis ta;
  ta.gaps.push_back(Gap{0.40, 0.60, 400, 200});
  std::vector<double> t, y;
  for (int i = 0; i < 100; ++i) {
    if (i >= 40 && i < 60) continue;  // the frames that lost their records; 0.6 s has them again
    t.push_back(i / 100.0);
    y.push_back(i / 100.0);
  }
  std::vector<Piece> pieces = time_pieces(t, y, nullptr, ax, ta);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_LE(pieces[0].back().x, ax.px(0.40));
  EXPECT_GE(pieces[1].front().x, std::floor(ax.px(0.60)));
  EXPECT_EQ(count_of(path_data(pieces), 'M'), 2u) << "one move-to a piece";

  // A non-finite sample breaks the line too; without the gap there is one line again.
  ta.gaps.clear();
  EXPECT_EQ(time_pieces(t, y, nullptr, ax, ta).size(), 1u);
  y[10] = NAN;
  EXPECT_EQ(time_pieces(t, y, nullptr, ax, ta).size(), 2u);
}

TEST(SvgPlot, ATrackBreaksAtAMaskedSampleAndAtAGapBetweenItsTimes) {
  Axes ax = small_axes();
  ax.x1 = 10;
  std::vector<double> x, y, t;
  for (int i = 0; i < 10; ++i) {
    x.push_back(i);
    y.push_back(i % 2 == 0 ? 10.0 : -10.0);  // a zigzag: simplify() keeps every point
    t.push_back(i);
  }
  TimeAxis ta;
  std::vector<char> valid(10, 1);
  auto pieces = xy_pieces(x, y, &valid, &t, ax, ta);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 10u);
  valid[4] = 0;
  pieces = xy_pieces(x, y, &valid, &t, ax, ta);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].size(), 4u);
  EXPECT_EQ(pieces[1].size(), 5u);
  valid[4] = 1;
  ta.gaps.push_back(Gap{6.5, 6.7, 6500, 200});
  pieces = xy_pieces(x, y, &valid, &t, ax, ta);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].back().x, ax.px(6));
  EXPECT_EQ(pieces[1].front().x, ax.px(7));
  // Without the times the gap is not known, and the track is one line.
  EXPECT_EQ(xy_pieces(x, y, &valid, nullptr, ax, ta).size(), 1u);
}

TEST(SvgPlot, GapsLessThanAPixelApartShareOneBand) {
  Axes ax = small_axes();
  ax.width = 100;  // 10 ms a pixel
  TimeAxis ta;
  ta.gaps = {Gap{0.100, 0.102, 100, 2}, Gap{0.105, 0.106, 105, 1}, Gap{0.500, 0.510, 500, 10}};
  const std::string bands = gap_bands(ax, ta);
  EXPECT_NE(bands.find("2 dropouts: 3 frames of records lost from frame 100"), std::string::npos)
      << bands;
  EXPECT_NE(bands.find("dropout: 10 frames of records lost from frame 500"), std::string::npos)
      << bands;
  std::size_t rects = 0;
  for (std::size_t at = bands.find("<rect"); at != std::string::npos;
       at = bands.find("<rect", at + 1)) {
    ++rects;
  }
  EXPECT_EQ(rects, 2u);
}

TEST(SvgPlot, TicksAreRoundNumbersInsideTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-3.0, 17.0, 4), (std::vector<double>{0, 5, 10, 15}));
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 4).empty());
  EXPECT_TRUE(nice_ticks(0.0, NAN, 4).empty());
}

}  // namespace
}  // namespace harmoni::cli::svg
