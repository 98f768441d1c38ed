// libFuzzer target for ROS map_server maps (hal/sim/map_loader): the input is the YAML text, a
// NUL byte, then the PGM image. Any bytes parse, or are refused with a sentence, without a crash;
// a decoded grid fits the planner's fixed grid and holds only the three cell values. Build with
// clang (tests/fuzz); the default suite runs the same entry point through mutation_main.cpp.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "hal/sim/map_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni;
  static auto* grid = new nav::OccupancyGrid();
  // memchr with a null pointer is undefined even for size 0 (an empty input may arrive so).
  const auto* nul =
      size == 0 ? nullptr : static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t yaml_len = nul ? static_cast<std::size_t>(nul - data) : size;
  const std::string yaml(reinterpret_cast<const char*>(data), yaml_len);
  const std::string pgm =
      nul ? std::string(reinterpret_cast<const char*>(nul + 1), size - yaml_len - 1)
          : std::string();
  hal::MapYaml meta;
  if (!hal::parse_map_yaml(yaml, meta).ok) {
    meta = hal::MapYaml{};
    meta.resolution_m = 0.05;
  }
  grid->geometry = nav::GridGeometry{};
  if (!hal::decode_pgm(pgm, meta, *grid).ok) return 0;
  const nav::GridGeometry& g = grid->geometry;
  if (g.width <= 0 || g.height <= 0 || g.width > nav::kMaxGridWidth ||
      g.height > nav::kMaxGridHeight) {
    __builtin_trap();
  }
  for (int i = 0; i < g.cells(); ++i) {
    const std::uint8_t c = grid->cells[static_cast<std::size_t>(i)];
    if (c != nav::kOccFree && c != nav::kOccOccupied && c != nav::kOccUnknown) __builtin_trap();
  }
  return 0;
}
