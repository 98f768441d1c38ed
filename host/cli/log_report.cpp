#include "host/cli/log_report.hpp"

#include <algorithm>
#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/crc32.hpp"
#include "firmware/core/executive.hpp"
#include "firmware/core/log_reader.hpp"
#include "firmware/core/params.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/common/atomic_file.hpp"
#include "host/cli/log_decode.hpp"

namespace harmoni::cli {
namespace {

// ---------------------------------------------------------------- report
//
// One page, top to bottom: the map under the base and reference trajectories; the mode timeline
// and the mode changes; grouped time plots (base vs reference, speed commands, haptic force,
// leader, torques, joints); the flags strip; events and parameter changes as tables; then a plot
// for every cycle column no group covers, so a new column never silently vanishes. Every time
// plot shares one time axis, so they line up under the timeline.

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') {
      o += "&lt;";
    } else if (c == '>') {
      o += "&gt;";
    } else if (c == '&') {
      o += "&amp;";
    } else if (c == '\'') {
      o += "&#39;";  // attribute values are single-quoted
    } else {
      o += c;
    }
  }
  return o;
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char b[256];
  va_list a;
  va_start(a, f);
  const int n = std::vsnprintf(b, sizeof b, f, a);
  va_end(a);
  if (n < 0) return {};
  if (static_cast<std::size_t>(n) < sizeof b) return std::string(b, static_cast<std::size_t>(n));
  std::string s(static_cast<std::size_t>(n) + 1, '\0');
  va_start(a, f);
  std::vsnprintf(&s[0], s.size(), f, a);
  va_end(a);
  s.resize(static_cast<std::size_t>(n));
  return s;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// A pixel coordinate: one decimal, without a trailing ".0" (the paths are most of the page).
std::string px_num(double v) {
  std::string s = fmt("%.1f", v);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s == "-0" ? "0" : s;
}

const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
// One colour per mode value: the timeline's spans and the mode-change markers in the plots.
const char* kModeColors[] = {"#4c78a8", "#f58518", "#54a24b", "#b279a2",
                             "#e45756", "#72b7b2", "#9d755d", "#eeca3b"};
// The flags strip's lanes; red is kept for the fault flags.
const char* kLaneColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf"};
const char* color(std::size_t k) { return kColors[k % std::size(kColors)]; }
const char* mode_color(int m) {
  return m < 0 ? "#999999" : kModeColors[static_cast<std::size_t>(m) % std::size(kModeColors)];
}

// ---- names for the numbers in the records

// An integral value in [0, max], else -1 (a damaged field or one from another build).
int small_int(double v, double max) {
  return v >= 0.0 && v <= max && v == std::floor(v) ? static_cast<int>(v) : -1;
}

// modes::mode_name is the one list of mode names; it says "?" for a value that is no mode.
bool is_mode(int m) {
  return m >= 0 && std::strcmp(modes::mode_name(static_cast<modes::Mode>(m)), "?") != 0;
}

std::string mode_label(double v) {
  const int m = small_int(v, 255);
  return is_mode(m) ? modes::mode_name(static_cast<modes::Mode>(m))
                    : "mode " + number(v, core::FieldType::F64);
}

std::string reason_label(double v) {
  const int r = small_int(v, 255);
  const char* n = r < 0 ? "?" : modes::reason_name(static_cast<modes::TransitionReason>(r));
  return std::strcmp(n, "?") != 0 ? n : "reason " + number(v, core::FieldType::F64);
}

// The firmware has no text for its notifications; the switch has no default, so a new
// app::Notification is a -Wswitch warning here until it gets its words.
std::string notification_label(double v) {
  const int n = small_int(v, 255);
  const char* name = n < 0 ? nullptr : app::notification_name(static_cast<app::Notification>(n));
  const std::string t = name == nullptr ? "" : name;
  return t.empty() ? "notification " + number(v, core::FieldType::F64)
                   : t + " (" + std::to_string(n) + ")";
}

// Fault flags fill a u32; small_int() cannot hold every one.
bool is_u32(double v) { return v >= 0.0 && v <= 4294967295.0 && v == std::floor(v); }

// "0x00000010 (base stopped)": the bits by name, from the firmware's FaultFlag constants.
std::string fault_label(double v) {
  if (!is_u32(v)) return number(v, core::FieldType::F64);
  const auto f = static_cast<std::uint32_t>(v);
  if (f == 0) return "0";
  char names[200];
  return fmt("0x%08" PRIx32 " (", f) + app::format_fault_flags(f, names, sizeof names) + ")";
}

// A table cell: mode, reason, notification, fault flags and parameters by name.
std::string cell_text(const core::ParsedFormat& pf, int i, double v) {
  const std::string msg = pf.name, f = pf.fields[i].name;
  if (msg == "mode_change" && (f == "from" || f == "to")) return mode_label(v);
  if (msg == "mode_change" && f == "reason") return reason_label(v);
  if (msg == "event" && f == "notification") return notification_label(v);
  if (f == "fault_flags" && is_u32(v)) return fault_label(v);
  if (msg == "param_change" && f == "param_id") {
    const int id = small_int(v, 65535);
    const core::ParamDef* def = id < 0 ? nullptr : core::find_param(static_cast<std::uint16_t>(id));
    if (def != nullptr) return def->name;
  }
  return number(v, pf.fields[i].type);
}

constexpr std::size_t kMaxTableRows = 200;

// A message's records as a table; mode_change's from and to become one "from → to" column.
std::string record_table(const core::ParsedFormat& pf, const std::vector<Row>& rows) {
  const int from = field_index(pf, "from"), to = field_index(pf, "to");
  const bool arrow = std::strcmp(pf.name, "mode_change") == 0 && from >= 0 && to >= 0;
  std::string o = "<table id='table-" + html_escape(pf.name) + "'><tr><th>t [s]</th>";
  for (int i = 0; i < pf.n_fields; ++i) {
    if (arrow && i == to) continue;
    o += "<th>" +
         (arrow && i == from ? std::string("from &rarr; to")
                             : html_escape(column_name(pf.fields[i]))) +
         "</th>";
  }
  o += "</tr>\n";
  for (std::size_t r = 0; r < rows.size() && r < kMaxTableRows; ++r) {
    const Row& row = rows[r];
    o += fmt("<tr><td>%.3f</td>", static_cast<double>(row.frame) * core::kFramePeriod_s);
    for (int i = 0; i < pf.n_fields; ++i) {
      if (arrow && i == to) continue;
      const double v = row.v[static_cast<std::size_t>(i)];
      o += "<td>" +
           (arrow && i == from ? html_escape(mode_label(v)) + " &rarr; " +
                                     html_escape(mode_label(row.v[static_cast<std::size_t>(to)]))
                               : html_escape(cell_text(pf, i, v))) +
           "</td>";
    }
    o += "</tr>\n";
  }
  o += "</table>";
  if (rows.size() > kMaxTableRows) {
    o +=
        fmt("<p class='note'>The first %zu of %zu records; <code>harmoni log csv</code> writes "
            "them all.</p>",
            kMaxTableRows, rows.size());
  }
  return o + "\n";
}

