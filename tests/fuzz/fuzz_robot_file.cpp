// libFuzzer target for robot description files (hal/robot parse_robot, toml++ underneath): any
// text parses, or is refused naming the line and field, without a crash. Build with clang
// (tests/fuzz); the default suite runs the same entry point through mutation_main.cpp.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/common/toml_fields.hpp"
#include "hal/robot/robot_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const hal::RobotLoad r = hal::parse_robot(text, "fuzz.toml");
  if (r.ok != r.error.empty()) __builtin_trap();
  return 0;
}
