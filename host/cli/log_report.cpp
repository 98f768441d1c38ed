#include "host/cli/log_report.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "firmware/core/executive.hpp"
#include "hal/common/atomic_file.hpp"
#include "host/cli/log_decode.hpp"
#include "host/cli/log_report_parts.hpp"
#include "host/cli/svg_plot.hpp"

namespace harmoni::cli {
namespace {
using namespace svg;     // the kit the page is drawn with
using namespace report;  // the page's pieces (log_report_parts.hpp)

// One page, top to bottom: the map under the base and reference trajectories; the mode timeline
// and the mode changes; grouped time plots (base vs reference, speed commands, haptic force,
// leader, torques, joints); the flags strip; events and parameter changes as tables; then a plot
// for every cycle column no group covers, so a new column never silently vanishes. Every time
// plot shares one time axis, so they line up under the timeline.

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
    if (ta.spans.empty() || m != ta.spans.back().state || gap) {
      if (!ta.spans.empty() && gap) ta.spans.back().t1 = ta.hold_until(ta.spans.back().t1, t);
      if (!ta.spans.empty() && !gap) ta.spans.back().t1 = t;
      ta.spans.push_back(StateSpan{t, t, m});
    } else {
      ta.spans.back().t1 = t;
    }
  }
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
  html += has_map                ? "<p>map: " + html_escape(map_summary(map)) + "</p>\n"
          : !map.refused.empty() ? "<p class='warn'>map: " + html_escape(map.refused) + "</p>\n"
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
    ta.gaps.push_back(Gap{g0, std::max(g0, g1), x.first, x.lost});
  }
  std::sort(ta.gaps.begin(), ta.gaps.end(),
            [](const Gap& a, const Gap& b) { return a.first_frame < b.first_frame; });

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
