#pragma once
// The one small TOML reader of the project, for simulator scenarios and `harmoni ctl` parameter
// files: tables ([a.b]), `key = value` with strings, numbers, booleans and flat arrays of
// numbers, comments. Anything else is refused with the line number.
#include <map>
#include <string>
#include <vector>

namespace harmoni::hal {

struct TomlValue {
  enum class Kind { String, Number, Bool, NumberArray } kind = Kind::Number;
  std::string str;
  double num = 0.0;
  bool integer = false;  // a Number written as a whole number (no '.', exponent, inf or nan)
  bool boolean = false;
  std::vector<double> array;
  int line = 0;
};

class TomlDoc {
 public:
  // Returns "" on success, else "LINE: what is wrong".
  std::string parse(const std::string& text);

  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const TomlValue* find(const std::string& key) const;
  // Tables directly below `prefix` (e.g. "obstacles" -> {"box1", "box2"}), in file order.
  std::vector<std::string> subtables(const std::string& prefix) const;
  const std::map<std::string, TomlValue>& values() const { return values_; }
  // Dotted keys in the order the file gives them.
  const std::vector<std::string>& keys() const { return order_; }

 private:
  std::map<std::string, TomlValue> values_;
  std::vector<std::string> tables_;
  std::vector<std::string> order_;
};

}  // namespace harmoni::hal
