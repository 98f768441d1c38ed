// The report's summary table, and the figure specs' column names (one column, or a family).
#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "firmware/core/executive.hpp"
#include "host/cli/log_report_parts.hpp"

namespace harmoni::cli::report {
using namespace svg;  // the kit the page is drawn with

std::string group_of(const std::string& field) {
  // q_lra_3 -> q_lra; base_x -> base_x
  const std::size_t u = field.rfind('_');
  if (u == std::string::npos || u + 1 == field.size()) return field;
  for (std::size_t i = u + 1; i < field.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(field[i]))) return field;
  }
  return field.substr(0, u);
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
      for (const StateSpan& sp : ta.spans) in_mode[sp.state] += sp.t1 - sp.t0;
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

}  // namespace harmoni::cli::report
