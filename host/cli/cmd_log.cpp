// harmoni log: inspect, convert, plot and download logs (format in firmware/core/log_format.hpp).
//
//   harmoni log info FILE                 header, formats and fields, records, dropouts, damage
//   harmoni log csv FILE -o DIR           one CSV per message format (+ params.csv, dropouts.csv)
//   harmoni log report FILE -o HTML       one self-contained HTML page of plots
//   harmoni log download [--link ADDR:PORT] -o FILE   from a running harmoni-fw, resumable
//
// A damaged log is decoded up to the damage; every subcommand says where it stopped.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/core/executive.hpp"
#include "firmware/core/log_reader.hpp"
#include "firmware/core/params.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/posix/host_link_client.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {

constexpr const char* kUsage =
    "usage: harmoni log info FILE\n"
    "       harmoni log csv FILE -o DIR\n"
    "       harmoni log report FILE -o report.html\n"
    "       harmoni log download [--link ADDR:PORT] [--timeout MS] -o FILE\n";

void err(const std::string& m) { std::fprintf(stderr, "harmoni log: %s\n", m.c_str()); }

struct Row {
  std::uint64_t frame = 0;
  std::vector<double> v;
};

struct Decoded {
  std::size_t file_size = 0;
  core::LogHeader header;
  std::map<int, core::ParsedFormat> formats;
  std::map<int, std::vector<Row>> rows;
  std::vector<std::pair<std::string, double>> params;  // the snapshot
  std::vector<std::pair<std::uint64_t, std::uint32_t>> dropouts;
  std::uint64_t bad_records = 0;  // data records that do not match their format
  core::LogStatus status = core::LogStatus::kOk;
  std::size_t error_offset = 0;
  std::size_t blocks = 0;
  bool damaged() const { return status != core::LogStatus::kEnd; }
  std::string damage() const {
    return std::string(core::log_status_text(status)) + " at byte " + std::to_string(error_offset) +
           " of " + std::to_string(file_size);
  }
};

double read_field(core::ByteReader& r, core::FieldType t) {
  switch (t) {
    case core::FieldType::U8:
      return r.u8();
    case core::FieldType::U32:
      return r.u32();
    case core::FieldType::U64:
      return static_cast<double>(r.u64());
    case core::FieldType::I32:
      return r.i32();
    case core::FieldType::F32:
      return r.f32();
    case core::FieldType::F64:
      return r.f64();
  }
  return 0.0;
}

// Returns "" or why the file could not be read at all (a damaged log still decodes).
std::string decode(const std::string& path, Decoded& d) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot open '" + path + "': " + std::strerror(errno);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                        std::istreambuf_iterator<char>());
  d.file_size = bytes.size();
  core::LogReader rd(bytes.data(), bytes.size());
  if (!rd.read_header(d.header)) return "'" + path + "' is not a HARMONI log (bad header)";
  core::LogRecordView r;
  while (rd.next(r)) {
    if (r.kind == core::RecordKind::Format) {
      core::ParsedFormat pf;
      if (core::parse_format(r, pf)) d.formats[pf.msg_id] = pf;
    } else if (r.kind == core::RecordKind::Data) {
      const auto it = d.formats.find(r.msg_id);
      if (it == d.formats.end() || r.body_len != 8 + it->second.data_size()) {
        ++d.bad_records;
        continue;
      }
      core::ByteReader b(r.body, r.body_len);
      Row row;
      row.frame = b.u64();
      for (std::uint8_t i = 0; i < it->second.n_fields; ++i) {
        row.v.push_back(read_field(b, it->second.fields[i].type));
      }
      d.rows[r.msg_id].push_back(std::move(row));
    } else if (r.kind == core::RecordKind::Dropout) {
      std::uint64_t first = 0;
      std::uint32_t lost = 0;
      if (core::parse_dropout(r, first, lost)) d.dropouts.emplace_back(first, lost);
    } else if (r.kind == core::RecordKind::Params) {
      core::ByteReader b(r.body, r.body_len);
      const std::size_t n = b.u16();
      for (std::size_t i = 0; i < n && b.ok(); ++i) {
        (void)b.u16();
        char name[256];
        b.str(name, sizeof name);
        const double v = b.f64();
        if (b.ok()) d.params.emplace_back(name, v);
      }
    }
  }
  d.status = rd.status();
  d.error_offset = rd.error_offset();
  d.blocks = rd.blocks_read();
  return {};
}

