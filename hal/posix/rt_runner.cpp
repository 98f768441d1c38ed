#include "hal/posix/rt_runner.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace harmoni::hal {
namespace {

constexpr std::int64_t kNsPerS = 1000000000;

std::int64_t to_ns(const timespec& t) { return t.tv_sec * kNsPerS + t.tv_nsec; }
timespec from_ns(std::int64_t ns) {
  timespec t{};
  t.tv_sec = ns / kNsPerS;
  t.tv_nsec = ns % kNsPerS;
  return t;
}
std::int64_t now_mono_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

}  // namespace

RtSetup setup_realtime(const RtConfig& cfg) {
  RtSetup s;
  // Memory first, at the caller's normal priority: mlockall faults in every mapped page (a
  // process linking many shared libraries maps hundreds of MB), and done at SCHED_FIFO it holds
  // the CPU against every other real-time thread of that priority for as long (measured in the
  // UML guest: ~190 ms of a 1 kHz executive's wake-ups lost while hunter-emu started).
  if (cfg.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      s.locked = true;
    } else {
      s.warnings.push_back(std::string("mlockall failed (") + std::strerror(errno) +
                           "); pages may fault in the control loop");
    }
  }
  sched_param sp{};
  sp.sched_priority = cfg.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
    s.fifo = true;
  } else {
    s.warnings.push_back(std::string("SCHED_FIFO not permitted (") + std::strerror(errno) +
                         "); running with normal scheduling, expect larger latency tails");
  }
  return s;
}

void LatencyStats::add(std::int64_t latency_ns) { samples_.push_back(latency_ns); }

std::int64_t LatencyStats::quantile(double q) const {
  if (samples_.empty()) return 0;
  std::vector<std::int64_t> s = samples_;
  std::sort(s.begin(), s.end());
  q = std::clamp(q, 0.0, 1.0);
  const auto idx = static_cast<std::size_t>(q * static_cast<double>(s.size() - 1) + 0.5);
  return s[std::min(idx, s.size() - 1)];
}

std::int64_t LatencyStats::min() const {
  return samples_.empty() ? 0 : *std::min_element(samples_.begin(), samples_.end());
}
std::int64_t LatencyStats::max() const {
  return samples_.empty() ? 0 : *std::max_element(samples_.begin(), samples_.end());
}

RunStats run_periodic(const RtConfig& cfg, std::uint64_t max_frames,
                      const std::function<bool(std::uint64_t)>& frame) {
  RunStats st;
  if (max_frames > 0) st.latency.reserve(max_frames);
  std::int64_t deadline = now_mono_ns() + cfg.period_ns;
  for (std::uint64_t n = 0; max_frames == 0 || n < max_frames; ++n) {
    const timespec ts = from_ns(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t woke = now_mono_ns();
    st.latency.add(woke - deadline);
    const bool more = frame(n);
    ++st.frames;
    const std::int64_t done = now_mono_ns();
    deadline += cfg.period_ns;
    if (done > deadline) {
      ++st.overruns;
      if (!cfg.catch_up) {
        // Skip the deadlines already missed instead of running a burst of late frames.
        const std::int64_t missed = (done - deadline) / cfg.period_ns + 1;
        deadline += missed * cfg.period_ns;
      }
    }
    if (!more) break;
  }
  return st;
}

std::uint64_t MonotonicClock::now_ns() { return static_cast<std::uint64_t>(now_mono_ns()); }

}  // namespace harmoni::hal
