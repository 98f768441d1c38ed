#include "firmware/core/panic.hpp"

// DESIGN §3: the core is built without exceptions or RTTI (toolchain/flags.cmake,
// harmoni_fw_flags).
#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "the firmware core must be compiled with -fno-exceptions -fno-rtti"
#endif

namespace harmoni::core {

// Weak so that a HAL backend may report the reason before trapping.
[[gnu::weak]] void panic(const char* what) noexcept {
  (void)what;
  __builtin_trap();
}

}  // namespace harmoni::core