// ---- geometry and decimation

// Round tick values (1, 2 or 5 times a power of ten) in [lo, hi], about `want` of them.
std::vector<double> nice_ticks(double lo, double hi, int want) {
  std::vector<double> t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return t;
  const double raw = (hi - lo) / want;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  if (!(k1 - k0 < 100)) return t;  // a range too narrow for its magnitude
  for (double k = k0; k <= k1; ++k) t.push_back(k == 0 ? 0.0 : k * step);
  return t;
}

// A plot's data range and its box in pixels (y up).
struct Axes {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double left = 0, top = 0, width = 1, height = 1;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

struct Pt {
  double x = 0, y = 0;
};
using Piece = std::vector<Pt>;  // one unbroken stretch of a line, in pixels

double segment_distance(Pt p, Pt a, Pt b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double s =
      len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - s * dx, p.y - a.y - s * dy);
}

// Drawing tolerance: a point this close to the line its neighbours draw adds nothing visible.
constexpr double kTolPx = 0.25;

// Keeps a point only where leaving it out would move the line by more than kTolPx, so a smooth
// stretch costs a few points and a spike keeps its tip.
Piece simplify(const Piece& in) {
  if (in.size() <= 2) return in;
  constexpr std::size_t kWindow = 256;  // bounds the work on long straight stretches
  Piece out{in.front()};
  std::size_t a = 0;
  for (std::size_t e = 2; e < in.size(); ++e) {
    bool fits = e - a <= kWindow;
    for (std::size_t k = a + 1; fits && k < e; ++k) {
      fits = segment_distance(in[k], in[a], in[e]) <= kTolPx;
    }
    if (!fits) {
      out.push_back(in[e - 1]);
      a = e - 1;
    }
  }
  out.push_back(in.back());
  return out;
}

// Pieces as one SVG path: "M x y L x y x y ... M ...".
std::string path_data(const std::vector<Piece>& pieces) {
  std::string d;
  for (const Piece& p : pieces) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      d += (i == 0 ? "M" : i == 1 ? "L" : " ") + px_num(p[i].x) + " " + px_num(p[i].y);
    }
  }
  return d;
}

// What every time plot shares: the time range, the mode spans and the dropouts.
struct ModeSpan {
  double t0 = 0, t1 = 0;
  double mode = 0;  // the cycle's mode value
};
// A dropout: from the first frame that lost its records to the frame logging resumed with.
struct Gap {
  double t0 = 0, t1 = 0;
  Dropout d;
};
struct TimeAxis {
  double t0 = 0, t1 = 1;
  std::vector<ModeSpan> spans;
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

bool drawn(const std::vector<char>* valid, std::size_t i) {
  return valid == nullptr || (*valid)[i] != 0;
}

// A time series as drawn: in every pixel column its smallest and largest sample, in time order,
// so a one-sample spike stays visible; then simplify(). A masked or non-finite sample breaks
// the line, and so does a dropout.
std::vector<Piece> time_pieces(const std::vector<double>& t, const std::vector<double>& y,
                               const std::vector<char>* valid, const Axes& ax, const TimeAxis& ta) {
  std::vector<Piece> pieces;
  Piece cur;
  bool open = false;  // a column is being collected
  double col = 0;
  std::size_t ilo = 0, ihi = 0;
  auto close_column = [&] {
    if (!open) return;
    Pt a{col, ax.py(y[ilo])}, b{col, ax.py(y[ihi])};
    if (ihi < ilo) std::swap(a, b);
    cur.push_back(a);
    if (std::fabs(a.y - b.y) >= 0.05) cur.push_back(b);
    open = false;
  };
  auto close_piece = [&] {
    close_column();
    if (!cur.empty()) pieces.push_back(simplify(cur));
    cur.clear();
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!drawn(valid, i) || !std::isfinite(t[i]) || !std::isfinite(y[i])) {
      close_piece();
      continue;
    }
    if (i > 0 && ta.gap_between(t[i - 1], t[i])) close_piece();
    const double c = std::floor(ax.px(t[i]));
    if (!open || c != col) {
      close_column();
      col = c;
      ilo = ihi = i;
      open = true;
    } else {
      if (y[i] < y[ilo]) ilo = i;
      if (y[i] > y[ihi]) ihi = i;
    }
  }
  close_piece();
  return pieces;
}

// ---- figures

constexpr double kW = 920, kL = 64, kR = 176, kTitleH = 26, kAxisH = 34;
constexpr double kPlotW = kW - kL - kR;

std::string svg_open(const std::string& id, double h, const std::string& title) {
  return fmt("<svg id='%s' xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f'>"
             "<text class='title' x='%.0f' y='18'>",
             html_escape(id).c_str(), kW, h, kL) +
         html_escape(title) + "</text>";
}

std::string legend_entry(std::size_t k, double top, const char* c, const std::string& label) {
  const double y = top + 14.0 * static_cast<double>(k);
  return fmt("<rect x='%.0f' y='%.0f' width='10' height='10' fill='%s'/><text x='%.0f' y='%.0f'>",
             kW - kR + 10, y, c, kW - kR + 24, y + 9) +
         html_escape(label) + "</text>";
}

std::string box(const Axes& ax) {
  return fmt("<rect class='box' x='%.0f' y='%.0f' width='%.0f' height='%.0f'/>", ax.left, ax.top,
             ax.width, ax.height);
}

// Value ticks and faint grid lines on the y axis.
std::string y_ticks(const Axes& ax, int want, bool grid) {
  std::string o;
  for (double v : nice_ticks(ax.y0, ax.y1, want)) {
    const double y = ax.py(v);
    if (grid) {
      o += fmt("<line class='grid' x1='%.0f' y1='%.1f' x2='%.0f' y2='%.1f'/>", ax.left, y,
               ax.left + ax.width, y);
    }
    o += fmt("<text class='yt' x='%.0f' y='%.1f'>%g</text>", ax.left - 4, y + 4, v);
  }
  return o;
}

std::string x_ticks(const Axes& ax, int want, bool grid, bool labels) {
  std::string o;
  for (double v : nice_ticks(ax.x0, ax.x1, want)) {
    const double x = ax.px(v);
    if (grid) {
      o += fmt("<line class='grid' x1='%.1f' y1='%.0f' x2='%.1f' y2='%.0f'/>", x, ax.top, x,
               ax.top + ax.height);
    }
    if (labels) {
      o += fmt("<text class='xt' x='%.1f' y='%.0f'>%g</text>", x, ax.top + ax.height + 14, v);
    }
  }
  return o;
}

Axes time_axes(const TimeAxis& ta, double top, double height) {
  Axes ax;
  ax.x0 = ta.t0;
  ax.x1 = ta.t1;
  ax.left = kL;
  ax.top = top;
  ax.width = kPlotW;
  ax.height = height;
  return ax;
}

