#pragma once
// The real-time runner of the target (DESIGN §4): SCHED_FIFO where permitted, mlockall, and a
// loop that sleeps with clock_nanosleep to absolute 1 ms deadlines. It measures wake-up latency
// and overruns for telemetry; the frame callback never sees the clock.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "firmware/core/executive.hpp"

namespace harmoni::hal {

struct RtConfig {
  int priority = 80;  // SCHED_FIFO priority
  std::int64_t period_ns = 1000000;
  bool lock_memory = true;
  // A frame that ends after the next deadline: skip the deadlines already missed (false, the
  // target's policy: no burst of late frames), or run the missed frames back to back until the
  // loop is on time again (true: for a world whose devices run in wall-clock time while the core
  // integrates their feedback per frame, such as the base over a real CAN bus).
  bool catch_up = false;
};

// What setting up real-time scheduling achieved; warnings are for the operator, not fatal.
struct RtSetup {
  bool fifo = false;
  bool locked = false;
  std::vector<std::string> warnings;
};

RtSetup setup_realtime(const RtConfig& cfg);

// Wake-up latency statistics (lateness of each wake-up behind its deadline).
class LatencyStats {
 public:
  void add(std::int64_t latency_ns);
  std::size_t count() const { return samples_.size(); }
  // q in [0, 1]; sorts a copy, so call after the run, not inside it.
  std::int64_t quantile(double q) const;
  std::int64_t min() const;
  std::int64_t max() const;
  void reserve(std::size_t n) { samples_.reserve(n); }

 private:
  std::vector<std::int64_t> samples_;
};

struct RunStats {
  std::uint64_t frames = 0;
  std::uint64_t overruns = 0;  // frames whose work ended after the next deadline
  LatencyStats latency;
};

// Calls `frame` once per period until it returns false or `max_frames` frames ran (0 = no
// limit). Latency samples are preallocated for max_frames.
RunStats run_periodic(const RtConfig& cfg, std::uint64_t max_frames,
                      const std::function<bool(std::uint64_t)>& frame);

// Monotonic clock for the executive's timing hooks.
class MonotonicClock : public core::TimingHook {
 public:
  std::uint64_t now_ns() override;
};

}  // namespace harmoni::hal
