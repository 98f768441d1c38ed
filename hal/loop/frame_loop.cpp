#include "hal/loop/frame_loop.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

#include "hal/loop/trace_file.hpp"
#include "hal/posix/log_writer.hpp"
#include "hal/robot/robot_params.hpp"

namespace harmoni::hal {
namespace {

// Everything the loop opened, in the order it must be closed.
struct Outputs {
  std::unique_ptr<LogFileWriter> log;
  std::unique_ptr<TraceWriter> trace;
};

void fail(LoopResult& r, std::string why, int status) {
  r.error = std::move(why);
  r.error_status = status;
}

}  // namespace

LoopResult run_frames(app::Controller& ctl, World& world, const LoopOptions& opt) {
  LoopResult res;
  const LinkSay say = opt.say ? opt.say : [](const char*, const std::string&) {};
  const bool realtime = opt.pacing == Pacing::kRealTime;

  // Start: everything that can refuse the run comes first (arguments, the key, the parameter
  // file, the world's init, binding the link's port, the firmware's check of every init value),
  // so that a refused start leaves every output file as it was.
  TargetLink link;
  LinkOptions lopt = opt.link;
  lopt.log_path = opt.log_path;
  if (std::string e = link.load(lopt, say); !e.empty()) {
    fail(res, std::move(e), 2);
    return res;
  }
  TraceInit init;
  if (std::string e = world.init(ctl, init); !e.empty()) {
    fail(res, std::move(e), 2);
    return res;
  }
  if (std::string e = link.bind(ctl); !e.empty()) {  // a port already taken, a bad address
    fail(res, std::move(e), 1);
    return res;
  }
  if (opt.robot != nullptr) {
    if (std::string e = check_robot_params(*opt.robot); !e.empty()) {
      fail(res, std::move(e), 2);
      return res;
    }
  }
  if (std::string e = link.check_params(); !e.empty()) {
    fail(res, std::move(e), 2);
    return res;
  }
  // Only now, with nothing left that can refuse the start, are the outputs opened.
  Outputs outs;
  if (!opt.trace_path.empty()) {
    outs.trace = std::make_unique<TraceWriter>();
    outs.trace->set_init(init);
  }
  if (!opt.log_path.empty()) {
    outs.log = std::make_unique<LogFileWriter>();
    if (std::string e = outs.log->open(opt.log_path, ctl, build_id()); !e.empty()) {
      fail(res, std::move(e), 1);
      return res;
    }
  }
  auto in = std::make_unique<app::CycleInput>();
  auto out = std::make_unique<app::CycleOutput>();
  // Every frame's input goes into the trace and every output into the log, the init frames of
  // the persisted parameters included, so a replay of the trace reproduces the log byte for byte.
  auto record = [&](const app::CycleInput& ci, const app::CycleOutput& co) {
    if (outs.trace) outs.trace->append(ci);
    if (outs.log) {
      outs.log->push(co);
      if (!realtime) outs.log->drain();  // offline: nothing may be dropped
    }
  };
  if (opt.robot != nullptr) {
    if (std::string e = apply_robot_params(*opt.robot, ctl, *in, *out, record); !e.empty()) {
      fail(res, std::move(e), 1);
      return res;
    }
  }
  if (std::string e = link.apply_params(ctl, *in, *out, record, say); !e.empty()) {
    fail(res, std::move(e), 1);
    return res;
  }
  // The world's real devices, for `ctl status` and `ctl recover` (before the server thread runs).
  if (link.server() != nullptr) link.server()->set_devices(world.devices());
  link.start(ctl, say);
  res.started = true;
  HostLinkServer* server = link.server();

  MonotonicClock clock;
  if (realtime) {
    // The executive's per-task timing (telemetry only; it never feeds an output).
    ctl.executive().set_timing_hook(&clock);
    if (opt.fifo) {
      for (const std::string& w : setup_realtime(opt.rt).warnings) say("warning", w);
    }
    if (outs.log) outs.log->start_thread();
  }

  std::uint64_t prev_wake_ns = 0;
  // One frame; false ends the run (before stepping when the world has no more input).
  auto frame = [&](std::uint64_t f) {
    if (opt.stop && opt.stop()) {
      res.stopped = true;
      return false;
    }
    if (realtime) {
      // A wake-up more than two periods after the previous one missed a deadline (telemetry).
      const std::uint64_t now = clock.now_ns();
      if (prev_wake_ns != 0 &&
          now - prev_wake_ns > 2 * static_cast<std::uint64_t>(opt.rt.period_ns))
        ++res.late_wakeups;
      prev_wake_ns = now;
    }
    app::CycleInput& ci = *in;
    ci = app::CycleInput{};
    if (!world.read(f, ci)) return false;
    if (server) server->frame_input(ci);  // a host-link command, recorded in the trace
    const auto t0 = std::chrono::steady_clock::now();
    ctl.step(ci, *out);
    const auto t1 = std::chrono::steady_clock::now();
    res.worst_step_us =
        std::max(res.worst_step_us, std::chrono::duration<double, std::micro>(t1 - t0).count());
    ++res.frames;
    record(ci, *out);
    if (server) {
      server->frame_output(
          ci, *out, ctl,
          {outs.log ? outs.log->dropped_frames() : 0, res.late_wakeups, world.bus_stats()});
    }
    world.write(f, ci, *out, ctl);
    if (world.finished()) {
      res.world_finished = true;
      return false;
    }
    return opt.max_frames == 0 || f + 1 < opt.max_frames;
  };

  const auto wall0 = std::chrono::steady_clock::now();
  if (realtime) {
    RunStats st = run_periodic(opt.rt, opt.max_frames, frame);
    res.latency = std::move(st.latency);
    res.missed_deadlines = st.overruns;
  } else {
    for (std::uint64_t f = 0; frame(f); ++f) {
    }
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  if (outs.log) {
    res.log_dropped_frames = outs.log->dropped_frames();
    if (std::string e = outs.log->close(); !e.empty()) fail(res, std::move(e), 1);
  }
  if (outs.trace) {
    if (std::string e = outs.trace->save(opt.trace_path); !e.empty()) fail(res, std::move(e), 1);
  }
  link.finish(opt.linger_s, opt.stop);
  res.link_counters = link.counters_line();
  return res;
}

}  // namespace harmoni::hal