// Faint dashed lines where the mode changes, in the new mode's colour (at most one a column).
std::string mode_markers(const Axes& ax, const TimeAxis& ta) {
  std::string o;
  double last = -1;
  for (std::size_t i = 1; i < ta.spans.size(); ++i) {
    if (ta.spans[i].mode == ta.spans[i - 1].mode) continue;  // split by a dropout only
    const double x = std::round(ax.px(ta.spans[i].t0) * 2) / 2;
    if (x == last) continue;
    last = x;
    o += fmt("<line class='mm' x1='%.1f' y1='%.0f' x2='%.1f' y2='%.0f' stroke='%s'/>", x, ax.top, x,
             ax.top + ax.height, mode_color(small_int(ta.spans[i].mode, 255)));
  }
  return o;
}

// Grey bands where records were lost (dropouts), at least a pixel wide; dropouts less than a
// pixel apart share one band, so a log with thousands of them stays a small page.
std::string gap_bands(const Axes& ax, const TimeAxis& ta) {
  std::string o;
  const double lo = ax.left, hi = ax.left + ax.width;
  for (std::size_t i = 0; i < ta.gaps.size();) {
    const Gap& g = ta.gaps[i];
    const double x0 = std::clamp(ax.px(g.t0), lo, hi);
    double x1 = std::max(std::clamp(ax.px(g.t1), lo, hi), x0 + 1);
    std::uint64_t lost = g.d.lost;
    std::size_t j = i + 1;
    for (; j < ta.gaps.size() && ax.px(ta.gaps[j].t0) <= x1 + 1; ++j) {
      x1 = std::max(x1, std::clamp(ax.px(ta.gaps[j].t1), lo, hi));
      lost += ta.gaps[j].d.lost;
    }
    const Gap& last = ta.gaps[j - 1];
    const std::string what =
        j - i == 1
            ? fmt("dropout: %u frames of records lost from frame %" PRIu64, g.d.lost, g.d.first)
            : fmt("%zu dropouts: %" PRIu64 " frames of records lost from frame %" PRIu64, j - i,
                  lost, g.d.first);
    o += fmt("<rect class='gap' x='%.1f' y='%.0f' width='%.1f' height='%.0f'><title>", x0, ax.top,
             x1 - x0, ax.height) +
         what + fmt(" (%.3f s to %.3f s)</title></rect>", g.t0, last.t1);
    i = j;
  }
  return o;
}

struct Line {
  std::string label;
  const std::vector<double>* y = nullptr;
  const std::vector<char>* valid = nullptr;  // drawn where set; null: every sample
};
struct Panel {
  std::string label;  // top left inside the panel
  std::vector<Line> lines;
};

