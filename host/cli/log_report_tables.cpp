// The report's tables: names for the numbers in the records (modes, reasons, notifications,
// fault flags, parameters) and a message's records as a table.
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/executive.hpp"
#include "firmware/core/params.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "host/cli/log_report_parts.hpp"

namespace harmoni::cli::report {
using namespace svg;  // the kit the page is drawn with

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

namespace {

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

}  // namespace

bool is_u32(double v) { return v >= 0.0 && v <= 4294967295.0 && v == std::floor(v); }

std::string fault_label(double v) {
  if (!is_u32(v)) return number(v, core::FieldType::F64);
  const auto f = static_cast<std::uint32_t>(v);
  if (f == 0) return "0";
  char names[200];
  return fmt("0x%08" PRIx32 " (", f) + app::format_fault_flags(f, names, sizeof names) + ")";
}

namespace {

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

}  // namespace

std::string table_section(const Decoded& d, const char* heading, const char* message) {
  const core::ParsedFormat* pf = find_format(d, message);
  if (pf == nullptr) return "";
  const auto& rows = rows_of(d, *pf);
  return std::string("<h3>") + heading + "</h3>\n" +
         (rows.empty() ? std::string("<p>none in this log</p>\n") : record_table(*pf, rows));
}

}  // namespace harmoni::cli::report
