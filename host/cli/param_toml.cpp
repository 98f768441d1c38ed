#include "host/cli/param_toml.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "hal/common/read_file.hpp"
#include "hal/common/toml_fields.hpp"

namespace harmoni::cli {

std::string read_param_toml(const std::string& path,
                            const std::function<std::string(const std::string&)>& unknown,
                            std::vector<ParamTomlEntry>& out) {
  std::string text;
  if (std::string e = hal::read_regular_file(path, hal::kMaxTextFileBytes, text); !e.empty()) {
    if (e.rfind("cannot open ", 0) == 0) e.replace(0, 11, "cannot read");  // the old wording
    return e;
  }
  return parse_param_toml(text, path, unknown, out);
}

std::string parse_param_toml(const std::string& text, const std::string& path,
                             const std::function<std::string(const std::string&)>& unknown,
                             std::vector<ParamTomlEntry>& out) {
  hal::TomlFields doc;
  const std::string e = hal::parse_toml_fields(text, path, doc);
  if (!e.empty()) return path + ":" + e;
  std::vector<ParamTomlEntry> entries;
  for (const hal::TomlField& field : doc.values) {
    const std::string at = path + ":" + std::to_string(field.line) + ": ";
    ParamTomlEntry t;
    t.line = field.line;
    t.def = core::find_param(field.key.c_str());
    if (t.def == nullptr) return at + unknown(field.key);
    const toml::node& v = *field.node;
    if (const auto* b = v.as_boolean()) {
      t.value = {core::ParamType::Bool, b->get() ? 1.0 : 0.0};
    } else if (v.is_integer()) {
      t.value = {core::ParamType::Int, hal::toml_number(v)};
    } else if (v.is_floating_point()) {
      t.value = {core::ParamType::Float, hal::toml_number(v)};
      if (!std::isfinite(t.value.value)) {
        const double x = t.value.value;
        return at + field.key + " = " +
               (std::isnan(x) ? "nan"
                : x > 0       ? "inf"
                              : "-inf") +
               " is not a finite number";
      }
    } else {
      return at + field.key + " needs a number, true or false";
    }
    entries.push_back(t);
  }
  out = std::move(entries);
  return {};
}

std::string param_toml_value(const core::ParamDef& d, double v) {
  char b[64];
  if (d.type == core::ParamType::Bool) return v != 0.0 ? "true" : "false";
  if (d.type == core::ParamType::Int) {
    std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v));
    return b;
  }
  std::snprintf(b, sizeof b, "%.15g", v);
  if (std::strtod(b, nullptr) != v) std::snprintf(b, sizeof b, "%.17g", v);
  // Keep a Float a Float when read back: 2 -> 2.0.
  if (std::isfinite(v) && std::strpbrk(b, ".eE") == nullptr) std::strcat(b, ".0");
  return b;
}

void write_param_toml(std::FILE* f, const std::string& source,
                      const std::function<double(const core::ParamDef&)>& value_of) {
  std::fprintf(f, "# HARMONI parameters read from %s (table hash %08x)\n", source.c_str(),
               core::param_table_hash());
  // One [section] per prefix (TOML defines each table once), in first-appearance order.
  auto section_of = [](const std::string& name) {
    const std::size_t dot = name.rfind('.');
    return dot == std::string::npos ? std::string() : name.substr(0, dot);
  };
  std::vector<std::string> sections;
  for (const auto& d : core::kParamTable) {
    const std::string sec = section_of(d.name);
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
      sections.push_back(sec);
    }
  }
  for (const std::string& sec : sections) {
    if (!sec.empty()) std::fprintf(f, "\n[%s]\n", sec.c_str());
    for (const auto& d : core::kParamTable) {
      const std::string name = d.name;
      if (section_of(name) != sec) continue;
      std::fprintf(f, "# %s; [%g, %g] %s%s\n", d.description, d.min, d.max, d.unit,
                   d.live ? "" : "; not live-tunable");
      std::fprintf(f, "%s = %s\n", name.substr(sec.empty() ? 0 : sec.size() + 1).c_str(),
                   param_toml_value(d, value_of(d)).c_str());
    }
  }
}

}  // namespace harmoni::cli