// Panels stacked on one time axis, each with its own y axis and legend.
std::string time_figure(const std::string& id, const std::string& title,
                        const std::vector<double>& t, const std::vector<Panel>& panels,
                        const TimeAxis& ta) {
  constexpr double kGap = 10;
  std::vector<double> heights;
  double h = kTitleH + kAxisH;
  for (const Panel& p : panels) {
    heights.push_back(std::max(panels.size() == 1 ? 170.0 : 110.0,
                               14.0 * static_cast<double>(p.lines.size() + 1) + 8));
    h += heights.back() + (heights.size() > 1 ? kGap : 0);
  }
  std::string o = svg_open(id, h, title);
  double top = kTitleH;
  for (std::size_t pi = 0; pi < panels.size(); ++pi) {
    const Panel& p = panels[pi];
    Axes ax = time_axes(ta, top, heights[pi]);
    double lo = kInf, hi = -kInf;
    for (const Line& l : p.lines) {
      for (std::size_t i = 0; i < l.y->size(); ++i) {
        const double v = (*l.y)[i];
        if (!drawn(l.valid, i) || !std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!(lo <= hi)) lo = 0, hi = 1;
    const double pad = hi > lo ? (hi - lo) * 0.06 : std::max(std::fabs(lo) * 0.1, 0.5);
    ax.y0 = lo - pad;
    ax.y1 = hi + pad;
    o += box(ax) + y_ticks(ax, 4, true) + x_ticks(ax, 10, true, pi + 1 == panels.size()) +
         gap_bands(ax, ta) + mode_markers(ax, ta);
    // The panel's name heads its legend; the n-th line has the same colour in every panel
    // (base blue and reference orange, joint 0 of either arm blue).
    o += fmt("<text class='pl' x='%.0f' y='%.0f'>", kW - kR + 10, ax.top + 9) +
         html_escape(p.label) + "</text>";
    for (std::size_t li = 0; li < p.lines.size(); ++li) {
      const Line& l = p.lines[li];
      o += "<path class='s' data-col='" + html_escape(l.label) + "' stroke='" + color(li) +
           "' d='" + path_data(time_pieces(t, *l.y, l.valid, ax, ta)) + "'/>";
      o += legend_entry(li + 1, ax.top, color(li), l.label);
    }
    top += heights[pi] + kGap;
  }
  o += fmt("<text class='xt' x='%.0f' y='%.0f'>t [s]</text>", kL + kPlotW / 2, h - 4);
  return o + "</svg>\n";
}

// The mode timeline: one row per mode the firmware names (and any other value the log holds),
// a coloured span for each stretch in a mode, its length written in when there is room.
std::string mode_timeline(const TimeAxis& ta) {
  std::vector<double> rows;
  for (int m = 0; m <= 255; ++m) {
    if (is_mode(m)) rows.push_back(m);
  }
  for (const ModeSpan& s : ta.spans) {
    if (std::find(rows.begin(), rows.end(), s.mode) == rows.end()) rows.push_back(s.mode);
  }
  std::sort(rows.begin(), rows.end());
  constexpr double kRowH = 18;
  const double n = static_cast<double>(rows.size());
  const double h = kTitleH + n * kRowH + kAxisH;
  Axes ax = time_axes(ta, kTitleH, n * kRowH);
  auto row_of = [&](double mode) {
    return static_cast<double>(std::find(rows.begin(), rows.end(), mode) - rows.begin());
  };
  auto row_top = [&](double r) { return ax.top + (n - 1 - r) * kRowH; };  // the first row lowest
  std::string o = svg_open("mode-timeline", h, "mode timeline");
  o += box(ax) + x_ticks(ax, 10, true, true) + gap_bands(ax, ta);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = row_top(static_cast<double>(r));
    if (r + 1 < rows.size()) {
      o += fmt("<line class='grid' x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f'/>", ax.left, y,
               ax.left + ax.width, y);
    }
    o += fmt("<text class='yt' x='%.0f' y='%.0f'>", ax.left - 6, y + kRowH / 2 + 4) +
         html_escape(mode_label(rows[r])) + "</text>";
  }
  for (std::size_t i = 0; i < ta.spans.size(); ++i) {
    const ModeSpan& s = ta.spans[i];
    const double x0 = ax.px(s.t0), w = std::max(1.0, ax.px(s.t1) - x0);
    const double y = row_top(row_of(s.mode));
    if (i > 0 && ta.spans[i - 1].t1 >= s.t0) {  // the step from the previous mode's row
      const double yp = row_top(row_of(ta.spans[i - 1].mode));
      o += fmt("<line class='step' x1='%.1f' y1='%.0f' x2='%.1f' y2='%.0f'/>", x0, yp + kRowH / 2,
               x0, y + kRowH / 2);
    }
    const std::string name = mode_label(s.mode);
    o += fmt("<rect class='span' x='%.1f' y='%.0f' width='%.1f' height='%.0f' fill='%s'>", x0,
             y + 2, w, kRowH - 4, mode_color(small_int(s.mode, 255))) +
         "<title>" + html_escape(name) +
         fmt(" %.3f s to %.3f s (%.1f s)</title></rect>", s.t0, s.t1, s.t1 - s.t0);
    if (w >= 44) {
      o += fmt("<text class='dur' x='%.1f' y='%.0f'>%.1f s</text>", x0 + w / 2, y + kRowH / 2 + 4,
               s.t1 - s.t0);
    }
  }
  o += fmt("<text class='xt' x='%.0f' y='%.0f'>t [s]</text>", kL + kPlotW / 2, h - 4);
  return o + "</svg>\n";
}

struct Lane {
  std::string name;
  const std::vector<double>* y = nullptr;
  bool hex = false;  // fault flags: the value written into its spans
};

// The flags strip: one thin lane per flag, shaded where it is non-zero. A sample holds until
// the next one; a pixel column is shaded if any sample in it is set.
std::string flag_strip(const std::vector<double>& t, const std::vector<Lane>& lanes,
                       const TimeAxis& ta) {
  constexpr double kLaneH = 14, kLaneGap = 4;
  const double n = static_cast<double>(lanes.size());
  const double h = kTitleH + n * (kLaneH + kLaneGap) + kAxisH - kLaneGap;
  Axes ax = time_axes(ta, kTitleH, n * (kLaneH + kLaneGap) - kLaneGap);
  std::string o = svg_open("flags", h, "flags") + x_ticks(ax, 10, false, true);
  const std::size_t cols = static_cast<std::size_t>(kPlotW);
  auto column = [&](double tv) {
    return static_cast<std::size_t>(
        std::clamp(std::floor(ax.px(tv) - ax.left), 0.0, static_cast<double>(cols - 1)));
  };
  auto col_time = [&](std::size_t c) {
    return ta.t0 + static_cast<double>(c) / kPlotW * (ta.t1 - ta.t0);
  };
  for (std::size_t li = 0; li < lanes.size(); ++li) {
    const Lane& lane = lanes[li];
    const double y = ax.top + static_cast<double>(li) * (kLaneH + kLaneGap);
    const char* c = lane.hex ? "#d62728" : kLaneColors[li % std::size(kLaneColors)];
    o += fmt("<g id='lane-%s'><rect class='lane' x='%.0f' y='%.0f' width='%.0f' height='%.0f'/>",
             html_escape(lane.name).c_str(), ax.left, y, ax.width, kLaneH);
    std::vector<std::uint32_t> on(cols, 0);
    const std::vector<double>& v = *lane.y;
    for (std::size_t i = 0; i < v.size() && i < t.size(); ++i) {
      if (!std::isfinite(v[i]) || v[i] == 0.0 || !std::isfinite(t[i])) continue;
      const std::uint32_t bits = is_u32(v[i]) ? static_cast<std::uint32_t>(v[i]) : 1u;
      const std::size_t c0 = column(t[i]);
      std::size_t c1 = c0;
      if (i + 1 < t.size() && std::isfinite(t[i + 1])) {
        c1 = std::max(c0, column(ta.hold_until(t[i], t[i + 1])));
      }
      if (c1 > c0) --c1;  // the next sample's (or the dropout's) column is its own
      for (std::size_t k = c0; k <= c1; ++k) on[k] |= bits;
    }
    for (std::size_t a = 0; a < cols;) {
      std::size_t b = a + 1;
      while (b < cols && on[b] == on[a]) ++b;
      if (on[a] != 0) {
        const double x = ax.left + static_cast<double>(a), w = static_cast<double>(b - a);
        const std::string what =
            lane.hex ? fault_label(on[a]) : lane.name + (on[a] == 1 ? "" : fmt(" %u", on[a]));
        o += fmt("<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='%s'><title>", x, y, w,
                 kLaneH, c) +
             html_escape(what) + fmt(", %.2f s to %.2f s</title></rect>", col_time(a), col_time(b));
        if (lane.hex && w >= 70) {
          o += fmt("<text class='flag' x='%.0f' y='%.0f'>0x%" PRIx32 "</text>", x + 3, y + 11,
                   on[a]);
        }
      }
      a = b;
    }
    o += fmt("<text x='%.0f' y='%.0f'>", kW - kR + 10, y + 11) + html_escape(lane.name) +
         "</text></g>";
  }
  o += gap_bands(ax, ta) + mode_markers(ax, ta);
  o += fmt("<text class='xt' x='%.0f' y='%.0f'>t [s]</text>", kL + kPlotW / 2, h - 4);
  return o + "</svg>\n";
}

// A block of identical cells: runs of the same columns and value in consecutive rows merged.
struct CellRect {
  int cx = 0, cy = 0, w = 0, h = 0, value = 0;
};

std::vector<CellRect> merge_runs(std::vector<LogMap::Run> runs) {
  std::sort(runs.begin(), runs.end(), [](const LogMap::Run& a, const LogMap::Run& b) {
    return a.cy != b.cy ? a.cy < b.cy : a.cx0 < b.cx0;
  });
  std::vector<CellRect> rects;
  // Rects that end in the previous row and in this one, by (cx0, length, value).
  std::map<std::tuple<int, int, int>, std::size_t> prev, cur;
  int row = -2;
  for (const LogMap::Run& r : runs) {
    if (r.cy != row) {
      prev = r.cy == row + 1 ? std::move(cur) : decltype(prev){};
      cur.clear();
      row = r.cy;
    }
    const auto key = std::make_tuple(r.cx0, r.length, r.value);
    const auto it = prev.find(key);
    if (it != prev.end()) {
      ++rects[it->second].h;
      cur[key] = it->second;
      prev.erase(it);
    } else {
      cur[key] = rects.size();
      rects.push_back(CellRect{r.cx0, r.cy, r.length, 1, r.value});
    }
  }
  return rects;
}

constexpr const char* kOccupiedFill = "#3a3a3a";
constexpr const char* kUnknownFill = "#b4b4b4";
struct SeenGroup {
  const char *cls, *fill, *label;
};
constexpr SeenGroup kSeenGroups[3] = {
    {"seen-every", "#d62728", "lidar: every pass"},
    {"seen-some", "#ee8586", "lidar: some passes"},
    {"seen-one", "#f7c5c5", "lidar: one pass"},
};
constexpr const char* kGoalColor = "#2ca02c";

struct Track {
  std::string name;
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<char>* valid = nullptr;  // drawn where set; null: every sample
  const std::vector<double>* t = nullptr;    // the samples' times: no line across a dropout
};

// The map view, equal axes so a trajectory keeps its shape: with a map, the plot spans the
// whole map and draws it (cells, goal) under the tracks.
std::string map_plot(const std::string& title, const std::vector<Track>& tracks, const LogMap* map,
                     const TimeAxis& ta) {
  constexpr double h = 440, T = kTitleH + 4, B = kAxisH + 2;
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  auto include = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const Track& s : tracks) {
    for (std::size_t i = 0; i < s.x->size(); ++i) {
      if (drawn(s.valid, i)) include((*s.x)[i], (*s.y)[i]);
    }
  }
  if (map != nullptr) {
    include(map->origin_x_m, map->origin_y_m);
    include(map->origin_x_m + map->width_m(), map->origin_y_m + map->height_m());
    if (map->has_goal()) include(map->goal_x_m, map->goal_y_m);
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pw = kPlotW, ph = h - T - B;
  {  // same scale on both axes
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph, s = std::max(sx, sy);
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - s * pw / 2, x1 = cx + s * pw / 2, y0 = cy - s * ph / 2, y1 = cy + s * ph / 2;
  }
  Axes ax;
  ax.x0 = x0, ax.x1 = x1, ax.y0 = y0, ax.y1 = y1;
  ax.left = kL, ax.top = T, ax.width = pw, ax.height = ph;
  auto px = [&](double x) { return ax.px(x); };
  auto py = [&](double y) { return ax.py(y); };
  std::string o = svg_open("map-plot", h, title) + box(ax) + y_ticks(ax, 6, false) +
                  x_ticks(ax, 10, false, true);
  o +=
      fmt("<text class='xt' x='%.0f' y='%.0f'>x [m]</text><text class='yt' x='%.0f' "
          "y='%.0f'>y [m]</text>",
          kL + pw / 2, h - 4, kL - 4, T - 6);
  std::vector<std::pair<std::string, const char*>> legend;  // after the tracks' entries
  if (map != nullptr) {
    // The map layer in cell coordinates: one transform takes cells to the plot's pixels (y up).
    const double sx = map->resolution_m * pw / (x1 - x0);
    const double sy = map->resolution_m * ph / (y1 - y0);
    o +=
        fmt("<g id='map' transform='matrix(%.6f 0 0 %.6f %.3f %.3f)' "
            "shape-rendering='crispEdges'>"
            "<rect x='0' y='0' width='%d' height='%d' fill='none' stroke='#ccc' "
            "vector-effect='non-scaling-stroke'/>",
            sx, -sy, px(map->origin_x_m), py(map->origin_y_m), map->width, map->height);
    for (const CellRect& r : merge_runs(map->runs)) {
      o += fmt("<rect x='%d' y='%d' width='%d' height='%d' fill='%s'/>", r.cx, r.cy, r.w, r.h,
               r.value == nav::kOccUnknown ? kUnknownFill : kOccupiedFill);
    }
    o += "</g>";
    legend.emplace_back("occupied", kOccupiedFill);
    legend.emplace_back("unknown", kUnknownFill);
    if (!map->seen.empty()) {
      // Over the map: every cell the lidar marked (the obstacles the robot saw, the ones the
      // map does not know included), darker the more passes marked it: what it saw in every
      // pass is there to stay, what one pass saw may have been in passing.
      o += fmt(
          "<g id='seen' transform='matrix(%.6f 0 0 %.6f %.3f %.3f)' shape-rendering='crispEdges' "
          "fill-opacity='0.85'>",
          sx, -sy, px(map->origin_x_m), py(map->origin_y_m));
      const int passes = static_cast<int>(map->seen_passes);
      std::vector<LogMap::Run> by[3];  // every pass, some passes, one pass (of several)
      for (const LogMap::Run& r : map->seen) {
        by[r.value >= passes ? 0 : r.value == 1 ? 2 : 1].push_back(r);
      }
      for (int k = 0; k < 3; ++k) {
        if (by[k].empty()) continue;
        o += fmt("<g class='%s' fill='%s'>", kSeenGroups[k].cls, kSeenGroups[k].fill);
        for (const CellRect& r : merge_runs(by[k])) {
          o += fmt("<rect x='%d' y='%d' width='%d' height='%d'/>", r.cx, r.cy, r.w, r.h);
        }
        o += "</g>";
        legend.emplace_back(kSeenGroups[k].label, kSeenGroups[k].fill);
      }
      o += "</g>";
    }
    if (map->has_goal()) {
      const double gx = px(map->goal_x_m), gy = py(map->goal_y_m);
      const double yaw = std::isfinite(map->goal_yaw_rad) ? map->goal_yaw_rad : 0.0;
      o += fmt(
          "<g id='goal'><circle cx='%.1f' cy='%.1f' r='6' fill='none' stroke='%s' "
          "stroke-width='2'/><line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' "
          "stroke='%s' stroke-width='2'/></g>",
          gx, gy, kGoalColor, gx, gy, gx + 16 * std::cos(yaw), gy - 16 * std::sin(yaw), kGoalColor);
      legend.emplace_back("goal", kGoalColor);
    }
  }
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& s = tracks[k];
    std::vector<Piece> pieces;
    Piece cur;
    for (std::size_t i = 0; i < s.x->size(); ++i) {
      const double x = (*s.x)[i], y = (*s.y)[i];
      if (i > 0 && s.t != nullptr && ta.gap_between((*s.t)[i - 1], (*s.t)[i]) && !cur.empty()) {
        pieces.push_back(simplify(cur));
        cur.clear();
      }
      if (drawn(s.valid, i) && std::isfinite(x) && std::isfinite(y)) {
        cur.push_back(Pt{px(x), py(y)});
      } else if (!cur.empty()) {
        pieces.push_back(simplify(cur));
        cur.clear();
      }
    }
    if (!cur.empty()) pieces.push_back(simplify(cur));
    o += "<path class='s' id='track-" + html_escape(s.name) + "' stroke='" + color(k) +
         "' stroke-width='1.6' d='" + path_data(pieces) + "'/>";
    if (k == 0 && !pieces.empty()) {  // where the first track (the base) starts
      o +=
          fmt("<circle id='start' cx='%.1f' cy='%.1f' r='4' fill='#fff' stroke='%s' "
              "stroke-width='2'/>",
              pieces[0][0].x, pieces[0][0].y, color(k));
    }
    o += legend_entry(k, T, color(k), s.name);
  }
  for (std::size_t i = 0; i < legend.size(); ++i) {
    o += legend_entry(tracks.size() + i, T, legend[i].second, legend[i].first);
  }
  return o + "</svg>\n";
}

