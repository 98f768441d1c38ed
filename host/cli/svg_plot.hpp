#pragma once
// A small SVG plotting kit for pages of time plots (`harmoni log report`): a fixed page layout,
// data-to-pixel axes with round ticks, colours, lines decimated for drawing and broken at gaps,
// grey bands where records were lost, state-change markers, legends, and stacked time panels on
// one shared time axis. Everything returns SVG text; nothing here knows the log format.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace harmoni::cli::svg {

// printf into a std::string, any length.
std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
// Text for an element or a single-quoted attribute value.
std::string html_escape(const std::string& s);
// A pixel coordinate: one decimal, without a trailing ".0" (the paths are most of the page).
std::string px_num(double v);

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- colour

// The n-th line of a panel (or track of a map): the same colour in every panel.
const char* color(std::size_t k);
// The n-th lane of a flags strip (red is kept for fault flags).
const char* lane_color(std::size_t k);
// One colour per state value (an integral value in [0, 255]), grey for anything else.
const char* state_color(double v);

// ---- the page layout: every figure is kW wide, the plot box kPlotW wide at x = kL, the legend
// in the kR to its right, a kTitleH title above and a kAxisH time axis below.
constexpr double kW = 920, kL = 64, kR = 176, kTitleH = 26, kAxisH = 34;
constexpr double kPlotW = kW - kL - kR;

// ---- scales

// Round tick values (1, 2 or 5 times a power of ten) in [lo, hi], about `want` of them.
std::vector<double> nice_ticks(double lo, double hi, int want);

// A plot's data range and its box in pixels (y up).
struct Axes {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double left = 0, top = 0, width = 1, height = 1;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

// ---- the shared time axis: its range, the state spans and the gaps

struct StateSpan {
  double t0 = 0, t1 = 0;
  double state = 0;  // the sample's state value (the firmware's mode)
};
// Records lost (a dropout): from the first frame that lost its records to the frame logging
// resumed with.
struct Gap {
  double t0 = 0, t1 = 0;
  std::uint64_t first_frame = 0;
  std::uint32_t lost_frames = 0;
};
struct TimeAxis {
  double t0 = 0, t1 = 1;
  std::vector<StateSpan> spans;
  std::vector<Gap> gaps;  // in time order

  // The first gap that starts after time a, or null (a binary search: a long log may hold many).
  const Gap* first_after(double a) const {
    const auto it = std::upper_bound(gaps.begin(), gaps.end(), a,
                                     [](double v, const Gap& g) { return v < g.t0; });
    return it != gaps.end() ? &*it : nullptr;
  }
  // Records were lost between two samples at times a < b: nothing may be drawn across.
  bool gap_between(double a, double b) const {
    const Gap* g = first_after(a);
    return g != nullptr && g->t0 <= b;
  }
  // The start of the first gap in (a, b], or b when none starts there.
  double hold_until(double a, double b) const { return gap_between(a, b) ? first_after(a)->t0 : b; }
};

// The plot box of a time plot at `top`, spanning the time axis.
Axes time_axes(const TimeAxis& ta, double top, double height);

// ---- lines

struct Pt {
  double x = 0, y = 0;
};
using Piece = std::vector<Pt>;  // one unbroken stretch of a line, in pixels

// Drawing tolerance: a point this close to the line its neighbours draw adds nothing visible.
constexpr double kTolPx = 0.25;

// Keeps a point only where leaving it out would move the line by more than kTolPx, so a smooth
// stretch costs a few points and a spike keeps its tip.
Piece simplify(const Piece& in);
// Pieces as one SVG path: "M x y L x y x y ... M ...".
std::string path_data(const std::vector<Piece>& pieces);

// Sample i is drawn: no mask, or the mask is set there.
inline bool drawn(const std::vector<char>* valid, std::size_t i) {
  return valid == nullptr || (*valid)[i] != 0;
}

// A time series as drawn: in every pixel column its smallest and largest sample, in time order,
// so a one-sample spike stays visible; then simplify(). A masked or non-finite sample breaks
// the line, and so does a gap.
std::vector<Piece> time_pieces(const std::vector<double>& t, const std::vector<double>& y,
                               const std::vector<char>* valid, const Axes& ax, const TimeAxis& ta);
// An x-y track as drawn, each piece simplify()'d: broken at a masked or non-finite sample and,
// when `t` (the samples' times) is given, at a gap.
std::vector<Piece> xy_pieces(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<char>* valid, const std::vector<double>* t,
                             const Axes& ax, const TimeAxis& ta);

// ---- figure parts

// The <svg> element with its title; the caller closes it.
std::string svg_open(const std::string& id, double h, const std::string& title);
// The k-th legend entry right of the plot box: a colour square and the label.
std::string legend_entry(std::size_t k, double top, const char* c, const std::string& label);
// The plot box's frame.
std::string box(const Axes& ax);
// Value ticks on the y axis, with faint grid lines if `grid`.
std::string y_ticks(const Axes& ax, int want, bool grid);
// Ticks on the x axis; grid lines if `grid`, the values below the box if `labels`.
std::string x_ticks(const Axes& ax, int want, bool grid, bool labels);
// Faint dashed lines where the state changes, in the new state's colour (at most one a column).
std::string state_markers(const Axes& ax, const TimeAxis& ta);
// Grey bands where records were lost, at least a pixel wide; gaps less than a pixel apart share
// one band, so a log with thousands of them stays a small page.
std::string gap_bands(const Axes& ax, const TimeAxis& ta);

// ---- stacked time panels

struct Line {
  std::string label;
  const std::vector<double>* y = nullptr;
  const std::vector<char>* valid = nullptr;  // drawn where set; null: every sample
};
struct Panel {
  std::string label;  // heads the panel's legend
  std::vector<Line> lines;
};

// Panels stacked on one time axis, each with its own y axis and legend; the gaps and the state
// changes of `ta` are marked in every panel.
std::string time_figure(const std::string& id, const std::string& title,
                        const std::vector<double>& t, const std::vector<Panel>& panels,
                        const TimeAxis& ta);

}  // namespace harmoni::cli::svg
