// libFuzzer target for the input-trace reader (hal/loop/trace_file parse_trace): any bytes
// must load, or be refused with a sentence, without a crash or an out-of-bounds read. Build with
// clang (tests/fuzz); the default suite runs the same entry point through mutation_main.cpp.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/loop/trace_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  const std::vector<std::uint8_t> bytes(data, data + size);
  hal::Trace t;
  const std::string err = hal::parse_trace(bytes, t);
  if (t.init.map) {
    const nav::GridGeometry& g = t.init.map->geometry;
    if (g.width <= 0 || g.height <= 0 || static_cast<std::size_t>(g.cells()) > nav::kMaxCells) {
      __builtin_trap();
    }
  }
  if (err.empty() && t.frames.size() * 4 > size) __builtin_trap();  // 4 bytes a frame at least
  return 0;
}