// ---- the page

std::string group_of(const std::string& field) {
  // q_lra_3 -> q_lra; base_x -> base_x
  const std::size_t u = field.rfind('_');
  if (u == std::string::npos || u + 1 == field.size()) return field;
  for (std::size_t i = u + 1; i < field.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(field[i]))) return field;
  }
  return field.substr(0, u);
}

// The grouped plots of the cycle record, by column name; "tau_lra_*" is the numbered family.
struct PanelSpec {
  const char* label;
  std::vector<const char*> columns;
};
struct FigureSpec {
  const char* id;
  const char* title;
  std::vector<PanelSpec> panels;
};

const std::vector<FigureSpec>& cycle_figures() {
  static const std::vector<FigureSpec> kFigures = {
      {"base-pose",
       "base pose: actual and reference",
       {{"x", {"base_x", "ref_x"}}, {"y", {"base_y", "ref_y"}}, {"yaw", {"base_yaw", "ref_yaw"}}}},
      {"speed-commands",
       "speed commands to the base",
       {{"v_x", {"v_x_cmd"}},
        {"v_gamma", {"v_gamma_cmd"}},
        {"inner steering", {"steer_inner_cmd"}}}},
      {"haptic-force",
       "haptic force on the leader (eq. 9)",
       {{"F_x", {"F_fmr_x"}}, {"M_z", {"M_fmr_z"}}}},
      {"leader",
       "leader displacement from home: x (eq. 7) and gamma (eq. 8)",
       {{"x", {"x_lra"}}, {"gamma", {"gamma_lra"}}}},
      {"torques", "joint torques", {{"LRA", {"tau_lra_*"}}, {"FRA", {"tau_fra_*"}}}},
      {"joints", "joint angles", {{"LRA", {"q_lra_*"}}, {"FRA", {"q_fra_*"}}}},
  };
  return kFigures;
}
constexpr const char* kFlagColumns[] = {
    "ref_valid", "phi", "obstacle_near", "marker_visible", "gripper_closed", "fault_flags"};

