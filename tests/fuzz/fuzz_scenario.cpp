// libFuzzer target for scenario files (hal/sim/scenario parse_scenario, toml++ underneath): any
// text parses, or is refused naming the line and field, without a crash; a scenario it accepts
// passes its own layout check. Build with clang (tests/fuzz); the default suite runs the same
// entry point through mutation_main.cpp.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  const std::string text(reinterpret_cast<const char*>(data), size);
  hal::Scenario s;
  if (!hal::parse_scenario(text, "/fuzz", s).empty()) return 0;
  if (s.name.empty() || !hal::check_scenario_layout(s).empty()) __builtin_trap();
  if (s.marker_id > 1023) __builtin_trap();
  return 0;
}
