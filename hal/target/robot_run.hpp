#pragma once
// `harmoni-fw --robot FILE`: the paper's task on the real robot (DESIGN §4). Both Pandas over FCI,
// the Franka Hand, the Hunter over SocketCAN, through the one frame loop at 1 kHz on absolute
// deadlines (SCHED_FIFO where permitted), with the host link, persisted parameters, the log and
// the input trace as everywhere else. Built against the libfranka stand-in (no libfranka on the
// machine), the arms are the stand-in's MuJoCo bench with the simulated operator on the leader:
// the hardware-in-the-loop run.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "hal/posix/link_setup.hpp"

namespace harmoni::hal {

struct RobotRunOptions {
  std::string robot_path;          // the robot file
  std::string scenario = "paper";  // the room: the map and the object (paper or a TOML file)
  std::uint64_t seed = 1;          // the simulated operator and sensors (stand-in build)
  std::string log_path, trace_path;
  LinkOptions link;
  double linger_s = 0.0;
  double max_time_s = 0.0;  // 0: until the task is over or a signal
  bool enforce_rt = false;  // libfranka's RealtimeConfig::kEnforce (false: kIgnore, warn)
  std::function<bool()> stop;
};

// Runs it; prints the start-up lines and the end report to `out`, errors to `err`. Returns the
// exit status: 0 the run ended as asked (with the simulated operator: the task completed), 1 a
// device or the run failed, 2 bad input (robot file, scenario).
int run_robot(const RobotRunOptions& opt, std::FILE* out, std::FILE* err);

}  // namespace harmoni::hal