// Columns whose name starts so are drawn only where ref_valid is set (when the log has it).
bool is_reference(const char* name) {
  return std::strncmp(name, "ref_", 4) == 0 && std::strcmp(name, "ref_valid") != 0;
}

std::vector<int> spec_columns(const core::ParsedFormat& pf, const char* spec) {
  std::vector<int> out;
  const std::size_t n = std::strlen(spec);
  const bool family = n > 2 && spec[n - 1] == '*';
  for (int i = 0; i < pf.n_fields; ++i) {
    if (family ? group_of(pf.fields[i].name) == std::string(spec, n - 2)
               : std::strcmp(pf.fields[i].name, spec) == 0) {
      out.push_back(i);
    }
  }
  return out;
}

// The units of a panel's columns, as "[m]" or "[mps, radps]"; "" when they have none.
std::string units_of(const core::ParsedFormat& pf, const std::vector<int>& cols) {
  std::vector<std::string> u;
  for (int i : cols) {
    const std::string s = pf.fields[i].unit;
    if (!s.empty() && std::find(u.begin(), u.end(), s) == u.end()) u.push_back(s);
  }
  std::string o;
  for (const auto& s : u) o += (o.empty() ? "" : ", ") + s;
  return o.empty() ? "" : " [" + o + "]";
}

std::vector<double> times_of(const std::vector<Row>& rows) {
  std::vector<double> t;
  t.reserve(rows.size());
  for (const Row& r : rows) t.push_back(static_cast<double>(r.frame) * core::kFramePeriod_s);
  return t;
}

std::vector<std::vector<double>> columns_of(const core::ParsedFormat& pf,
                                            const std::vector<Row>& rows) {
  std::vector<std::vector<double>> c(pf.n_fields);
  for (auto& v : c) v.reserve(rows.size());
  for (const Row& r : rows) {
    for (std::size_t i = 0; i < c.size(); ++i) c[i].push_back(r.v[i]);
  }
  return c;
}

// A heading and the message's records as a table, "" if the log has no such message.
std::string table_section(const Decoded& d, const char* heading, const char* message) {
  const core::ParsedFormat* pf = find_format(d, message);
  if (pf == nullptr) return "";
  const auto& rows = rows_of(d, *pf);
  return std::string("<h3>") + heading + "</h3>\n" +
         (rows.empty() ? std::string("<p>none in this log</p>\n") : record_table(*pf, rows));
}

// The report as it grows.
struct Page {
  std::string html;
  std::size_t plots = 0;
  void add(const std::string& figure) {
    html += figure;
    ++plots;
  }
};

// One time plot per field family (q_3 with q_0..q_6) of the fields `take` accepts.
void family_figures(Page& page, const core::ParsedFormat& pf, const std::string& id_prefix,
                    const std::vector<double>& t, const std::vector<std::vector<double>>& col,
                    const TimeAxis& ta, const std::function<bool(int)>& take,
                    const std::function<const std::vector<char>*(int)>& mask) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<int>> families;
  for (int i = 0; i < pf.n_fields; ++i) {
    if (!take(i) || column_name(pf.fields[i]) == "t_s") continue;
    const std::string g = group_of(pf.fields[i].name);
    if (families.find(g) == families.end()) order.push_back(g);
    families[g].push_back(i);
  }
  for (const std::string& g : order) {
    Panel p{g + units_of(pf, families[g]), {}};
    for (int i : families[g]) {
      p.lines.push_back(
          Line{column_name(pf.fields[i]), &col[static_cast<std::size_t>(i)], mask(i)});
    }
    page.add(time_figure(id_prefix + g, p.label, t, {p}, ta));
  }
}

// A span holds until the next mode change, or until a dropout: what the mode was while records
// were lost is not known.
void fill_mode_spans(const Decoded& d, const core::ParsedFormat& cycle, TimeAxis& ta) {
  const int im = field_index(cycle, "mode");
  if (im < 0) return;
  for (const Row& r : rows_of(d, cycle)) {
    const double t = static_cast<double>(r.frame) * core::kFramePeriod_s;
    const double m = r.v[static_cast<std::size_t>(im)];
    const bool gap = !ta.spans.empty() && ta.gap_between(ta.spans.back().t1, t);
    if (ta.spans.empty() || m != ta.spans.back().mode || gap) {
      if (!ta.spans.empty() && gap) ta.spans.back().t1 = ta.hold_until(ta.spans.back().t1, t);
      if (!ta.spans.empty() && !gap) ta.spans.back().t1 = t;
      ta.spans.push_back(ModeSpan{t, t, m});
    } else {
      ta.spans.back().t1 = t;
    }
  }
}

