#pragma once
// The one frame loop (DESIGN §4): every build of the product runs the core through it. Each
// frame it asks a World backend for the inputs, calls Controller::step and hands the outputs
// back. The loop owns what every backend shares: pacing (absolute 1 ms deadlines at SCHED_FIFO,
// or as fast as possible), the log writer, the trace recorder, the host link and the persisted
// parameters. harmoni-fw's synthetic run and replay, harmoni replay and harmoni sim all run here.
#include <cstdint>
#include <functional>
#include <string>

#include "firmware/app/controller.hpp"
#include "hal/loop/world.hpp"
#include "hal/posix/link_setup.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/robot/robot_description.hpp"

namespace harmoni::hal {

enum class Pacing : std::uint8_t {
  kAsFastAsPossible,  // offline: replay, the simulator's default; the log is drained each frame
  kRealTime,          // 1 kHz on absolute deadlines; the log drained by its own thread
};

struct LoopOptions {
  Pacing pacing = Pacing::kAsFastAsPossible;
  RtConfig rt;                   // real time: the period and the missed-deadline policy
  bool fifo = true;              // real time: ask for SCHED_FIFO and mlockall (warn if refused)
  std::uint64_t max_frames = 0;  // 0: until the world ends, finishes or stop() says so
  std::string log_path;          // empty: no log
  std::string trace_path;        // empty: no input trace
  // The robot description whose geometry parameters go in as init frames before the persisted
  // ones (only those that differ from the table); nullptr: the table's defaults.
  const RobotDescription* robot = nullptr;
  LinkOptions link;            // the host link and the persisted parameter file; empty: none
  LinkSay say;                 // the link's and the real-time setup's messages
  double linger_s = 0.0;       // after the run, keep answering the link this long
  std::function<bool()> stop;  // polled before every frame: true ends the run (a signal)
};

struct LoopResult {
  // Set if the run could not start (error_status 2: bad input; 1: the start itself failed), or
  // if the log or the trace could not be written at the end (status 1; the counts are valid).
  std::string error;
  int error_status = 2;
  bool started = false;
  std::uint64_t frames = 0;  // frames stepped, not counting the persisted parameters' init frames
  bool stopped = false;      // stop() ended the run
  bool world_finished = false;
  // Real time only: wake-up lateness per frame, deadlines missed (a frame ended after the next
  // deadline), and wake-ups more than two periods after the previous one.
  LatencyStats latency;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t late_wakeups = 0;
  double worst_step_us = 0.0;  // the longest Controller::step (telemetry; never an input)
  double wall_s = 0.0;         // wall-clock time of the frames
  std::uint64_t log_dropped_frames = 0;
  std::string link_counters;  // the host link's counters line, if it ran
};

// Runs `world` through `ctl` until the world ends or finishes, max_frames ran, or stop().
LoopResult run_frames(app::Controller& ctl, World& world, const LoopOptions& opt);

}  // namespace harmoni::hal
