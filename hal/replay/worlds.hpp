#pragma once
// The two worlds without a plant (hal/loop/world.hpp): seeded synthetic input, and a recorded
// trace played back through the core.
#include <cstdint>

#include "hal/loop/trace_file.hpp"
#include "hal/loop/world.hpp"
#include "hal/replay/synthetic_input.hpp"

namespace harmoni::hal {

// Seeded synthetic input for the executive when no plant is attached (harmoni-fw --synthetic).
class SyntheticWorld : public World {
 public:
  explicit SyntheticWorld(std::uint64_t seed) : gen_(seed, /*param_commits=*/false) {}
  bool read(std::uint64_t frame, app::CycleInput& in) override;
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override;
  std::uint32_t fault_flags() const { return fault_flags_; }

 private:
  SyntheticInput gen_;
  std::uint32_t fault_flags_ = 0;
};

// A recorded trace: the same init (map, goal) and every recorded frame's input, in order. It
// chains every output into the determinism hash (app::hash_output).
class ReplayWorld : public World {
 public:
  explicit ReplayWorld(const Trace& trace);
  std::string init(app::Controller& ctl, TraceInit& init) override;
  bool read(std::uint64_t frame, app::CycleInput& in) override;
  void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
             const app::Controller& ctl) override;

  std::uint64_t output_hash() const { return hash_; }
  std::uint64_t notifications() const { return notifications_; }
  std::uint64_t log_bytes() const { return log_bytes_; }
  std::uint32_t fault_flags() const { return fault_flags_; }

 private:
  const Trace& trace_;
  std::uint64_t hash_;
  std::uint64_t notifications_ = 0;
  std::uint64_t log_bytes_ = 0;
  std::uint32_t fault_flags_ = 0;
};

}  // namespace harmoni::hal
