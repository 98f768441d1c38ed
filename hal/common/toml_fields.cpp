#include "hal/common/toml_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <string_view>
#include <tuple>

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

std::string toml_text_check(const std::string& text) {
  const std::size_t n = text.size();
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a BOM toml++ reads itself
  int line = 1;
  const auto fail = [&line](const char* what) { return std::to_string(line) + ": " + what; };
  const auto at = [&text, n](std::size_t k, const char* s) {
    return text.compare(k, std::strlen(s), s) == 0 && k < n;
  };
  // Control characters (but tab, LF, CR) are not TOML anywhere, and toml++ 3.3 asserts on one in
  // a table header ("[\x02"): refused first.
  for (std::size_t k = i; k < n; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      return fail("a control character (a byte below 0x20 or 0x7F) where TOML allows none");
    }
  }
  line = 1;
  bool in_value = false;  // after a key's '=', until the line ends outside an array
  int depth = 0;          // of the arrays in that value
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      ++i;
      if (depth == 0) in_value = false;
    } else if (c == '=') {
      in_value = true;
      ++i;
    } else if (c == '[' && in_value) {
      ++depth;
      ++i;
    } else if (c == ']' && in_value) {
      depth = depth > 0 ? depth - 1 : 0;
      ++i;
    } else if (c == '[') {
      // A table header: toml++ 3.3 assumes (TOML_ASSERT_ASSUME) a key follows on the line.
      std::size_t k = i + (at(i, "[[") ? 2 : 1);
      while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;
      const char h = k < n ? text[k] : '\0';
      if (!(std::isalnum(static_cast<unsigned char>(h)) || h == '_' || h == '-' || h == '"' ||
            h == '\'')) {
        return fail("a table header needs a name right after its [");
      }
      i = k;
    } else if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool multi = at(i, c == '"' ? "\"\"\"" : "'''");
      const char* close = c == '"' ? (multi ? "\"\"\"" : "\"") : (multi ? "'''" : "'");
      i += multi ? 3 : 1;
      while (i < n && !at(i, close)) {
        if (text[i] == '\n') {
          if (!multi) break;  // toml++ refuses the unterminated string
          ++line;
        }
        if (c == '"' && text[i] == '\\') {
          // A line-ending backslash trims the whitespace after it; toml++ 3.3 tests the first
          // character after that for whitespace, which is the bug for a non-ASCII one.
          std::size_t k = i + 1;
          while (k < n && (text[k] == ' ' || text[k] == '\t' || text[k] == '\r')) ++k;
          if (multi && k < n && text[k] == '\n') {
            while (k < n &&
                   (text[k] == ' ' || text[k] == '\t' || text[k] == '\r' || text[k] == '\n')) {
              if (text[k] == '\n') ++line;
              ++k;
            }
            if (k < n && static_cast<unsigned char>(text[k]) >= 0x80) {
              return fail(
                  "a line-ending backslash is followed by a character that is not ASCII; "
                  "put it on the same line");
            }
            i = k;
            continue;
          }
          i += 2;
          continue;
        }
        ++i;
      }
      if (i < n && at(i, close)) i += std::strlen(close);
    } else if (c >= 0x80) {
      return fail("a character that is not ASCII outside a string or a comment");
    } else {
      ++i;
    }
  }
  return {};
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