// The session at a glance: how long, in which modes, faults, the peaks a person looks for.
std::string summary_section(const Decoded& d, const core::ParsedFormat* cycle, const TimeAxis& ta) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("logged", fmt("%.3f s to %.3f s (%.3f s)", ta.t0, ta.t1, ta.t1 - ta.t0));
  std::uint64_t lost = 0;
  for (const Dropout& x : d.dropouts) lost += x.lost;
  rows.emplace_back("dropouts", d.dropouts.empty() ? std::string("none")
                                                   : fmt("%zu (%" PRIu64 " frames of records lost)",
                                                         d.dropouts.size(), lost));
  auto count_of = [&](const char* message) {
    const core::ParsedFormat* pf = find_format(d, message);
    return pf == nullptr ? std::string("-") : std::to_string(rows_of(d, *pf).size());
  };
  rows.emplace_back("mode changes", count_of("mode_change"));
  rows.emplace_back("events", count_of("event"));
  rows.emplace_back("parameter changes", count_of("param_change"));
  if (cycle != nullptr) {
    const auto& cr = rows_of(d, *cycle);
    if (!ta.spans.empty()) {
      std::map<double, double> in_mode;  // mode value -> seconds
      for (const ModeSpan& sp : ta.spans) in_mode[sp.mode] += sp.t1 - sp.t0;
      std::string o;
      for (const auto& [m, sec] : in_mode) {
        o += (o.empty() ? "" : ", ") + mode_label(m) + fmt(" %.2f s", sec);
      }
      rows.emplace_back("time in each mode", o);
    }
    auto col = [&](const char* name) { return field_index(*cycle, name); };
    // Fault flags: every bit seen, and when the first one was.
    if (const int f = col("fault_flags"); f >= 0) {
      std::uint32_t bits = 0;
      double first = NAN;
      for (const Row& r : cr) {
        const double v = r.v[static_cast<std::size_t>(f)];
        if (!is_u32(v) || v == 0.0) continue;
        if (bits == 0) first = static_cast<double>(r.frame) * core::kFramePeriod_s;
        bits |= static_cast<std::uint32_t>(v);
      }
      rows.emplace_back("fault flags seen",
                        bits == 0 ? std::string("none")
                                  : fault_label(bits) + fmt(", the first at %.3f s", first));
    }
    // The largest magnitude among the columns named by `names` (a trailing '*' is a family).
    auto peak = [&](const char* label, std::initializer_list<const char*> names, const char* unit) {
      double best = -1, at = 0;
      std::string which;
      for (const char* spec : names) {
        for (int i : spec_columns(*cycle, spec)) {
          for (const Row& r : cr) {
            const double v = std::fabs(r.v[static_cast<std::size_t>(i)]);
            if (std::isfinite(v) && v > best) {
              best = v;
              at = static_cast<double>(r.frame) * core::kFramePeriod_s;
              which = cycle->fields[i].name;
            }
          }
        }
      }
      if (best == 0) {
        rows.emplace_back(label, fmt("0 %s throughout", unit));
      } else if (best > 0) {
        rows.emplace_back(label, fmt("%.4g %s (%s at %.3f s)", best, unit, which.c_str(), at));
      }
    };
    peak("largest speed command", {"v_x_cmd"}, "m/s");
    peak("largest haptic force", {"F_fmr_x"}, "N");
    peak("largest haptic moment", {"M_fmr_z"}, "Nm");
    peak("largest LRA torque", {"tau_lra_*"}, "Nm");
    peak("largest FRA torque", {"tau_fra_*"}, "Nm");
    // The base's path length, not across a dropout.
    const int bx = col("base_x"), by = col("base_y");
    if (bx >= 0 && by >= 0) {
      double len = 0;
      for (std::size_t i = 1; i < cr.size(); ++i) {
        const double t0 = static_cast<double>(cr[i - 1].frame) * core::kFramePeriod_s;
        const double t1 = static_cast<double>(cr[i].frame) * core::kFramePeriod_s;
        const double dx =
            cr[i].v[static_cast<std::size_t>(bx)] - cr[i - 1].v[static_cast<std::size_t>(bx)];
        const double dy =
            cr[i].v[static_cast<std::size_t>(by)] - cr[i - 1].v[static_cast<std::size_t>(by)];
        const double step = std::hypot(dx, dy);
        if (std::isfinite(step) && !ta.gap_between(t0, t1)) len += step;
      }
      rows.emplace_back("base path length", fmt("%.3f m", len));
    }
  }
  std::string o = "<h2>summary</h2>\n<table id='summary'>";
  for (const auto& [k, v] : rows) {
    o += "<tr><th>" + html_escape(k) + "</th><td>" + html_escape(v) + "</td></tr>";
  }
  return o + "</table>\n";
}

// The cycle record: the map view, the mode timeline (spans from fill_mode_spans()) and the mode
// changes, the grouped figures, the flags strip, then every column no figure took.
void cycle_section(Page& page, const Decoded& d, const core::ParsedFormat& cycle, const LogMap* map,
                   TimeAxis& ta) {
  std::string& html = page.html;
  const auto& rows = rows_of(d, cycle);
  const std::vector<double> t = times_of(rows);
  const auto col = columns_of(cycle, rows);
  std::vector<char> used(cycle.n_fields, 0);
  auto column = [&](const char* name) {
    const int i = field_index(cycle, name);
    if (i >= 0) used[static_cast<std::size_t>(i)] = 1;
    return i;
  };
  column("t");  // the time axis itself
  // The reference is drawn where it is valid; logs before ref_valid draw every sample.
  const int irv = column("ref_valid");
  std::vector<char> ref_ok;
  std::size_t n_ok = 0;
  if (irv >= 0) {
    for (double v : col[static_cast<std::size_t>(irv)]) {
      ref_ok.push_back(v != 0.0 ? 1 : 0);
      n_ok += v != 0.0;
    }
  }
  const std::vector<char>* ref_mask = irv >= 0 ? &ref_ok : nullptr;
  auto mask_of = [&](int i) { return is_reference(cycle.fields[i].name) ? ref_mask : nullptr; };
  html += "<h2>cycle (" + std::to_string(rows.size()) + " records)</h2>\n";
  html += irv >= 0
              ? "<p class='note'>The reference is drawn where ref_valid is 1 (" +
                    std::to_string(n_ok) + " of " + std::to_string(rows.size()) + " records).</p>\n"
              : std::string(
                    "<p class='note'>This log has no ref_valid column: every "
                    "reference sample is drawn.</p>\n");

  const int bx = column("base_x"), by = column("base_y");
  if (bx >= 0 && by >= 0) {
    std::vector<Track> tracks{{"base", &col[static_cast<std::size_t>(bx)],
                               &col[static_cast<std::size_t>(by)], nullptr, &t}};
    const int rx = column("ref_x"), ry = column("ref_y");
    if (rx >= 0 && ry >= 0) {
      tracks.push_back({"reference", &col[static_cast<std::size_t>(rx)],
                        &col[static_cast<std::size_t>(ry)], ref_mask, &t});
    }
    page.add(map_plot(map != nullptr ? "map and base trajectory (map frame, m)"
                                     : "base trajectory (map frame, m)",
                      tracks, map, ta));
  }

  if (column("mode") >= 0) page.add(mode_timeline(ta));  // ta.spans: fill_mode_spans()
  html += table_section(d, "mode changes", "mode_change");

  for (const FigureSpec& fs : cycle_figures()) {
    std::vector<Panel> panels;
    for (const PanelSpec& ps : fs.panels) {
      std::vector<int> cols;
      for (const char* spec : ps.columns) {
        for (int i : spec_columns(cycle, spec)) cols.push_back(i);
      }
      if (cols.empty()) continue;
      Panel p{ps.label + units_of(cycle, cols), {}};
      for (int i : cols) {
        used[static_cast<std::size_t>(i)] = 1;
        p.lines.push_back(
            Line{column_name(cycle.fields[i]), &col[static_cast<std::size_t>(i)], mask_of(i)});
      }
      panels.push_back(std::move(p));
    }
    if (panels.empty()) continue;
    page.add(time_figure(fs.id, fs.title, t, panels, ta));
  }
  std::vector<Lane> lanes;
  for (const char* name : kFlagColumns) {
    const int i = column(name);
    if (i >= 0) {
      lanes.push_back(
          Lane{name, &col[static_cast<std::size_t>(i)], std::strcmp(name, "fault_flags") == 0});
    }
  }
  if (!lanes.empty()) page.add(flag_strip(t, lanes, ta));
  // Every column no figure covers still gets a plot, so a new column never silently vanishes.
  if (std::find(used.begin(), used.end(), 0) != used.end()) {
    html += "<h2>other cycle columns</h2>\n";
  }
  family_figures(
      page, cycle, "col-", t, col, ta, [&](int i) { return !used[static_cast<std::size_t>(i)]; },
      mask_of);
}

}  // namespace

