#include "hal/replay/replay_runner.hpp"

#include <cstdio>
#include <cstring>
#include <memory>

#include "firmware/app/controller.hpp"
#include "hal/loop/frame_loop.hpp"
#include "hal/replay/worlds.hpp"

namespace harmoni::hal {

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

ReplayResult replay_trace(const Trace& trace, const std::string& log_path) {
  ReplayResult res;
  auto ctl = std::make_unique<app::Controller>();
  ReplayWorld world(trace);
  LoopOptions opt;  // as fast as possible, no link: the log is drained every frame
  opt.log_path = log_path;
  const LoopResult r = run_frames(*ctl, world, opt);
  res.error = r.error;
  res.frames = r.frames;
  res.output_hash = world.output_hash();
  res.fault_flags = world.fault_flags();
  res.notifications = world.notifications();
  res.log_bytes = world.log_bytes();
  return res;
}

}  // namespace harmoni::hal
