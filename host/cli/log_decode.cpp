#include "host/cli/log_decode.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "hal/common/read_file.hpp"

namespace harmoni::cli {
namespace {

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

}  // namespace

void log_err(const std::string& m) { std::fprintf(stderr, "harmoni log: %s\n", m.c_str()); }

std::string decode(const std::string& path, Decoded& d) {
  std::vector<std::uint8_t> bytes;
  if (std::string e = hal::read_regular_file(path, hal::kMaxInputFileBytes, bytes); !e.empty()) {
    return e;
  }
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
      for (auto it2 = d.dropouts.rbegin();
           it2 != d.dropouts.rend() && it2->resume == Dropout::kNoResume; ++it2) {
        it2->resume = row.frame;
      }
      d.rows[r.msg_id].push_back(std::move(row));
    } else if (r.kind == core::RecordKind::Dropout) {
      std::uint64_t first = 0;
      std::uint32_t lost = 0;
      if (core::parse_dropout(r, first, lost)) d.dropouts.push_back(Dropout{first, lost});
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
  if (m.width > kMaxLogMapSide || m.height > kMaxLogMapSide ||
      static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) > kMaxLogMapCells) {
    m.refused = "the map_info record claims " + std::to_string(m.width) + " x " +
                std::to_string(m.height) + " cells, more than the " +
                std::to_string(kMaxLogMapSide) + " x " + std::to_string(kMaxLogMapSide) +
                " these tools read (damaged or not from this firmware); map not read";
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
  // What the lidar saw: every cell any pass marked, once, with the number of passes that did.
  const core::ParsedFormat* obs = find_format(d, "obstacle_run");
  if (obs == nullptr) return true;
  const int op = field_index(*obs, "pass"), ocy = field_index(*obs, "cy");
  const int ocx = field_index(*obs, "cx0"), ol = field_index(*obs, "length");
  if (op < 0 || ocy < 0 || ocx < 0 || ol < 0) return true;
  const std::size_t n_cells =
      static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height);
  std::vector<int> count(n_cells, 0), last_pass(n_cells, -1);
  std::vector<int> passes;
  for (const Row& r : rows_of(d, *obs)) {
    if (r.frame < last.frame) continue;  // seen on an earlier map
    int cy = 0, cx0 = 0, len = 0, pass = 0;
    if (!cell_number(at(r, ocy), cy) || !cell_number(at(r, ocx), cx0) ||
        !cell_number(at(r, ol), len) || !cell_number(at(r, op), pass) || cy >= m.height ||
        len == 0 || cx0 + len > m.width) {
      ++m.bad_runs;
      continue;
    }
    if (std::find(passes.begin(), passes.end(), pass) == passes.end()) passes.push_back(pass);
    for (int cx = cx0; cx < cx0 + len; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(m.width) +
                            static_cast<std::size_t>(cx);
      if (last_pass[c] != pass) ++count[c];  // a pass counts once per cell
      last_pass[c] = pass;
    }
  }
  m.seen_passes = static_cast<std::uint32_t>(passes.size());
  for (int cy = 0; cy < m.height; ++cy) {
    const std::size_t row = static_cast<std::size_t>(cy) * static_cast<std::size_t>(m.width);
    for (int cx = 0; cx < m.width;) {
      const int n = count[row + static_cast<std::size_t>(cx)];
      if (n == 0) {
        ++cx;
        continue;
      }
      int end = cx + 1;
      while (end < m.width && count[row + static_cast<std::size_t>(end)] == n) ++end;
      m.seen.push_back({cy, cx, end - cx, n});
      cx = end;
    }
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
  if (m.seen_passes > 0) {
    std::size_t cells = 0;
    std::size_t every = 0;
    for (const LogMap::Run& r : m.seen) {
      cells += static_cast<std::size_t>(r.length);
      if (r.value == static_cast<int>(m.seen_passes)) every += static_cast<std::size_t>(r.length);
    }
    s += "; the lidar marked " + std::to_string(cells) + " cells in " +
         std::to_string(m.seen_passes) + " passes (" + std::to_string(every) + " in every pass)";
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

}  // namespace harmoni::cli