int field_index(const core::ParsedFormat& pf, const char* name) {
  for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
    if (std::strcmp(pf.fields[i].name, name) == 0) return i;
  }
  return -1;
}

const core::ParsedFormat* find_format(const Decoded& d, const char* name) {
  for (const auto& [id, pf] : d.formats) {
    if (std::strcmp(pf.name, name) == 0) return &pf;
  }
  return nullptr;
}

const std::vector<Row>& rows_of(const Decoded& d, const core::ParsedFormat& pf) {
  static const std::vector<Row> kNone;
  const auto it = d.rows.find(pf.msg_id);
  return it == d.rows.end() ? kNone : it->second;
}

// The controller's static map as the log carries it (firmware/app/cycle_log.hpp): the last
// map_info record and the map_run records from its frame on. Free cells have no runs.
struct LogMap {
  struct Run {
    int cy = 0, cx0 = 0, length = 0, value = 0;
  };
  int width = 0, height = 0;
  double resolution_m = 0, origin_x_m = 0, origin_y_m = 0;
  double goal_x_m = NAN, goal_y_m = NAN, goal_yaw_rad = NAN;
  std::vector<Run> runs;
  std::uint64_t first_frame = 0, last_frame = 0;  // the frames the map was written in
  std::size_t bad_runs = 0;                       // outside the map's geometry, not drawn

  bool has_goal() const { return std::isfinite(goal_x_m) && std::isfinite(goal_y_m); }
  double width_m() const { return width * resolution_m; }
  double height_m() const { return height * resolution_m; }
};

// A cell count or index read from a log; false if it is no such thing (a damaged field).
bool cell_number(double v, int& out) {
  if (!(v >= 0.0 && v <= 1e6) || v != std::floor(v)) return false;
  out = static_cast<int>(v);
  return true;
}

// False when the log has no usable map_info record (older logs, runs without a map).
bool find_map(const Decoded& d, LogMap& m) {
  const core::ParsedFormat* info = find_format(d, "map_info");
  if (info == nullptr || rows_of(d, *info).empty()) return false;
  const int iw = field_index(*info, "width"), ih = field_index(*info, "height");
  const int ir = field_index(*info, "resolution"), iox = field_index(*info, "origin_x");
  const int ioy = field_index(*info, "origin_y");
  if (iw < 0 || ih < 0 || ir < 0 || iox < 0 || ioy < 0) return false;
  const Row& last = rows_of(d, *info).back();
  auto at = [](const Row& r, int i) { return r.v[static_cast<std::size_t>(i)]; };
  m.resolution_m = at(last, ir);
  m.origin_x_m = at(last, iox);
  m.origin_y_m = at(last, ioy);
  if (!cell_number(at(last, iw), m.width) || !cell_number(at(last, ih), m.height) || m.width == 0 ||
      m.height == 0 || !(m.resolution_m > 0) || !std::isfinite(m.resolution_m) ||
      !std::isfinite(m.origin_x_m) || !std::isfinite(m.origin_y_m)) {
    return false;
  }
  const int igx = field_index(*info, "goal_x"), igy = field_index(*info, "goal_y");
  const int igyaw = field_index(*info, "goal_yaw");
  if (igx >= 0 && igy >= 0 && igyaw >= 0) {
    m.goal_x_m = at(last, igx);
    m.goal_y_m = at(last, igy);
    m.goal_yaw_rad = at(last, igyaw);
  }
  m.first_frame = m.last_frame = last.frame;
  const core::ParsedFormat* run = find_format(d, "map_run");
  if (run == nullptr) return true;
  const int icy = field_index(*run, "cy"), icx = field_index(*run, "cx0");
  const int il = field_index(*run, "length"), iv = field_index(*run, "value");
  if (icy < 0 || icx < 0 || il < 0 || iv < 0) return true;
  for (const Row& r : rows_of(d, *run)) {
    if (r.frame < last.frame) continue;  // a run of an earlier map or goal
    LogMap::Run x;
    if (!cell_number(at(r, icy), x.cy) || !cell_number(at(r, icx), x.cx0) ||
        !cell_number(at(r, il), x.length) || !cell_number(at(r, iv), x.value) || x.cy >= m.height ||
        x.length == 0 || x.cx0 + x.length > m.width) {
      ++m.bad_runs;
      continue;
    }
    m.runs.push_back(x);
    m.last_frame = std::max(m.last_frame, r.frame);
  }
  return true;
}

