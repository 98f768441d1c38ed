#include "hal/common/toml_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <string_view>
#include <tuple>
#include <vector>

namespace harmoni::hal {
namespace {

struct Positioned {
  TomlField field;
  toml::source_position at;
};

void walk(const toml::table& t, const std::string& prefix, std::vector<Positioned>& values,
          std::vector<Positioned>& tables) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const toml::source_position at = k.source().begin;
    Positioned p{TomlField{key, &v, static_cast<int>(at.line)}, at};
    if (const toml::table* sub = v.as_table()) {
      tables.push_back(p);
      walk(*sub, key, values, tables);
    } else {
      values.push_back(p);
    }
  }
}

// toml++ keeps a table's keys sorted; the readers want the file's order.
std::vector<TomlField> in_file_order(std::vector<Positioned> v) {
  std::stable_sort(v.begin(), v.end(), [](const Positioned& a, const Positioned& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  std::vector<TomlField> out;
  out.reserve(v.size());
  for (Positioned& p : v) out.push_back(std::move(p.field));
  return out;
}

}  // namespace

double toml_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::numeric_limits<double>::quiet_NaN();
}

std::string parse_toml_fields(const std::string& text, const std::string& source, TomlFields& out) {
  out = TomlFields{};
  if (std::string e = toml_text_check(text); !e.empty()) return e;
  try {
    out.doc = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    return std::to_string(e.source().begin.line) + ": " + std::string(e.description());
  }
  std::vector<Positioned> values, tables;
  walk(out.doc, "", values, tables);
  out.values = in_file_order(std::move(values));
  out.tables = in_file_order(std::move(tables));
  return {};
}

}  // namespace harmoni::hal
