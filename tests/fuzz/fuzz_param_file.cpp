// libFuzzer target for the persisted parameter file (hal/posix/param_file parse_param_file):
// any bytes load, or fall back to the defaults with a reason, without a crash; every value a
// load keeps passes the firmware's own checks, alone and together (the pair rules), so the
// start can never be refused for what the file reader let through. Build with clang
// (tests/fuzz); the default suite runs the same entry point through mutation_main.cpp.
#include <cstddef>
#include <cstdint>

#include "firmware/core/params.hpp"
#include "hal/posix/param_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  const hal::ParamFileLoad l = hal::parse_param_file(data, size, "fuzz.params");
  if (!l.loaded) {
    if (!l.values.empty()) __builtin_trap();
    return 0;
  }
  for (const core::ParamAssignment& a : l.values) {
    if (!core::ParamStore::check(a, false).ok()) __builtin_trap();
  }
  const core::ParamStore defaults;
  if (!defaults.check_together(l.values.data(), l.values.size()).ok()) __builtin_trap();
  return 0;
}