std::string map_summary(const LogMap& m) {
  char b[320];
  std::snprintf(b, sizeof b,
                "%d x %d cells at %.3f m (%.2f m x %.2f m, origin %.3f, %.3f), %zu runs in frames "
                "%" PRIu64 " .. %" PRIu64,
                m.width, m.height, m.resolution_m, m.width_m(), m.height_m(), m.origin_x_m,
                m.origin_y_m, m.runs.size(), m.first_frame, m.last_frame);
  std::string s = b;
  if (m.has_goal()) {
    std::snprintf(b, sizeof b, ", goal (%.3f m, %.3f m, %.3f rad)", m.goal_x_m, m.goal_y_m,
                  m.goal_yaw_rad);
    s += b;
  } else {
    s += ", no goal";
  }
  if (m.bad_runs > 0) s += ", " + std::to_string(m.bad_runs) + " runs outside the map skipped";
  return s;
}

std::string column_name(const core::ParsedField& f) {
  std::string unit;
  for (const char* p = f.unit; *p != '\0'; ++p) {
    if (std::isalnum(static_cast<unsigned char>(*p))) unit += *p;
    if (*p == '/') unit += 'p';  // m/s -> mps, rad/s -> radps
  }
  return unit.empty() ? f.name : std::string(f.name) + "_" + unit;
}

std::string number(double v, core::FieldType t) {
  char b[40];
  if (t == core::FieldType::F64) {
    std::snprintf(b, sizeof b, "%.17g", v);
  } else if (t == core::FieldType::F32) {
    std::snprintf(b, sizeof b, "%.9g", v);
  } else {
    std::snprintf(b, sizeof b, "%.0f", v);
  }
  return b;
}

int log_info(const std::string& path) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    err(e);
    return 2;
  }
  const auto& h = d.header;
  std::printf("log %s: %zu bytes, version %u, build %08x, parameter table %08x%s\n", path.c_str(),
              d.file_size, h.version, h.build_id, h.param_table_hash,
              h.param_table_hash == core::param_table_hash() ? "" : " (differs from this build)");
  std::uint64_t first = UINT64_MAX;
  std::uint64_t last = 0;
  for (const auto& [id, pf] : d.formats) {
    const auto it = d.rows.find(id);
    const std::size_t n = it == d.rows.end() ? 0 : it->second.size();
    std::printf("  message %-14s id %3d  %2u fields  %8zu records\n", pf.name, id, pf.n_fields, n);
    std::string cols;
    for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
      cols += (i ? ", " : "") + column_name(pf.fields[i]);
    }
    std::printf("    fields: %s\n", cols.c_str());
    if (n > 0) {
      first = std::min(first, it->second.front().frame);
      last = std::max(last, it->second.back().frame);
    }
  }
  if (first != UINT64_MAX) {
    std::printf("  frames %" PRIu64 " .. %" PRIu64 " (%.3f s)\n", first, last,
                static_cast<double>(last - first) * core::kFramePeriod_s);
  }
  LogMap map;
  if (find_map(d, map)) {
    std::printf("  map: %s\n", map_summary(map).c_str());
  } else {
    std::printf("  no map in this log\n");
  }
  int changed = 0;
  for (const auto& [name, v] : d.params) {
    const core::ParamDef* def = core::find_param(name.c_str());
    if (def != nullptr && def->def != v) ++changed;
  }
  std::printf("  parameter snapshot: %zu parameters, %d differ from this build's defaults\n",
              d.params.size(), changed);
  std::uint64_t lost = 0;
  for (const auto& x : d.dropouts) lost += x.second;
  std::printf("  blocks %zu, dropouts %zu (%" PRIu64 " frames of records lost)\n", d.blocks,
              d.dropouts.size(), lost);
  if (d.bad_records > 0) {
    std::printf("  %" PRIu64 " data records did not match their format and were skipped\n",
                d.bad_records);
  }
  if (d.damaged()) {
    std::printf("  DAMAGED: %s; decoded up to there\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

int log_csv(const std::string& path, const std::string& dir) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    err(e);
    return 2;
  }
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    err("cannot create '" + dir + "': " + std::strerror(errno));
    return 1;
  }
  std::size_t files = 0;
  for (const auto& [id, pf] : d.formats) {
    const std::string out = dir + "/" + pf.name + ".csv";
    std::FILE* f = std::fopen(out.c_str(), "w");
    if (f == nullptr) {
      err("cannot write '" + out + "': " + std::strerror(errno));
      return 1;
    }
    // frame and t_s lead every file, unless the format carries its own t_s.
    bool own_t = false;
    for (std::uint8_t i = 0; i < pf.n_fields; ++i) own_t |= column_name(pf.fields[i]) == "t_s";
    std::fprintf(f, own_t ? "frame" : "frame,t_s");
    for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
      std::fprintf(f, ",%s", column_name(pf.fields[i]).c_str());
    }
    std::fprintf(f, "\n");
    const auto it = d.rows.find(id);
    if (it != d.rows.end()) {
      for (const Row& r : it->second) {
        std::fprintf(f, "%" PRIu64, r.frame);
        if (!own_t) std::fprintf(f, ",%.3f", static_cast<double>(r.frame) * core::kFramePeriod_s);
        for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
          std::fprintf(f, ",%s", number(r.v[i], pf.fields[i].type).c_str());
        }
        std::fprintf(f, "\n");
      }
    }
    std::fclose(f);
    ++files;
  }
  if (std::FILE* f = std::fopen((dir + "/params.csv").c_str(), "w")) {
    std::fprintf(f, "name,value\n");
    for (const auto& [name, v] : d.params) std::fprintf(f, "%s,%.17g\n", name.c_str(), v);
    std::fclose(f);
    ++files;
  }
  if (std::FILE* f = std::fopen((dir + "/dropouts.csv").c_str(), "w")) {
    std::fprintf(f, "first_frame,frames_lost\n");
    for (const auto& [first, n] : d.dropouts) std::fprintf(f, "%" PRIu64 ",%u\n", first, n);
    std::fclose(f);
    ++files;
  }
  std::printf("wrote %zu CSV files to %s\n", files, dir.c_str());
  if (d.damaged()) {
    std::printf("DAMAGED: %s; the CSV files hold the records before it\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------- report

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') {
      o += "&lt;";
    } else if (c == '>') {
      o += "&gt;";
    } else if (c == '&') {
      o += "&amp;";
    } else {
      o += c;
    }
  }
  return o;
}

