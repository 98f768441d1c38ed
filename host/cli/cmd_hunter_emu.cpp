// harmoni hunter-emu --can IFACE [--seconds N] [--rt [--rt-priority P]] [--steps-per-wake N]
// [--fault-layout a|b]: the Hunter 2.0 emulator (hal/sim) on a real or virtual CAN bus, stepped at
// 1 kHz on absolute deadlines, for bench tests of the firmware or of other tools (candump, the
// vendor SDK) against a base that speaks the protocol. It prints each change of mode, brake or
// fault word, and a summary.
#include <signal.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/base/hunter_frames.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/posix/rt_runner.hpp"
#include "hal/sim/hunter_emulator.hpp"
#include "hal/socketcan/socketcan_bus.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

const char* mode_name(std::uint8_t m) {
  switch (m) {
    case base::kModeStandby:
      return "standby";
    case base::kModeCan:
      return "can";
    case base::kModeRc:
      return "rc";
  }
  return "?";
}

}  // namespace

int cmd_hunter_emu(int argc, char** argv) {
  std::string iface;
  double seconds = 0.0;
  bool rt = false;
  sim::HunterEmulatorConfig cfg;
  CLI::App app{
      "harmoni hunter-emu: the Hunter 2.0 emulator on a CAN interface at 1 kHz.\n"
      "  harmoni hunter-emu --can IFACE [--seconds N] [--rt [--rt-priority P]] [--steps-per-wake "
      "N] [--fault-layout a|b]\n",
      "harmoni hunter-emu"};
  hal::cli::set_defaults(app);
  app.add_option("--can", iface, "the CAN interface (a real or a virtual bus)")->type_name("IFACE");
  app.add_option_function<std::string>(
         "--seconds",
         [&seconds](const std::string& v) {
           if (!hal::cli::parse_real(v, seconds) || !(seconds >= 0.0) || seconds > 1e7) {
             throw hal::cli::BadValue(
                 "--seconds needs seconds (0 <= s <= 1e7; 0: until "
                 "SIGINT/SIGTERM), got '" +
                 v + "'");
           }
         },
         "run for N seconds (0 or absent: until SIGINT/SIGTERM)")
      ->type_name("N");
  app.add_flag("--rt", rt, "ask for SCHED_FIFO and locked memory");
  int rt_priority = 80;
  app.add_option("--rt-priority", rt_priority, "with --rt: the SCHED_FIFO priority (1..99)")
      ->check(CLI::Range(1, 99))
      ->type_name("P");
  int steps_per_wake = 1;
  app.add_option("--steps-per-wake", steps_per_wake,
                 "run N 1 ms steps per wake-up (1..10; default 1): the same frames on the bus, "
                 "sent in bursts, for a host that cannot wake a thread every millisecond")
      ->check(CLI::Range(1, 10))
      ->type_name("N");
  app.add_option_function<std::string>(
         "--fault-layout",
         [&cfg](const std::string& l) {
           if (l == "a") {
             cfg.fault_layout = base::FaultLayout::kA;
           } else if (l == "b") {
             cfg.fault_layout = base::FaultLayout::kB;
           } else {
             throw hal::cli::BadValue("--fault-layout is a or b, not '" + l + "'");
           }
         },
         "which of the two fault-word layouts the emulator reports (default b)")
      ->type_name("a|b");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (iface.empty()) {
    std::fprintf(stderr, "harmoni hunter-emu: no --can IFACE given\n");
    return 2;
  }

  // The base listens to what the host sends.
  std::vector<std::uint32_t> ids;
  for (const auto& f : base::kHunterFrames)
    if (f.dir == base::Direction::kHostToBase) ids.push_back(f.id);
  hal::SocketCanBus bus(iface, ids);
  const hal::CanOpenError err = bus.open();
  if (err != hal::CanOpenError::kNone) {
    std::fprintf(stderr, "harmoni hunter-emu: %s: %s\n", hal::to_string(err), bus.last_error());
    return 1;
  }

  hal::RtConfig rtc;
  rtc.priority = rt_priority;
  rtc.period_ns = static_cast<std::int64_t>(steps_per_wake) * 1'000'000;
  if (rt) {
    const hal::RtSetup s = hal::setup_realtime(rtc);
    for (const auto& w : s.warnings) std::fprintf(stderr, "harmoni hunter-emu: %s\n", w.c_str());
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  sim::HunterEmulator emu(cfg);
  const std::uint64_t frames = static_cast<std::uint64_t>(seconds * 1000.0 + 0.5);
  const std::string length = frames ? std::to_string(frames) + " frames" : "until stopped";
  std::printf("hunter-emu: on %s (%s), %s\n", iface.c_str(), hal::to_string(bus.state()),
              length.c_str());
  std::fflush(stdout);

  std::uint8_t last_mode = 0xFF;
  int last_brake = -1;
  std::uint32_t last_fault = 0x10000;
  hal::CanBusState last_bus = bus.state();
  core::CanFrame rx[64];
  const std::uint64_t wakes = (frames + static_cast<std::uint64_t>(steps_per_wake) - 1) /
                              static_cast<std::uint64_t>(steps_per_wake);
  const hal::RunStats run = hal::run_periodic(rtc, wakes, [&](std::uint64_t) {
    for (int k = 0; k < steps_per_wake; ++k) {
      const std::size_t n = bus.receive(rx, 64);
      core::FixedVector<core::CanFrame, sim::HunterEmulator::kMaxTxPerStep> tx;
      emu.step(rx, n, tx);
      for (const auto& f : tx) bus.send(f);
      if (emu.control_mode() != last_mode || int(emu.brake_locked()) != last_brake ||
          emu.fault_word() != last_fault || bus.state() != last_bus) {
        last_mode = emu.control_mode();
        last_brake = emu.brake_locked();
        last_fault = emu.fault_word();
        last_bus = bus.state();
        std::printf("hunter-emu: frame %" PRIu64 ": mode %s, brake %s, fault 0x%04x, bus %s\n",
                    emu.frame(), mode_name(last_mode), last_brake ? "locked" : "released",
                    static_cast<unsigned>(last_fault), hal::to_string(last_bus));
        std::fflush(stdout);
      }
    }
    return g_stop == 0;
  });

  const auto& s = bus.stats();
  std::printf(
      "hunter-emu: done after %" PRIu64 " frames (%" PRIu64
      " overruns): mode %s, brake %s, fault 0x%04x, v %.3f m/s, pose (%.3f, %.3f, %.3f rad); "
      "bus %s rx %" PRIu64 " tx %" PRIu64 " backpressure %" PRIu64 " rx_dropped %" PRIu64
      " link_down %" PRIu64 " reopens %" PRIu64 "\n",
      run.frames, run.overruns, mode_name(emu.control_mode()),
      emu.brake_locked() ? "locked" : "released", static_cast<unsigned>(emu.fault_word()),
      emu.speed_mps(), emu.pose().x_m, emu.pose().y_m, emu.pose().yaw_rad,
      hal::to_string(bus.state()), s.rx, s.tx, s.tx_backpressure, s.rx_dropped, s.link_down,
      s.reopens);
  return 0;
}

HARMONI_CLI_COMMAND("hunter-emu", cmd_hunter_emu,
                    "run the Hunter 2.0 emulator on a CAN interface at 1 kHz");

}  // namespace harmoni::cli
