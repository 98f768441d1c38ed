#include "host/cli/svg_plot.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iterator>

namespace harmoni::cli::svg {
namespace {

const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
// One colour per state value: the timeline's spans and the state-change markers in the plots.
const char* kStateColors[] = {"#4c78a8", "#f58518", "#54a24b", "#b279a2",
                              "#e45756", "#72b7b2", "#9d755d", "#eeca3b"};
const char* kLaneColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf"};

double segment_distance(Pt p, Pt a, Pt b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double s =
      len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - s * dx, p.y - a.y - s * dy);
}

}  // namespace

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

std::string px_num(double v) {
  std::string s = fmt("%.1f", v);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s == "-0" ? "0" : s;
}

const char* color(std::size_t k) { return kColors[k % std::size(kColors)]; }
const char* lane_color(std::size_t k) { return kLaneColors[k % std::size(kLaneColors)]; }
const char* state_color(double v) {
  const bool integral = v >= 0.0 && v <= 255.0 && v == std::floor(v);
  return integral ? kStateColors[static_cast<std::size_t>(v) % std::size(kStateColors)] : "#999999";
}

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

std::vector<Piece> xy_pieces(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<char>* valid, const std::vector<double>* t,
                             const Axes& ax, const TimeAxis& ta) {
  std::vector<Piece> pieces;
  Piece cur;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0 && t != nullptr && ta.gap_between((*t)[i - 1], (*t)[i]) && !cur.empty()) {
      pieces.push_back(simplify(cur));
      cur.clear();
    }
    if (drawn(valid, i) && std::isfinite(x[i]) && std::isfinite(y[i])) {
      cur.push_back(Pt{ax.px(x[i]), ax.py(y[i])});
    } else if (!cur.empty()) {
      pieces.push_back(simplify(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) pieces.push_back(simplify(cur));
  return pieces;
}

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

std::string state_markers(const Axes& ax, const TimeAxis& ta) {
  std::string o;
  double last = -1;
  for (std::size_t i = 1; i < ta.spans.size(); ++i) {
    if (ta.spans[i].state == ta.spans[i - 1].state) continue;  // split by a gap only
    const double x = std::round(ax.px(ta.spans[i].t0) * 2) / 2;
    if (x == last) continue;
    last = x;
    o += fmt("<line class='mm' x1='%.1f' y1='%.0f' x2='%.1f' y2='%.0f' stroke='%s'/>", x, ax.top, x,
             ax.top + ax.height, state_color(ta.spans[i].state));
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
    std::uint64_t lost = g.lost_frames;
    std::size_t j = i + 1;
    for (; j < ta.gaps.size() && ax.px(ta.gaps[j].t0) <= x1 + 1; ++j) {
      x1 = std::max(x1, std::clamp(ax.px(ta.gaps[j].t1), lo, hi));
      lost += ta.gaps[j].lost_frames;
    }
    const Gap& last = ta.gaps[j - 1];
    const std::string what =
        j - i == 1 ? fmt("dropout: %u frames of records lost from frame %" PRIu64, g.lost_frames,
                         g.first_frame)
                   : fmt("%zu dropouts: %" PRIu64 " frames of records lost from frame %" PRIu64,
                         j - i, lost, g.first_frame);
    o += fmt("<rect class='gap' x='%.1f' y='%.0f' width='%.1f' height='%.0f'><title>", x0, ax.top,
             x1 - x0, ax.height) +
         what + fmt(" (%.3f s to %.3f s)</title></rect>", g.t0, last.t1);
    i = j;
  }
  return o;
}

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
         gap_bands(ax, ta) + state_markers(ax, ta);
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

}  // namespace harmoni::cli::svg
