#pragma once
// Plays a recorded trace back through a fresh core and reports the chained output hash: the
// determinism check of DESIGN §3 (same inputs, byte-identical outputs, on every build).
#include <cstdint>
#include <string>

#include "hal/loop/trace_file.hpp"

namespace harmoni::hal {

struct ReplayResult {
  std::uint64_t frames = 0;
  std::uint64_t output_hash = 0;
  std::uint32_t fault_flags = 0;
  std::uint64_t notifications = 0;
  std::uint64_t log_bytes = 0;
  std::string error;  // non-empty if the log could not be written
};

// `log_path` empty: no log file.
ReplayResult replay_trace(const Trace& trace, const std::string& log_path = {});

std::string hex64(std::uint64_t v);

}  // namespace harmoni::hal
