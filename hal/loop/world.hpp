#pragma once
// The World seam (DESIGN §4): what the one frame loop asks of a backend. Each frame the loop asks
// the world for the frame's inputs, steps the core, and hands the world the outputs. A backend
// owns only its devices or its model; pacing, the log writer, the trace recorder, the host link
// and persisted parameters belong to the loop (hal/loop/frame_loop.hpp).
//
// Backends: SyntheticWorld and ReplayWorld (hal/replay/worlds.hpp), SimWorld
// (hal/sim/runner/sim_world.hpp); the robot backend of the real devices is the fourth.
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/app/cycle_io.hpp"
#include "hal/loop/trace_file.hpp"
#include "hal/socketcan/socketcan_bus.hpp"

namespace harmoni::hal {

// The real devices a world drives (the robot backend's arms and Hand), for `harmoni ctl status`
// and `harmoni ctl recover`. Both are called from the host link's thread, never from the loop's,
// and must be thread-safe.
class Devices {
 public:
  virtual ~Devices() = default;
  // One line per device: "follower: stopped: <libfranka's text>; current_errors: joint_reflex".
  virtual std::vector<std::string> status_lines() const = 0;
  // Restarts what stopped (automaticErrorRecovery, a new control loop). The link calls it only
  // for an authenticated request while everything is still. Returns "" or why not.
  virtual std::string recover() = 0;
};

class World {
 public:
  virtual ~World() = default;

  // Init time, before any frame: gives the controller its init-time inputs (the room's map, the
  // goal) and describes them in `init` so that a recorded trace starts the same way. Returns ""
  // or what was refused.
  virtual std::string init(app::Controller& ctl, TraceInit& init) {
    (void)ctl;
    (void)init;
    return {};
  }

  // Fills frame `frame`'s inputs (`in` arrives cleared). Returns false when the world has no
  // more frames (a trace played out); the loop then ends without stepping.
  virtual bool read(std::uint64_t frame, app::CycleInput& in) = 0;

  // The core's answer to the frame: the world acts on it (torques to the arms, CAN frames to the
  // base) and observes it.
  virtual void write(std::uint64_t frame, const app::CycleInput& in, const app::CycleOutput& out,
                     const app::Controller& ctl) = 0;

  // True once the world's task is over (the object is in the bin); checked after write().
  virtual bool finished() const { return false; }

  // The SocketCAN driver's counters when the world has a real bus, for `harmoni ctl status`.
  virtual const CanStats* bus_stats() const { return nullptr; }

  // The real devices behind the world, if any (status lines and recovery for the host link).
  virtual Devices* devices() { return nullptr; }
};

}  // namespace harmoni::hal
