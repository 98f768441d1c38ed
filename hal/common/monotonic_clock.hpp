#pragma once
// The one clock the host-side device threads stamp with: CLOCK_MONOTONIC in nanoseconds (the FCI
// loops, the gripper worker and the executive's ages all compare stamps on it).
#include <time.h>

#include <cstdint>

namespace harmoni::hal {

inline std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace harmoni::hal
