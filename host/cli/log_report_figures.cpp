// The report's drawn views: the mode timeline, the flags strip and the map with the trajectories.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "firmware/nav/nav_types.hpp"
#include "host/cli/log_report_parts.hpp"

namespace harmoni::cli::report {
using namespace svg;  // the kit the page is drawn with

// The mode timeline: one row per mode the firmware names (and any other value the log holds),
// a coloured span for each stretch in a mode, its length written in when there is room.
std::string mode_timeline(const TimeAxis& ta) {
  std::vector<double> rows;
  for (int m = 0; m <= 255; ++m) {
    if (is_mode(m)) rows.push_back(m);
  }
  for (const StateSpan& s : ta.spans) {
    if (std::find(rows.begin(), rows.end(), s.state) == rows.end()) rows.push_back(s.state);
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
    const StateSpan& s = ta.spans[i];
    const double x0 = ax.px(s.t0), w = std::max(1.0, ax.px(s.t1) - x0);
    const double y = row_top(row_of(s.state));
    if (i > 0 && ta.spans[i - 1].t1 >= s.t0) {  // the step from the previous mode's row
      const double yp = row_top(row_of(ta.spans[i - 1].state));
      o += fmt("<line class='step' x1='%.1f' y1='%.0f' x2='%.1f' y2='%.0f'/>", x0, yp + kRowH / 2,
               x0, y + kRowH / 2);
    }
    const std::string name = mode_label(s.state);
    o += fmt("<rect class='span' x='%.1f' y='%.0f' width='%.1f' height='%.0f' fill='%s'>", x0,
             y + 2, w, kRowH - 4, state_color(s.state)) +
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
    const char* c = lane.hex ? "#d62728" : lane_color(li);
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
  o += gap_bands(ax, ta) + state_markers(ax, ta);
  o += fmt("<text class='xt' x='%.0f' y='%.0f'>t [s]</text>", kL + kPlotW / 2, h - 4);
  return o + "</svg>\n";
}

namespace {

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

constexpr std::size_t kMaxMapRectsDrawn = 200000;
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

}  // namespace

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
    // The page stays bounded whatever the log claims: at most kMaxMapRectsDrawn rectangles.
    std::size_t drawn = 0, left_out = 0;
    for (const CellRect& r : merge_runs(map->runs)) {
      if (drawn++ >= kMaxMapRectsDrawn) {
        ++left_out;
        continue;
      }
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
          if (drawn++ >= kMaxMapRectsDrawn) {
            ++left_out;
            continue;
          }
          o += fmt("<rect x='%d' y='%d' width='%d' height='%d'/>", r.cx, r.cy, r.w, r.h);
        }
        o += "</g>";
        legend.emplace_back(kSeenGroups[k].label, kSeenGroups[k].fill);
      }
      o += "</g>";
    }
    if (left_out > 0) {
      o +=
          fmt("<text class='map-cap' x='%.1f' y='%.1f'>%zu map rectangles not drawn (at most %zu "
              "are)</text>",
              px(x0) + 4.0, py(y1) + 14.0, left_out, kMaxMapRectsDrawn);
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
    const std::vector<Piece> pieces = xy_pieces(*s.x, *s.y, s.valid, s.t, ax, ta);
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

}  // namespace harmoni::cli::report
