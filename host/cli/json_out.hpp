#pragma once
// Every `--json` output (nlohmann-json): one object on one line, keys in the order they are
// added. Strings are escaped as JSON requires (bytes that are not UTF-8 become U+FFFD); numbers
// that are not finite (NaN, infinities) are written as null.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace harmoni::cli {

using Json = nlohmann::ordered_json;

inline std::string json_text(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

inline void print_json(const Json& j) { std::printf("%s\n", json_text(j).c_str()); }

// x to `decimals` places, as the text output rounds it; NaN and infinities stay (null in JSON).
inline double rounded(double x, int decimals) {
  if (!std::isfinite(x)) return x;
  const double scale = std::pow(10.0, decimals);
  return std::round(x * scale) / scale;
}

}  // namespace harmoni::cli