int log_report(const std::string& path, const std::string& out) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    log_err(e);
    return 2;
  }
  Page page;
  std::string& html = page.html;
  html =
      "<!DOCTYPE html><html><head><meta charset='utf-8'><title>HARMONI log report</title><style>"
      "body{font-family:sans-serif;margin:16px;background:#f6f6f6}"
      ".warn{background:#fdd;border:1px solid #c00;padding:8px}.note{color:#444;max-width:900px}"
      "svg{display:block;background:#fff;border:1px solid #ccc;margin:6px 0}"
      "svg text{font-size:11px;font-family:sans-serif}svg .title{font-size:14px;font-weight:bold}"
      ".yt{text-anchor:end}.xt,.dur{text-anchor:middle}.dur{fill:#fff}.pl{font-weight:bold}"
      ".flag{fill:#fff;font-size:10px}"
      ".box{fill:none;stroke:#999}.grid{stroke:#eee}.lane{fill:#f2f2f2}.step{stroke:#666}"
      ".mm{stroke-opacity:.5;stroke-dasharray:4 "
      "3}.gap{fill:#7f7f7f;fill-opacity:.3;stroke:none}.s{fill:none;stroke-width:1.2}"
      "table{border-collapse:collapse;background:#fff;margin:6px 0;font-size:13px}"
      "td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}</style></head><body>\n";
  html += "<h1>HARMONI log report</h1><p>" + html_escape(path) + ": " +
          std::to_string(d.file_size) + " bytes, " + std::to_string(d.blocks) + " blocks, " +
          std::to_string(d.dropouts.size()) + " dropouts</p>\n";
  if (d.damaged()) {
    html += "<p class='warn'>DAMAGED: " + html_escape(d.damage()) +
            "; the plots show the records before it.</p>\n";
  }
  LogMap map;
  const bool has_map = find_map(d, map);
  html += has_map ? "<p>map: " + html_escape(map_summary(map)) + "</p>\n"
                  : std::string("<p>no map in this log</p>\n");

  auto is = [](const core::ParsedFormat& pf, const char* name) {
    return std::strcmp(pf.name, name) == 0;
  };
  // One time axis for every plot, spanning every record (the map's aside), so nothing is drawn
  // outside its plot.
  const core::ParsedFormat* cycle = find_format(d, "cycle");
  if (cycle != nullptr && rows_of(d, *cycle).empty()) cycle = nullptr;
  TimeAxis ta;
  {
    std::uint64_t f0 = UINT64_MAX, f1 = 0;
    for (const auto& [id, pf] : d.formats) {
      if (is(pf, "map_info") || is(pf, "map_run")) continue;
      const auto& rows = rows_of(d, pf);
      if (rows.empty()) continue;
      f0 = std::min(f0, rows.front().frame);
      f1 = std::max(f1, rows.back().frame);
    }
    if (f0 != UINT64_MAX) {
      ta.t0 = static_cast<double>(f0) * core::kFramePeriod_s;
      ta.t1 = std::max(static_cast<double>(f1) * core::kFramePeriod_s, ta.t0 + 1e-3);
    }
  }

  for (const Dropout& x : d.dropouts) {
    const double g0 = static_cast<double>(x.first) * core::kFramePeriod_s;
    const double g1 = x.resume != Dropout::kNoResume
                          ? static_cast<double>(x.resume) * core::kFramePeriod_s
                          : ta.t1;
    ta.gaps.push_back(Gap{g0, std::max(g0, g1), x});
  }
  std::sort(ta.gaps.begin(), ta.gaps.end(),
            [](const Gap& a, const Gap& b) { return a.d.first < b.d.first; });

  const std::string ms_per_column = fmt("%.0f ms", (ta.t1 - ta.t0) / kPlotW * 1e3);
  html +=
      "<p class='note'>The plots are decimated for drawing: a time plot keeps, in every pixel "
      "column (" +
      ms_per_column +
      " here), the smallest and the largest sample, so one-sample spikes stay visible, and "
      "every line drops the points that would move it by less than " +
      fmt("%g", kTolPx) +
      " px. <code>harmoni log csv</code> writes every sample. Dashed lines in the time plots "
      "mark mode changes; grey bands mark dropouts (frames whose records were lost), and no "
      "line or span is drawn across one.</p>\n";
  if (cycle != nullptr) fill_mode_spans(d, *cycle, ta);
  html += summary_section(d, cycle, ta);
  if (cycle != nullptr) cycle_section(page, d, *cycle, has_map ? &map : nullptr, ta);
  html += table_section(d, "events", "event");
  html += table_section(d, "parameter changes", "param_change");

  // Any other message: one time plot per field family.
  for (const auto& [id, pf] : d.formats) {
    if (is(pf, "cycle") || is(pf, "map_info") || is(pf, "map_run") || is(pf, "event") ||
        is(pf, "mode_change") || is(pf, "param_change")) {
      continue;
    }
    const auto& rows = rows_of(d, pf);
    if (rows.empty()) continue;
    html += "<h2>" + html_escape(pf.name) + " (" + std::to_string(rows.size()) + " records)</h2>\n";
    family_figures(
        page, pf, std::string(pf.name) + "-", times_of(rows), columns_of(pf, rows), ta,
        [](int) { return true; }, [](int) { return nullptr; });
  }
  if (has_map && page.html.find("<svg id='map-plot'") == std::string::npos) {
    html += "<h2>map</h2>";  // a map but no trajectory to draw over it
    page.add(map_plot("map (map frame, m)", {}, &map, ta));
  }
  if (page.plots == 0) html += "<p>No data records to plot.</p>";
  html += "</body></html>\n";
  // Through a temporary beside it: a failed write leaves no half-written page.
  const std::string werr = hal::write_file_atomically(out, html.data(), html.size());
  if (!werr.empty()) {
    log_err(werr);
    return 1;
  }
  std::printf("wrote %s: %zu plots, %zu bytes\n", out.c_str(), page.plots, html.size());
  if (d.damaged()) {
    std::printf("DAMAGED: %s; the report shows the records before it\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

}  // namespace harmoni::cli
