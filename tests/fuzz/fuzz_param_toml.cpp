// libFuzzer target for `harmoni ctl param diff|load` files (host/cli/param_toml
// parse_param_toml, toml++ underneath): any text reads, or is refused naming the line, without
// a crash; what it returns names parameters of the table, with finite values. Build with clang
// (tests/fuzz); the default suite runs the same entry point through mutation_main.cpp.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "host/cli/param_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<cli::ParamTomlEntry> out;
  const std::string err = cli::parse_param_toml(
      text, "fuzz.toml", [](const std::string& n) { return "no parameter '" + n + "'"; }, out);
  if (!err.empty() && !out.empty()) __builtin_trap();
  for (const cli::ParamTomlEntry& e : out) {
    if (e.def == nullptr || !std::isfinite(e.value.value)) __builtin_trap();
  }
  return 0;
}
