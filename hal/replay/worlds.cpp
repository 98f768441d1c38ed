#include "hal/replay/worlds.hpp"

#include "firmware/app/cycle_codec.hpp"

namespace harmoni::hal {

bool SyntheticWorld::read(std::uint64_t frame, app::CycleInput& in) {
  (void)frame;
  gen_.next(in);
  return true;
}

void SyntheticWorld::write(std::uint64_t frame, const app::CycleInput& in,
                           const app::CycleOutput& out, const app::Controller& ctl) {
  (void)frame;
  (void)in;
  (void)ctl;
  fault_flags_ = out.telemetry.fault_flags;
}

ReplayWorld::ReplayWorld(const Trace& trace) : trace_(trace), hash_(app::kHashSeed) {}

std::string ReplayWorld::init(app::Controller& ctl, TraceInit& init) {
  // The same init as the recorded run: the map and the goal.
  if (trace_.init.map) {
    if (const char* e = ctl.set_map(*trace_.init.map)) {
      return std::string("the trace's map is refused: ") + e;
    }
  }
  if (trace_.init.has_goal) ctl.set_goal(trace_.init.goal);
  init = trace_.init;
  return {};
}

bool ReplayWorld::read(std::uint64_t frame, app::CycleInput& in) {
  if (frame >= trace_.frames.size()) return false;
  in = trace_.frames[frame];
  return true;
}

void ReplayWorld::write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
                        const app::Controller& ctl) {
  (void)frame;
  (void)in;
  (void)ctl;
  hash_ = app::hash_output(out, hash_);
  notifications_ += out.notifications.size();
  log_bytes_ += out.log.size();
  fault_flags_ = out.telemetry.fault_flags;
}

}  // namespace harmoni::hal