const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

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
constexpr const char* kGoalColor = "#2ca02c";

// One inline SVG line plot; at most ~1500 points per series, so pages stay small.
// With a map (equal axes only), the plot spans the whole map and draws it under the series.
std::string svg_plot(const std::string& title, const std::string& xlabel,
                     const std::vector<Series>& series, bool equal_axes = false,
                     const LogMap* map = nullptr) {
  constexpr double W = 920, L = 70, R = 160, T = 28, B = 36;
  const double h = equal_axes ? 420 : 230;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto include = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) include(s.x[i], s.y[i]);
  }
  if (map != nullptr) {
    include(map->origin_x_m, map->origin_y_m);
    include(map->origin_x_m + map->width_m(), map->origin_y_m + map->height_m());
    if (map->has_goal()) include(map->goal_x_m, map->goal_y_m);
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pw = W - L - R;
  const double ph = h - T - B;
  if (equal_axes) {  // same scale on both axes, so a trajectory keeps its shape
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph, s = std::max(sx, sy);
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - s * pw / 2, x1 = cx + s * pw / 2, y0 = cy - s * ph / 2, y1 = cy + s * ph / 2;
  }
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return T + ph - (y - y0) / (y1 - y0) * ph; };
  char b[512];
  std::string o;
  std::snprintf(b, sizeof b,
                "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' "
                "style='background:#fff;border:1px solid #ccc;margin:6px 0'>"
                "<text x='%.0f' y='18' font-size='14' font-weight='bold'>%s</text>",
                W, h, L, html_escape(title).c_str());
  o += b;
  std::snprintf(b, sizeof b,
                "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#999'/>", L,
                T, pw, ph);
  o += b;
  for (int i = 0; i <= 4; ++i) {
    const double yv = y0 + (y1 - y0) * i / 4, xv = x0 + (x1 - x0) * i / 4;
    std::snprintf(b, sizeof b,
                  "<text x='%.0f' y='%.1f' font-size='11' text-anchor='end'>%.4g</text>"
                  "<text x='%.1f' y='%.0f' font-size='11' text-anchor='middle'>%.4g</text>",
                  L - 4, py(yv) + 4, yv, px(xv), h - B + 14, xv);
    o += b;
  }
  std::snprintf(b, sizeof b, "<text x='%.0f' y='%.0f' font-size='11'>%s</text>", L + pw / 2, h - 6,
                html_escape(xlabel).c_str());
  o += b;
  std::vector<std::pair<std::string, const char*>> legend;  // after the series' entries
  if (map != nullptr) {
    // The map layer in cell coordinates: one transform takes cells to the plot's pixels (y up).
    const double sx = map->resolution_m * pw / (x1 - x0);
    const double sy = map->resolution_m * ph / (y1 - y0);
    std::snprintf(b, sizeof b,
                  "<g id='map' transform='matrix(%.6f 0 0 %.6f %.3f %.3f)' "
                  "shape-rendering='crispEdges'>"
                  "<rect x='0' y='0' width='%d' height='%d' fill='none' stroke='#ccc' "
                  "vector-effect='non-scaling-stroke'/>",
                  sx, -sy, px(map->origin_x_m), py(map->origin_y_m), map->width, map->height);
    o += b;
    for (const CellRect& r : merge_runs(map->runs)) {
      std::snprintf(b, sizeof b, "<rect x='%d' y='%d' width='%d' height='%d' fill='%s'/>", r.cx,
                    r.cy, r.w, r.h, r.value == nav::kOccUnknown ? kUnknownFill : kOccupiedFill);
      o += b;
    }
    o += "</g>";
    legend.emplace_back("occupied", kOccupiedFill);
    legend.emplace_back("unknown", kUnknownFill);
    if (map->has_goal()) {
      const double gx = px(map->goal_x_m), gy = py(map->goal_y_m);
      const double yaw = std::isfinite(map->goal_yaw_rad) ? map->goal_yaw_rad : 0.0;
      std::snprintf(b, sizeof b,
                    "<g id='goal'><circle cx='%.1f' cy='%.1f' r='6' fill='none' stroke='%s' "
                    "stroke-width='2'/><line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' "
                    "stroke='%s' stroke-width='2'/></g>",
                    gx, gy, kGoalColor, gx, gy, gx + 16 * std::cos(yaw), gy - 16 * std::sin(yaw),
                    kGoalColor);
      o += b;
      legend.emplace_back("goal", kGoalColor);
    }
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::size_t stride = std::max<std::size_t>(1, s.x.size() / 1500);
    std::string pts;
    for (std::size_t i = 0; i < s.x.size(); i += stride) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      std::snprintf(b, sizeof b, "%.1f,%.1f ", px(s.x[i]), py(s.y[i]));
      pts += b;
    }
    const char* c = kColors[k % 10];
    o += "<polyline fill='none' stroke-width='1.3' stroke='" + std::string(c) + "' points='" + pts +
         "'/>";
    std::snprintf(b, sizeof b,
                  "<rect x='%.0f' y='%.0f' width='10' height='10' fill='%s'/>"
                  "<text x='%.0f' y='%.0f' font-size='11'>%s</text>",
                  W - R + 10, T + 14.0 * static_cast<double>(k), c, W - R + 24,
                  T + 9 + 14.0 * static_cast<double>(k), html_escape(s.name).c_str());
    o += b;
  }
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const double k = static_cast<double>(series.size() + i);
    std::snprintf(b, sizeof b,
                  "<rect x='%.0f' y='%.0f' width='10' height='10' fill='%s'/>"
                  "<text x='%.0f' y='%.0f' font-size='11'>%s</text>",
                  W - R + 10, T + 14.0 * k, legend[i].second, W - R + 24, T + 9 + 14.0 * k,
                  legend[i].first.c_str());
    o += b;
  }
  return o + "</svg>\n";
}

