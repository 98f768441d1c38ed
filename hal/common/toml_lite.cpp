#include "hal/common/toml_lite.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace harmoni::hal {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool valid_key(const std::string& k) {
  if (k.empty()) return false;
  for (char c : k) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return k.front() != '.' && k.back() != '.';
}

// Strips a trailing comment that is not inside a string.
std::string strip_comment(const std::string& line) {
  bool in_str = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') in_str = !in_str;
    if (line[i] == '#' && !in_str) return line.substr(0, i);
  }
  return line;
}

bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size();
}

}  // namespace

const TomlValue* TomlDoc::find(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

std::vector<std::string> TomlDoc::subtables(const std::string& prefix) const {
  std::vector<std::string> out;
  const std::string p = prefix + ".";
  for (const auto& t : tables_) {
    if (t.compare(0, p.size(), p) == 0 && t.find('.', p.size()) == std::string::npos) {
      out.push_back(t.substr(p.size()));
    }
  }
  return out;
}

std::string TomlDoc::parse(const std::string& text) {
  values_.clear();
  tables_.clear();
  order_.clear();
  std::istringstream in(text);
  std::string raw;
  std::string table;
  int line_no = 0;
  auto err = [&](const std::string& what) { return std::to_string(line_no) + ": " + what; };
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(strip_comment(raw));
    if (line.empty()) continue;
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3 || line[1] == '[') {
        return err("a table header is written [name] (arrays of tables are not supported)");
      }
      table = trim(line.substr(1, line.size() - 2));
      if (!valid_key(table)) return err("bad table name '" + table + "'");
      for (const auto& t : tables_) {
        if (t == table) return err("table [" + table + "] is defined twice");
      }
      tables_.push_back(table);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) return err("expected 'name = value' or '[table]'");
    const std::string key = trim(line.substr(0, eq));
    const std::string val = trim(line.substr(eq + 1));
    if (!valid_key(key)) return err("bad key '" + key + "'");
    const std::string full = table.empty() ? key : table + "." + key;
    if (values_.count(full) != 0) {
      return err("'" + full + "' is given twice (first on line " +
                 std::to_string(values_[full].line) + ")");
    }
    TomlValue v;
    v.line = line_no;
    if (val.empty()) return err("key '" + key + "' has no value");
    if (val.front() == '"') {
      if (val.size() < 2 || val.back() != '"') return err("unterminated string for '" + key + "'");
      v.kind = TomlValue::Kind::String;
      v.str = val.substr(1, val.size() - 2);
    } else if (val == "true" || val == "false") {
      v.kind = TomlValue::Kind::Bool;
      v.boolean = val == "true";
    } else if (val.front() == '[') {
      if (val.back() != ']') return err("unterminated array for '" + key + "' (one line only)");
      v.kind = TomlValue::Kind::NumberArray;
      std::stringstream items(val.substr(1, val.size() - 2));
      std::string item;
      while (std::getline(items, item, ',')) {
        item = trim(item);
        if (item.empty()) continue;
        double d = 0.0;
        if (!parse_number(item, d)) {
          return err("array '" + key + "' holds '" + item + "', which is not a number");
        }
        v.array.push_back(d);
      }
    } else {
      v.kind = TomlValue::Kind::Number;
      if (!parse_number(val, v.num)) return err("'" + val + "' is not a number, string or bool");
      v.integer = val.find_first_not_of("+-0123456789") == std::string::npos;
    }
    values_[full] = v;
    order_.push_back(full);
  }
  return {};
}

}  // namespace harmoni::hal