std::string group_of(const std::string& field) {
  // q_lra_3 -> q_lra; base_x -> base_x
  const std::size_t u = field.rfind('_');
  if (u == std::string::npos || u + 1 == field.size()) return field;
  for (std::size_t i = u + 1; i < field.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(field[i]))) return field;
  }
  return field.substr(0, u);
}

int log_report(const std::string& path, const std::string& out) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    err(e);
    return 2;
  }
  std::string html =
      "<!DOCTYPE html><html><head><meta charset='utf-8'><title>HARMONI log report</title>"
      "<style>body{font-family:sans-serif;margin:16px;background:#f6f6f6}"
      ".warn{background:#fdd;border:1px solid #c00;padding:8px}</style></head><body>";
  html += "<h1>HARMONI log report</h1><p>" + html_escape(path) + ": " +
          std::to_string(d.file_size) + " bytes, " + std::to_string(d.blocks) + " blocks, " +
          std::to_string(d.dropouts.size()) + " dropouts</p>";
  if (d.damaged()) {
    html += "<p class='warn'>DAMAGED: " + html_escape(d.damage()) +
            "; the plots show the records before it.</p>";
  }
  LogMap map;
  const bool has_map = find_map(d, map);
  html += has_map ? "<p>map: " + html_escape(map_summary(map)) + "</p>"
                  : std::string("<p>no map in this log</p>");
  std::size_t plots = 0;
  bool map_drawn = false;
  for (const auto& [id, pf] : d.formats) {
    const auto it = d.rows.find(id);
    if (it == d.rows.end() || it->second.empty()) continue;
    // The map's records are drawn under the trajectories, not plotted over time.
    if (std::strcmp(pf.name, "map_info") == 0 || std::strcmp(pf.name, "map_run") == 0) continue;
    const auto& rows = it->second;
    html += "<h2>" + html_escape(pf.name) + " (" + std::to_string(rows.size()) + " records)</h2>";
    auto column = [&](const char* name) { return field_index(pf, name); };
    auto xy = [&](int xi, int yi, const std::string& label) {
      Series s;
      s.name = label;
      for (const Row& r : rows) {
        s.x.push_back(r.v[static_cast<std::size_t>(xi)]);
        s.y.push_back(r.v[static_cast<std::size_t>(yi)]);
      }
      return s;
    };
    // The map view: actual and reference base trajectories, where the log has them.
    const int bx = column("base_x"), by = column("base_y");
    if (bx >= 0 && by >= 0) {
      std::vector<Series> traj{xy(bx, by, "base")};
      const int rx = column("ref_x"), ry = column("ref_y");
      if (rx >= 0 && ry >= 0) traj.push_back(xy(rx, ry, "reference"));
      html += svg_plot(has_map && !map_drawn ? "map and base trajectory (map frame, m)"
                                             : "base trajectory (map frame, m)",
                       "x [m]", traj, true, has_map && !map_drawn ? &map : nullptr);
      map_drawn = has_map;
      ++plots;
    }
    // Every other field: one time plot per group (q_lra_0..6 together).
    std::vector<std::string> order;
    std::map<std::string, std::vector<int>> groups;
    for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
      if (column_name(pf.fields[i]) == "t_s") continue;  // the time axis itself
      const std::string g = group_of(pf.fields[i].name);
      if (groups.find(g) == groups.end()) order.push_back(g);
      groups[g].push_back(i);
    }
    for (const auto& g : order) {
      std::vector<Series> ss;
      for (int i : groups[g]) {
        Series s;
        s.name = column_name(pf.fields[i]);
        for (const Row& r : rows) {
          s.x.push_back(static_cast<double>(r.frame) * core::kFramePeriod_s);
          s.y.push_back(r.v[static_cast<std::size_t>(i)]);
        }
        ss.push_back(std::move(s));
      }
      const std::string unit = pf.fields[groups[g][0]].unit;
      const std::string title = (g == "mode" ? std::string("mode timeline") : g) +
                                (unit.empty() ? "" : " [" + unit + "]");
      html += svg_plot(title, "t [s]", ss);
      ++plots;
    }
  }
  if (has_map && !map_drawn) {  // a map but no trajectory to draw over it
    html += "<h2>map</h2>" + svg_plot("map (map frame, m)", "x [m]", {}, true, &map);
    ++plots;
  }
  if (plots == 0) html += "<p>No data records to plot.</p>";
  html += "</body></html>\n";
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (f == nullptr || std::fwrite(html.data(), 1, html.size(), f) != html.size()) {
    if (f) std::fclose(f);
    err("cannot write '" + out + "': " + std::strerror(errno));
    return 1;
  }
  std::fclose(f);
  std::printf("wrote %s: %zu plots, %zu bytes\n", out.c_str(), plots, html.size());
  if (d.damaged()) {
    std::printf("DAMAGED: %s; the report shows the records before it\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------- download

int log_download(const std::string& endpoint, int timeout_ms, const std::string& out) {
  hal::HostLinkClient c;
  std::string e = c.open(endpoint);
  if (!e.empty()) {
    err("--link: " + e);
    return 2;
  }
  c.set_timeout(timeout_ms, 3);
  std::uint64_t size = 0;
  bool complete = false;
  e = c.log_info(size, complete);
  if (!e.empty()) {
    err(e);
    return 1;
  }
  // Resume: the bytes already here must be the target's first bytes.
  std::uint64_t have = 0;
  std::uint32_t local_crc = 0;
  if (std::FILE* f = std::fopen(out.c_str(), "rb")) {
    std::vector<std::uint8_t> buf(1 << 16);
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
      local_crc = core::crc32(buf.data(), n, local_crc);
      have += n;
    }
    std::fclose(f);
  }
  if (have > size) {
    err("'" + out + "' has " + std::to_string(have) + " bytes but the target's log only " +
        std::to_string(size) +
        ": it is not a partial copy of this log (remove it or pick another -o)");
    return 1;
  }
  if (have > 0) {
    std::uint32_t remote_crc = 0;
    e = c.log_crc(have, remote_crc);
    if (!e.empty()) {
      err(e);
      return 1;
    }
    if (remote_crc != local_crc) {
      err("the first " + std::to_string(have) + " bytes of '" + out +
          "' differ from the target's log: it is not a partial copy (remove it or pick another "
          "-o)");
      return 1;
    }
  }
  std::FILE* f = std::fopen(out.c_str(), have > 0 ? "ab" : "wb");
  if (f == nullptr) {
    err("cannot write '" + out + "': " + std::strerror(errno));
    return 1;
  }
  const std::uint64_t resumed_at = have;
  hal::LogChunk chunk;
  for (;;) {
    e = c.log_read(have, hal::link::kLogChunk, chunk);
    if (!e.empty()) break;
    if (!chunk.bytes.empty() &&
        std::fwrite(chunk.bytes.data(), 1, chunk.bytes.size(), f) != chunk.bytes.size()) {
      e = "writing '" + out + "' failed: " + std::strerror(errno);
      break;
    }
    have += chunk.bytes.size();
    size = chunk.size;
    complete = chunk.complete;
    if (chunk.bytes.empty()) break;  // caught up with the target
  }
  const bool closed = std::fclose(f) == 0;
  if (!e.empty() || !closed) {
    err((e.empty() ? "closing '" + out + "' failed" : e) + "; " + std::to_string(have) +
        " bytes are in '" + out + "': run the same command again to resume");
    return 1;
  }
  std::printf("downloaded %" PRIu64 " bytes to %s", have - resumed_at, out.c_str());
  if (resumed_at > 0) std::printf(" (resumed at byte %" PRIu64 ")", resumed_at);
  std::printf(", %" PRIu64 " bytes in all\n", have);
  if (!complete) {
    std::printf("the target is still writing this log; run again later to fetch the rest\n");
  }
  return 0;
}

}  // namespace

int cmd_log(int argc, char** argv) {
  std::vector<std::string> pos;
  std::string out;
  std::string endpoint = "127.0.0.1:" + std::to_string(hal::link::kDefaultPort);
  int timeout_ms = 1000;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--link" && i + 1 < argc) {
      endpoint = argv[++i];
    } else if (a == "--timeout" && i + 1 < argc) {
      timeout_ms = std::atoi(argv[++i]);
      if (timeout_ms < 10 || timeout_ms > 60000) {
        err("--timeout needs milliseconds (10..60000)");
        return 2;
      }
    } else if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      err("unknown or incomplete option '" + a + "'");
      std::fprintf(stderr, "%s", kUsage);
      return 2;
    } else {
      pos.push_back(a);
    }
  }
  const std::string sub = pos.empty() ? "" : pos[0];
  if (sub == "info" && pos.size() == 2 && out.empty()) return log_info(pos[1]);
  if ((sub == "csv" || sub == "report") && pos.size() == 2) {
    if (out.empty()) {
      err("log " + sub + " needs -o " + (sub == "csv" ? "DIR" : "FILE.html"));
      return 2;
    }
    return sub == "csv" ? log_csv(pos[1], out) : log_report(pos[1], out);
  }
  if (sub == "download" && pos.size() == 1) {
    if (out.empty()) {
      err("log download needs -o FILE");
      return 2;
    }
    return log_download(endpoint, timeout_ms, out);
  }
  std::fprintf(stderr, "%s", kUsage);
  return 2;
}

HARMONI_CLI_COMMAND("log", cmd_log, "inspect, convert, plot or download a log");

}  // namespace harmoni::cli
